"""`fapmuscle sample-head`: files, shape options and clear errors (exit status 2)."""

import json
import subprocess
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
CLI = ROOT / "bin" / "fapmuscle"


def run(*args):
    return subprocess.run([str(CLI), "sample-head", *map(str, args)], stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, text=True)


def test_writes_obj_mtl_and_feature_points(tmp_path):
    out, fp = tmp_path / "head.obj", tmp_path / "fp.json"
    p = run("--vertices", 2000, "--out", out, "--fp-out", fp, "--shape", "nose_length=1.2",
            "--shape", "eye_spacing=0.9")
    assert p.returncode == 0, p.stderr
    assert out.exists() and (tmp_path / "head.mtl").exists()
    text = out.read_text()
    assert "o skin\n" in text and "o eyeball_l\n" in text and "o tongue\n" in text
    n_skin = text.split("o eyeball_l\n")[0].count("\nv ")
    assert 1600 <= n_skin <= 2400
    doc = json.loads(fp.read_text())
    assert doc["axes"] == "blender" and doc["shape"] == {"nose_length": 1.2, "eye_spacing": 0.9}
    assert len(doc["regions"]) == n_skin
    es = doc["feature_points"]["3.5"]["co"][0] - doc["feature_points"]["3.6"]["co"][0]
    assert np.isclose(es, 2 * 0.0315 * 0.9, atol=1e-6)


def test_same_arguments_same_files(tmp_path):
    for d in ("a", "b"):
        (tmp_path / d).mkdir()
        assert run("--vertices", 1500, "--out", tmp_path / d / "h.obj", "--fp-out", tmp_path / d / "h.json").returncode == 0
    for f in ("h.obj", "h.mtl", "h.json"):
        assert (tmp_path / "a" / f).read_bytes() == (tmp_path / "b" / f).read_bytes()


def test_bad_input_is_a_clear_error(tmp_path):
    p = run("--vertices", 2000, "--out", tmp_path / "h.obj", "--shape", "chin=1.1")
    assert p.returncode == 2 and "unknown shape parameter 'chin'" in p.stderr
    p = run("--vertices", 2000, "--out", tmp_path / "h.obj", "--shape", "nose_length")
    assert p.returncode == 2 and "NAME=VALUE" in p.stderr
    p = run("--vertices", 2000, "--out", tmp_path / "h.obj", "--shape", "nose_length=long")
    assert p.returncode == 2 and "not a number" in p.stderr
    p = run("--vertices", 5, "--out", tmp_path / "h.obj")
    assert p.returncode == 2 and "vertices" in p.stderr
    p = run("--vertices", 2000, "--out", tmp_path / "missing" / "h.obj")
    assert p.returncode == 2 and "does not exist" in p.stderr


def test_blend_option_saves_a_blend(tmp_path):
    import shutil

    import pytest

    if not shutil.which("blender"):
        pytest.skip("blender is not installed")
    out, blend = tmp_path / "h.obj", tmp_path / "h.blend"
    p = run("--vertices", 1500, "--out", out, "--blend", blend)
    assert p.returncode == 0, p.stderr + p.stdout
    assert blend.exists() and blend.stat().st_size > 10000
