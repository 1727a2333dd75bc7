"""The agreement the bench checks is tight enough that a crippled peer fails it."""

import os
from pathlib import Path

import pytest

from fapmuscle.cli import benchmark
from fapmuscle.samplehead import generate

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def compare():
    os.environ.setdefault("FAPMUSCLE_ROOT", str(ROOT))
    return benchmark.load_peers()


@pytest.fixture(scope="module")
def setup(compare):
    from fapmuscle.core import _core

    head = generate(vertices=2000)
    problem = compare.FrameProblem(head, compare.comparison_settings())
    rig = _core.FaceRig(head.skin_vertices, head.skin_polygons, head.feature_points,
                        regions=head.regions, parts=head.parts, settings=problem.settings)
    return problem, rig, problem.muscle_faps(compare.FRACTIONS[0])


def diff_over_displacement(compare, setup, peer):
    problem, rig, faps = setup
    a = compare.agreement(problem, rig, {"peer": peer}, faps)
    return a["peer"]["skin_max_diff"] / a["max_displacement"]


def test_the_scipy_peer_agrees_to_rounding(compare, setup):
    peer = compare.scipy_peer_class()(setup[0])
    assert diff_over_displacement(compare, setup, peer) < compare.SCIPY_AGREEMENT


def test_a_crippled_solver_fails_the_agreement(compare, setup):
    class HalfSteps(compare.scipy_peer_class()):
        def global_step(self, x, g):  # half of each global step: converges, but elsewhere
            return x + 0.5 * (super().global_step(x, g) - x)

    assert diff_over_displacement(compare, setup, HalfSteps(setup[0])) > compare.NUMPY_AGREEMENT


def test_a_loose_inner_solve_fails_the_agreement(compare, setup, monkeypatch):
    monkeypatch.setattr(compare.numpy_peer, "INNER_TOLERANCE", 0.3)
    peer = compare.NumpyPeer(setup[0])
    assert diff_over_displacement(compare, setup, peer) > compare.NUMPY_AGREEMENT

