"""`bin/fapmuscle pose` on the sample head written as an OBJ (Y up, facing +Z)."""

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest

from fapmuscle.io.obj import ObjFile

ROOT = Path(__file__).resolve().parents[2]


def fapmuscle(*args):
    return subprocess.run([str(ROOT / "bin" / "fapmuscle"), *map(str, args)], capture_output=True,
                          text=True)


@pytest.fixture(scope="module")
def head(tmp_path_factory):
    from fapmuscle.samplehead import generate, write_fp_json, write_obj

    d = tmp_path_factory.mktemp("pose")
    h = generate(vertices=3000)
    write_obj(h, str(d / "head.obj"))
    write_fp_json(h, str(d / "head.json"))
    return d, h


def test_neutral_pose_returns_the_input_positions(head):
    d, _ = head
    r = fapmuscle("pose", d / "head.obj", "--out", d / "neutral.obj")
    assert r.returncode == 0, r.stderr
    a, b = ObjFile(d / "head.obj"), ObjFile(d / "neutral.obj")
    assert np.allclose(a.vertices, b.vertices, atol=1e-6)
    assert a.objects.keys() == b.objects.keys()


def test_open_jaw_moves_the_chin_down_in_file_axes(head):
    d, h = head
    # the generator's exact points, as the plain FP.json form: FDP -> vertex index in file order
    plain = {k: p["vertex"] for k, p in h.feature_points.items()
             if p["object"] == "skin" and p["vertex"] >= 0}
    (d / "fp.json").write_text(json.dumps(plain))
    r = fapmuscle("pose", d / "head.obj", "--fap", "open_jaw=600", "--fp-file", d / "fp.json",
                  "--out", d / "open.obj", "--json", d / "rep.json", "--repeat", "3")
    assert r.returncode == 0, r.stderr
    rep = json.loads((d / "rep.json").read_text())
    assert set(rep["fapu"]) == {"MNS", "MW", "ES", "ENS", "IRISD", "AU"}
    before, after = np.array(rep["feature_points_before"]["2.1"]), np.array(rep["feature_points_after"]["2.1"])
    commanded = 600 * rep["fapu"]["MNS"]
    # OBJ axes: up is +Y, so the chin goes down along -Y by the commanded amount
    assert after[1] - before[1] == pytest.approx(-commanded, rel=0.1)
    assert rep["evaluate_ms"] > 0 and rep["iterations"] >= 0
    assert rep["feature_point_source"]["2.1"] == "file"


def test_a_fap_past_what_the_skin_can_follow_saturates_and_says_so(head):
    d, _ = head
    r = fapmuscle("pose", d / "head.obj", "--fap", "puff_l_cheek=-900", "--out", d / "puff.obj",
                  "--json", d / "puff.json")
    assert r.returncode == 0, r.stderr
    rep = json.loads((d / "puff.json").read_text())
    assert rep["saturated_faps"] == [39] and 0 < rep["saturation"] < 1
    assert rep["folded_polygons"] == 0
    assert "FAPs 39 saturated at" in r.stdout
    r = fapmuscle("pose", d / "head.obj", "--fap", "puff_l_cheek=-90", "--out", d / "puff.obj",
                  "--json", d / "puff.json")
    rep = json.loads((d / "puff.json").read_text())
    assert rep["saturated_faps"] == [] and rep["saturation"] == 1


def test_bad_input_exits_2_with_a_message(head):
    d, _ = head
    r = fapmuscle("pose", d / "head.obj", "--fap", "99=1", "--out", d / "x.obj")
    assert r.returncode == 2 and "99" in r.stderr
    (d / "broken.obj").write_text("v 0 0\nf 1 2 3\n")
    r = fapmuscle("pose", d / "broken.obj", "--out", d / "x.obj")
    assert r.returncode == 2 and "broken.obj:1" in r.stderr
