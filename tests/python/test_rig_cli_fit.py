"""`bin/fapmuscle rig` on ICT-FaceKit's head with only its 24 reference points given: they stay
where given, the fit places the others, and the report says how (`fit`, `low_confidence`)."""

import json
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def ict_rig(shared_data, tmp_path_factory):
    face = shared_data / "faces" / "ict" / "generic_neutral_mesh.obj"
    if not face.exists():
        pytest.skip(f"{face} is absent")
    if shutil.which("blender") is None:
        pytest.skip("Blender is not installed")
    tmp = tmp_path_factory.mktemp("ict")
    ref = json.loads((face.parent / "fp_reference.json").read_text())["feature_points"]
    given = {k: {"co": p["co"], "object": "skin"} for k, p in ref.items()}
    (tmp / "fp.json").write_text(json.dumps({"axes": "blender", "feature_points": given}))
    r = subprocess.run([str(ROOT / "bin" / "fapmuscle"), "rig", str(face), "--out",
                        str(tmp / "ict.blend"), "--json", str(tmp / "ict.json"), "--fp-file",
                        str(tmp / "fp.json")], capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stdout + r.stderr
    return ref, json.loads((tmp / "ict.json").read_text()), r.stdout


def test_given_points_stay_and_the_rest_are_fitted(ict_rig):
    ref, rep, _ = ict_rig
    pts = rep["feature_points"]
    assert len(pts) > 60  # the 24 given and the fitted rest (the jaw's 9.15 among them)
    assert "9.15" in pts and "2.10" in pts
    for k, p in ref.items():
        assert max(abs(a - b) for a, b in zip(pts[k]["co"], p["co"])) < 0.05, k  # cm
        assert rep["confidence"][k] == 1.0
    assert sorted(rep["fit"]["fixed"]) == sorted(ref)
    assert rep["fit"]["iterations"] > 0 and rep["fit"]["accepted"] > 0.8


def test_report_names_the_doubtful_points(ict_rig):
    _, rep, out = ict_rig
    low = rep["low_confidence"]
    assert all(rep["confidence"][k] < 0.4 for k in low)
    assert not set(low) & set(rep["fit"]["fixed"])
    assert ("doubtful feature points" in out) == bool(low)
    assert "mouth was cut open" not in out  # touching lips that run on into a socket are apart
