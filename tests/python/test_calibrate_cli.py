"""`bin/fapmuscle calibrate` end to end (it starts headless Blender): a rigged sample head fitted
to a shape it made itself, with a report of each target's error before and after; bad targets
exit 2 naming the file and write nothing."""

import json
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from fapmuscle.io.axes import to_blender

ROOT = Path(__file__).resolve().parents[2]
BIN = ROOT / "bin" / "fapmuscle"
HEAD_VERTICES = 1200


def fapmuscle(*args, timeout=600):
    return subprocess.run([str(BIN), *map(str, args)], capture_output=True, text=True,
                          timeout=timeout)


def write_target(path, blender_positions, polygons):
    """An OBJ of the positions in the file's axes (+Z forward, +Y up) like the head's, with the
    polygons whose corners it has."""
    file_axes = np.asarray(blender_positions) @ to_blender("+Z", "+Y")  # R^-1 = R^T
    lines = [f"v {x:.7f} {y:.7f} {z:.7f}\n" for x, y, z in file_axes]
    lines += ["f " + " ".join(str(i + 1) for i in p) + "\n" for p in polygons
              if max(p) < len(file_axes)]
    path.write_text("".join(lines))
    return path


@pytest.fixture(scope="module")
def rigged(tmp_path_factory):
    if shutil.which("blender") is None:
        pytest.skip("Blender is not installed")
    from fapmuscle.samplehead import generate, write_fp_json, write_obj

    d = tmp_path_factory.mktemp("calibrate")
    h = generate(vertices=HEAD_VERTICES)
    write_obj(h, str(d / "head.obj"))
    write_fp_json(h, str(d / "head.json"))
    r = fapmuscle("rig", d / "head.obj", "--fp-file", d / "head.json", "--out", d / "rig.blend")
    assert r.returncode == 0, r.stdout + r.stderr
    return d, h


def test_a_shape_the_rig_made_is_fitted_and_reported(rigged, tmp_path):
    from fapmuscle.core import _core
    from fapmuscle.fap_names import NUMBER, zeros

    d, h = rigged
    settings = _core.RigSettings()
    settings.set_region("lips", muscle_gain=1.5)
    rig = _core.FaceRig(h.skin_vertices, h.skin_polygons, h.feature_points, regions=h.regions,
                        parts=h.parts, settings=settings)
    faps = zeros()
    for name in ("raise_l_cornerlip", "raise_r_cornerlip"):
        faps[NUMBER[name] - 1] = 150
    target = write_target(tmp_path / "smile.obj", rig.evaluate(faps)["skin"],
                          h.skin_polygons)
    out, rep_path = tmp_path / "fitted.blend", tmp_path / "fitted.json"
    r = fapmuscle("calibrate", d / "rig.blend", target, "--out", out, "--json", rep_path,
                  "--regions", "lips")
    assert r.returncode == 0, r.stdout + r.stderr
    assert "smile: " in r.stdout and " -> " in r.stdout
    rep = json.loads(rep_path.read_text())
    (t,) = rep["targets"]
    assert t["name"] == "smile" and t["after"] < 0.5 * t["before"], t
    assert rep["regions"]["lips"]["muscle_gain"] > 1.0
    assert rep["guard"] is True  # by default no target may get worse
    assert out.is_file()
    traded = tmp_path / "traded.json"
    r = fapmuscle("calibrate", d / "rig.blend", target, "--out", tmp_path / "traded.blend",
                  "--json", traded, "--regions", "lips", "--allow-trade")
    assert r.returncode == 0, r.stdout + r.stderr
    assert json.loads(traded.read_text())["guard"] is False


def test_a_target_with_other_vertices_exits_2_naming_it(rigged, tmp_path):
    d, h = rigged
    bad = write_target(tmp_path / "wrong_mesh.obj", np.asarray(h.skin_vertices)[:100],
                       h.skin_polygons)
    out = tmp_path / "never.blend"
    r = fapmuscle("calibrate", d / "rig.blend", bad, "--out", out)
    assert r.returncode == 2, r.stdout + r.stderr
    assert "wrong_mesh.obj: 100 vertices" in r.stderr and "Traceback" not in r.stderr
    assert not out.exists()


def test_bad_arguments_exit_2_before_blender(rigged, tmp_path):
    d, _ = rigged
    for args, words in (([d / "rig.blend", tmp_path / "none.obj"], "no such file"),
                        ([d / "rig.blend"], "no targets"),
                        ([d / "head.obj", d / "head.obj"], "is a .blend file"),
                        ([d / "rig.blend", d / "head.obj", "--regions", "lipz"], "--regions")):
        r = fapmuscle("calibrate", *args, "--out", tmp_path / "x.blend", timeout=60)
        assert r.returncode == 2 and words in r.stderr, (args, r.stderr)
