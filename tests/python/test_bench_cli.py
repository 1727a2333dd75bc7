"""bin/fapmuscle bench: the JSON contract, and the numpy version computing the core's math."""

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
def with_numpy():
    return bench("--vertices", "2000", "--repeats", "3")


def test_keys_and_numbers(with_numpy):
    r = with_numpy
    assert abs(r["vertices"] - 2000) < 200
    for key in ("core_ms", "numpy_ms", "build_ms", "ratio", "core_same_ms"):
        assert r[key] > 0, key
    assert r["repeats"] == 3
    assert r["ratio"] == pytest.approx(r["numpy_ms"] / r["core_same_ms"])


def test_numpy_computes_the_cores_muscles(with_numpy):
    a = with_numpy["agreement"]
    assert a["max_displacement"] > 1e-3  # the frame really moves the face
    # eq. 1-3 in numpy times one scalar per vertex is the core's field, to rounding
    assert a["zone_factor_residual"] < 1e-9
    # the muscle targets of the whole frame, and the pinned feature points after the solve
    assert a["target_max_diff"] < 1e-12
    assert a["pinned_max_diff"] < 1e-9


def test_numpy_skin_solve_stays_near_the_core(with_numpy):
    # Not exact: the eyelid DPA's data weights are not visible to numpy (bench_numpy's
    # docstring); measured 1.6% of the largest displacement at 2000 vertices.
    a = with_numpy["agreement"]
    assert a["skin_rms_diff"] < 0.04 * a["max_displacement"]


def test_no_numpy_gives_null():
    r = bench("--vertices", "2000", "--repeats", "2", "--no-numpy")
    assert r["numpy_ms"] is None
    assert r["core_ms"] > 0 and r["build_ms"] > 0


def test_bad_density_is_a_clear_error():
    out = subprocess.run([str(BIN), "bench", "--vertices", "5", "--json"], capture_output=True,
                         text=True, timeout=120)
    assert out.returncode == 2
    assert "vertices" in out.stderr
