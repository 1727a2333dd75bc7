"""bin/fapmuscle arkit-check: the ARKit table's shapes against ICT-FaceKit's dev captures, scored
with the realism measure. The tuned table must stay close to the capture."""

import json
import subprocess
from pathlib import Path

import pytest

from fapmuscle.arkit.check import captured

BIN = Path(__file__).resolve().parents[2] / "bin" / "fapmuscle"
MAX_ERROR = 0.75  # every checked shape (measured 0.487 eyeBlink to 0.611 jawOpen)
MAX_MEDIAN = 0.63  # measured 0.567; the untuned table scored 0.805
DEV_SHAPES = ["jawOpen", "mouthSmileLeft", "mouthSmileRight", "mouthPucker", "mouthFunnel",
              "eyeBlinkLeft", "eyeBlinkRight", "browInnerUp"]  # in the table's order


@pytest.fixture(scope="module")
def report(shared_data, tmp_path_factory):
    folder = shared_data / "faces" / "ict"
    if not (folder / "expressions_dev.npz").exists():
        pytest.skip(f"{folder}/expressions_dev.npz is absent (ICT-FaceKit's dev captures)")
    out = tmp_path_factory.mktemp("arkit_check") / "report.json"
    run = subprocess.run([str(BIN), "arkit-check", "--data", str(folder), "--json", str(out)],
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    assert "median" in run.stdout
    return json.loads(out.read_text())


def test_every_captured_shape_is_checked_and_close(report):
    assert sorted(s["name"] for s in report["shapes"]) == sorted(DEV_SHAPES)
    for s in report["shapes"]:
        assert 0 < s["table"] < MAX_ERROR, s
        assert 0 < s["coded"] < 1, s
    assert report["median"]["table"] < MAX_MEDIAN


def test_mirrored_shapes_score_alike_on_the_near_symmetric_head(report):
    err = {s["name"]: s["table"] for s in report["shapes"]}
    for left in ("mouthSmileLeft", "eyeBlinkLeft"):
        assert err[left] == pytest.approx(err[left[:-4] + "Right"], abs=0.01)


def test_the_kits_names_map_to_arkits():
    kit = ["jawOpen", "mouthSmile_L", "mouthSmile_R", "eyeBlink_L", "browInnerUp_L",
           "browInnerUp_R", "cheekPuff_L", "noseSneer"]
    assert captured(kit) == {
        "jawOpen": ("jawOpen",), "mouthSmileLeft": ("mouthSmile_L",),
        "mouthSmileRight": ("mouthSmile_R",), "eyeBlinkLeft": ("eyeBlink_L",),
        "browInnerUp": ("browInnerUp_L", "browInnerUp_R")}  # half a cheekPuff is not one


def test_missing_data_exits_2_with_a_message(tmp_path):
    run = subprocess.run([str(BIN), "arkit-check", "--data", str(tmp_path)],
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 2 and "is absent" in run.stderr
