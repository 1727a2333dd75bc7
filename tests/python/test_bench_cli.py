"""bin/fapmuscle bench: the JSON contract, and the peers computing the core's frame."""

import json
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BIN = ROOT / "bin" / "fapmuscle"


def bench(*args):
    out = subprocess.run([str(BIN), "bench", *args, "--json"], capture_output=True, text=True,
                         timeout=600)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


@pytest.fixture(scope="module")
def with_peers():
    return bench("--vertices", "2000", "--repeats", "3")


def test_keys_and_numbers(with_peers):
    r = with_peers
    assert abs(r["vertices"] - 2000) < 200
    for key in ("core_ms", "numpy_ms", "scipy_ms", "expression_ms", "track_ms", "build_ms",
                "ratio", "scipy_ratio", "core_same_ms"):
        assert r[key] > 0, key
    assert set(r["expression_frames_ms"]) == {"joy_viseme_10", "surprise"}
    assert r["repeats"] == 3
    assert r["solve_kernel"] in ("wide (AVX2)", "portable")
    assert r["ratio"] == pytest.approx(r["numpy_ms"] / r["core_same_ms"])
    assert r["scipy_ratio"] == pytest.approx(r["scipy_ms"] / r["core_same_ms"])


def test_peers_compute_the_cores_targets(with_peers):
    a = with_peers["agreement"]
    assert a["max_displacement"] > 1e-3  # the frame really moves the face
    # eq. 1-3 in numpy times one scalar per vertex is the core's field, to rounding
    assert a["zone_factor_residual"] < 1e-9
    assert a["target_max_diff"] < 1e-12
    assert a["core_iterations"] > 1  # a real solve, not a warm start already converged


@pytest.mark.parametrize("peer", ["numpy", "scipy"])
def test_peers_solve_the_cores_skin(with_peers, peer):
    a = with_peers["agreement"]
    p = a[peer]
    assert p["skin_max_diff"] < a["tolerance"][peer] * a["max_displacement"]
    assert p["pinned_max_diff"] < 1e-12
    assert p["iterations"] == a["core_iterations"]  # the same stopping rule, met at the same step


def test_no_numpy_gives_null():
    r = bench("--vertices", "2000", "--repeats", "2", "--no-numpy")
    assert r["numpy_ms"] is None and r["scipy_ms"] is None
    assert r["core_ms"] > 0 and r["build_ms"] > 0 and r["track_ms"] > 0


def test_outside_the_checkout_the_peers_are_said_missing(tmp_path):
    env = {"FAPMUSCLE_ROOT": str(tmp_path), "PYTHONPATH": str(ROOT / "addon"), "PATH": "/usr/bin"}
    (tmp_path / "sample_scenes" / "tracks").mkdir(parents=True)
    track = ROOT / "sample_scenes" / "tracks" / "expressions.fap"
    (tmp_path / "sample_scenes" / "tracks" / "expressions.fap").write_bytes(track.read_bytes())
    out = subprocess.run(["/usr/bin/python3", "-m", "fapmuscle.cli", "bench", "--vertices", "2000",
                          "--repeats", "1", "--json"], capture_output=True, text=True, env=env,
                         timeout=300)
    assert out.returncode == 0, out.stderr
    assert "peers are not available" in out.stderr
    r = json.loads(out.stdout)
    assert r["numpy_ms"] is None and r["core_ms"] > 0


def test_bad_density_is_a_clear_error():
    out = subprocess.run([str(BIN), "bench", "--vertices", "5", "--json"], capture_output=True,
                         text=True, timeout=120)
    assert out.returncode == 2
    assert "vertices" in out.stderr
