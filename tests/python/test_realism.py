"""bin/fapmuscle realism: the rig against ICT-FaceKit's captured shapes, beside a thin-plate warp.
The figures must be sane, and the measure must be able to fail."""

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest

from fapmuscle.errors import FapmuscleError
from fapmuscle.realism import relative_error
from fapmuscle.realism.coding import coded_faps, fap_values, point_displacements

ROOT = Path(__file__).resolve().parents[2]
BIN = ROOT / "bin" / "fapmuscle"
SHAPES = 9  # expressions_dev.npz
KIT_POINTS = 24  # fp_reference.json
MODEL_BETTER_ELSEWHERE = 7  # of the nine shapes on another identity
MAX_BASELINE = 2.0  # the warp overshoots between close points (measured up to 1.73: the blinks)


@pytest.fixture(scope="module")
def ict(shared_data):
    folder = shared_data / "faces" / "ict"
    if not (folder / "expressions_dev.npz").exists():
        pytest.skip(f"{folder}/expressions_dev.npz is absent (the realism benchmark's captures)")
    return folder


@pytest.fixture(scope="module")
def report(ict, tmp_path_factory):
    out = tmp_path_factory.mktemp("realism") / "report.json"
    run = subprocess.run([str(BIN), "realism", "--data", str(ict), "--identities", "1", "--json",
                          str(out)], capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    assert "median" in run.stdout and "identity" in run.stdout
    return json.loads(out.read_text())


def test_zero_motion_scores_one_and_the_capture_itself_zero():
    capture = np.random.default_rng(0).normal(size=(50, 3))
    assert relative_error(np.zeros_like(capture), capture) == pytest.approx(1.0)
    assert relative_error(capture, capture) == 0.0
    assert relative_error(-capture, capture) == pytest.approx(2.0)


def test_bad_measures_are_refused():
    with pytest.raises(FapmuscleError, match="zero"):
        relative_error(np.ones((4, 3)), np.zeros((4, 3)))
    with pytest.raises(FapmuscleError, match="differ"):
        relative_error(np.ones((4, 3)), np.ones((5, 3)))


def test_coding_keeps_the_motion_along_each_faps_axis(core):
    faps = coded_faps(core.fap_table(), {"2.1", "3.1"})
    fapu = {"MNS": 0.002, "MW": 0.005, "IRISD": 0.001}
    moved = {"2.1": np.array([0.1, -0.4, -0.9]), "3.1": np.array([0.3, 0.2, -0.5])}
    values = fap_values(faps, moved, fapu)
    assert values[2] == pytest.approx(0.9 / fapu["MNS"])  # open_jaw: the chin down, positive
    back = point_displacements(faps, values, fapu)
    assert np.allclose(back["2.1"], moved["2.1"])  # open, thrust and shift jaw: every axis
    assert np.allclose(back["3.1"], [0, 0, -0.5])  # the eyelid's FAP is vertical only


def test_every_shape_is_scored_with_sane_figures(report):
    assert len(report["shapes"]) == SHAPES
    for s in report["shapes"]:
        assert 0 < s["model"] < 1, s  # better than leaving the face still
        assert 0 < s["baseline"] < MAX_BASELINE, s
        assert s["faps"], s
    for key in ("model", "baseline"):
        assert report["median"][key] == pytest.approx(
            float(np.median([s[key] for s in report["shapes"]])))


def test_another_identity_is_scored_on_the_same_shapes(report):
    (other,) = report["identities"]
    assert other["identity"] == 1 and len(other["shapes"]) == SHAPES
    assert [s["faps"] != k["faps"] for s, k in zip(other["shapes"], report["shapes"])].count(True)
    assert other["model_better"] >= MODEL_BETTER_ELSEWHERE, other  # 9 of 9 measured


def test_the_kits_points_alone_code_fewer_faps(ict, report):
    from fapmuscle.realism import run_benchmark

    given = run_benchmark(ict, coding="given")
    assert report["coding"] == "rig" and given["coding"] == "given"
    assert len(given["feature_points"]) == KIT_POINTS < len(report["feature_points"])
    assert set(given["coded_faps"]) < set(report["coded_faps"])
    assert not {"2.7", "8.5"} & set(report["feature_points"])  # the lips' sides are not used
    assert given["model_better"] == SHAPES


def test_an_identity_is_a_smooth_mirror_symmetric_warp():
    from fapmuscle.realism.capture import FACE_VERTICES, Capture
    from fapmuscle.realism.identities import warped

    half = np.random.default_rng(1).normal(size=(FACE_VERTICES, 3)) * [5.0, 8.0, 10.0]
    half[:, 0] = np.abs(half[:, 0])
    V = np.vstack([half, half * [-1, 1, 1]])  # a point cloud symmetric about x = 0
    cap = Capture(V, [], {}, ["shape"], np.zeros((1, len(V), 3)))
    assert warped(cap, 0) is cap
    W = warped(cap, 3).vertices
    assert np.allclose(W[FACE_VERTICES:], W[:FACE_VERTICES] * [-1, 1, 1])
    moved = np.linalg.norm(W - V, axis=1)
    assert 0 < np.median(moved) < 0.2 * np.ptp(V, axis=0).max()  # another face, not a blob
    assert not np.allclose(warped(cap, 4).vertices, W)


def test_the_codes_follow_the_capture(report):
    jaw = next(s for s in report["shapes"] if s["name"] == "jawOpen")["faps"]
    assert jaw["3"] > 0  # open_jaw
    blink = next(s for s in report["shapes"] if s["name"] == "eyeBlink_L")["faps"]
    assert blink["19"] > 0 and abs(blink.get("20", 0)) < 1  # the left upper lid only


def test_missing_data_exits_2_with_a_message(tmp_path):
    run = subprocess.run([str(BIN), "realism", "--data", str(tmp_path)], capture_output=True,
                         text=True, timeout=60)
    assert run.returncode == 2
    assert "is absent" in run.stderr
