"""`bin/fapmuscle bake` and `export` end to end (they start headless Blender): a raw face is
rigged and baked, the report has its fields, the baked .blend bakes again as a rig, and the
exported track decodes to the imported values. Bad arguments fail fast with exit status 2."""

import json
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
BIN = ROOT / "bin" / "fapmuscle"


def fapmuscle(*args, timeout=600):
    return subprocess.run([str(BIN), *map(str, args)], capture_output=True, text=True,
                          timeout=timeout)


@pytest.fixture(scope="module")
def head(tmp_path_factory):
    if shutil.which("blender") is None:
        pytest.skip("Blender is not installed")
    from fapmuscle.samplehead import generate, write_fp_json, write_obj

    d = tmp_path_factory.mktemp("head")
    h = generate(vertices=1200)
    write_obj(h, str(d / "head.obj"))
    write_fp_json(h, str(d / "head.json"))
    return d


def test_bake_a_raw_face_then_bake_its_rig_and_export(head, shared_data, core, tmp_path):
    track = shared_data / "fap" / "xface" / "joy.fap"
    out, rep_path = tmp_path / "joy.blend", tmp_path / "joy.json"
    r = fapmuscle("bake", head / "head.obj", track, "--out", out, "--mode", "exact",
                  "--json", rep_path, "--fp-file", head / "head.json")
    assert r.returncode == 0, r.stdout + r.stderr
    assert "baked 108 frames (exact)" in r.stdout
    rep = json.loads(rep_path.read_text())
    for k in ("frames", "fps", "shape_keys", "fcurves", "seconds", "max_error", "mean_error",
              "unsupported_faps"):
        assert k in rep, k
    assert rep["frames"] == 108 and rep["fps"] == 25 and rep["mode"] == "exact"
    assert rep["bound_met"] and rep["max_error"] <= rep["bound"]
    assert rep["shape_keys"] > 0 and rep["fcurves"] == rep["shape_keys"]

    # the baked scene is a rig: bake it again in basis mode, from the .blend
    out2, rep2_path = tmp_path / "joy_basis.blend", tmp_path / "joy_basis.json"
    r = fapmuscle("bake", out, track, "--out", out2, "--json", rep2_path, "--mode", "basis")
    assert r.returncode == 0, r.stdout + r.stderr
    rep2 = json.loads(rep2_path.read_text())
    assert rep2["mode"] == "basis" and "rigged" not in rep2  # not rigged again
    assert 0 < rep2["mean_error"] <= rep2["max_error"]

    fap = tmp_path / "back.fap"
    r = fapmuscle("export", out2, "--out", fap)
    assert r.returncode == 0, r.stdout + r.stderr
    src, back = core.decode_fap(str(track)), core.decode_fap(str(fap))
    assert back.frames == src.frames and back.fps == src.fps
    np.testing.assert_array_equal(back.values, src.values)


def test_bad_arguments_exit_2(tmp_path, shared_data):
    track = shared_data / "fap" / "xface" / "joy.fap"
    face = tmp_path / "face.obj"
    face.write_text("v 0 0 0\n")
    cases = [
        (("bake", tmp_path / "missing.obj", track, "--out", tmp_path / "o.blend"), "no such file"),
        (("bake", face, track, "--out", tmp_path / "o.txt"), ".blend"),
        (("bake", tmp_path / "face.stl", track, "--out", tmp_path / "o.blend"), "unsupported"),
        (("bake", face, track, "--out", tmp_path / "o.blend", "--tolerance", "2"), "tolerance"),
        (("export", tmp_path / "missing.blend", "--out", tmp_path / "t.fap"), "not a .blend"),
    ]
    for args, why in cases:
        r = fapmuscle(*args, timeout=60)
        assert r.returncode == 2, (args, r.stderr)
        assert why in r.stderr, (args, r.stderr)


def test_a_bad_track_is_reported_with_its_line(head, tmp_path):
    bad = tmp_path / "bad.fap"
    bad.write_text("2.1 bad 25 1\n0 1\n0\n")
    r = fapmuscle("bake", head / "head.obj", bad, "--out", tmp_path / "o.blend",
                  "--fp-file", head / "head.json")
    assert r.returncode == 2
    assert "bad.fap:2" in r.stderr, r.stderr
