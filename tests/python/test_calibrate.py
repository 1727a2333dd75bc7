"""Fit to Shapes without Blender (fapmuscle.calibration): targets the rig made itself with known
constants and FAP values are reproduced, constants stay within their physical bounds, and on
ICT-FaceKit's captures the fitted FAPs beat the standard's coding."""

import functools

import numpy as np
import pytest

from fapmuscle.calibration import BOUNDS, Calibration, RigModel
from fapmuscle.calibration.fap_fit import FapFit, coded_start
from fapmuscle.calibration.least_squares import agreed_step, bounded_step, drive, minimise
from fapmuscle.calibration.parameters import Parameters
from fapmuscle.calibration.target_guard import agreed
from fapmuscle.errors import FapmuscleError
from fapmuscle.fap_names import NUMBER, zeros
from fapmuscle.realism import relative_error
from fapmuscle.rigging import build_rig

HEAD_VERTICES = 2500
FITTED_REGIONS = ["lips", "cheeks"]
TRUE_GAINS = {"lips": 1.6, "cheeks": 0.7}  # inside BOUNDS["muscle_gain"]
NEAR_ZERO = 0.06  # a shape the rig made itself, fitted again (0.02-0.05 measured; from 0.3+)


@functools.lru_cache(maxsize=None)
def _head():
    from fapmuscle.samplehead import generate

    return generate(vertices=HEAD_VERTICES)


def _defaults():
    from fapmuscle.core import _core

    return _core.RigSettings().to_dict()["regions"]


def _model():
    h = _head()

    def build(regions):
        return build_rig(h.skin_vertices, h.skin_polygons, h.feature_points, regions=h.regions,
                         parts=h.parts, settings={"regions": regions})

    points = {k: [p["vertex"]] for k, p in h.feature_points.items()
              if p["object"] == "skin" and p["vertex"] >= 0}
    return RigModel(rest=np.asarray(h.skin_vertices, float),
                    face=np.arange(len(h.skin_vertices)), points=points, regions=_defaults(),
                    build=build)


def _faps(**named):
    f = zeros()
    for name, v in named.items():
        f[NUMBER[name] - 1] = v
    return f


POSES = {
    "smile": _faps(raise_l_cornerlip=150, raise_r_cornerlip=150, stretch_l_cornerlip=80,
                   stretch_r_cornerlip=80),
    "open": _faps(lower_t_midlip=-150, raise_b_midlip=-200),  # the lips parted, no jaw
}


def _targets(model, gains):
    regions = _defaults()
    for r, g in gains.items():
        regions[r]["muscle_gain"] = g
    rig = model.build(regions)
    return [(n, model.displacement(rig, f)) for n, f in POSES.items()]


def _run(cal):
    steps = list(cal.run())
    assert steps[-1] == (1.0, "done")
    fracs = [f for f, _ in steps]
    assert fracs == sorted(fracs)  # progress never goes back
    return cal.result


def test_fap_values_of_a_shape_the_rig_made_are_found():
    model = _model()
    rig = model.build(model.regions)
    target = model.displacement(rig, POSES["smile"])
    start = coded_start(model, rig, target)
    faps = drive(FapFit(model, rig, target).run(start * 0.5))  # a poor start, on purpose
    assert relative_error(model.displacement(rig, start * 0.5), target) > 0.3
    assert relative_error(model.displacement(rig, faps), target) < NEAR_ZERO


def test_known_constants_are_recovered():
    model = _model()
    targets = _targets(model, TRUE_GAINS)
    rep = _run(Calibration(model, targets, regions=FITTED_REGIONS, rounds=2))  # 1 gets 0.065
    for t in rep["targets"]:
        assert t["before"] > 0.1, t  # the default constants cannot make the shapes ...
        assert t["after"] < NEAR_ZERO, t  # ... the fitted ones can
    total = {k: sum(t[k] ** 2 for t in rep["targets"]) for k in ("faps_fitted", "after")}
    assert total["after"] <= total["faps_fitted"]  # the fit keeps no round that fits worse
    gains = {r: rep["regions"][r]["muscle_gain"] for r in TRUE_GAINS}
    assert gains == pytest.approx(TRUE_GAINS, rel=0.15)
    for r in set(rep["regions"]) - set(FITTED_REGIONS):
        assert rep["regions"][r] == _defaults()[r]  # regions not asked for stay


def test_constants_stay_within_their_bounds():
    model = _model()
    lo, hi = BOUNDS["muscle_gain"]
    targets = _targets(model, {"lips": 2 * hi})  # a face only a gain past the bound makes
    # the fitted FAPs alone, unguarded: the smile's coded FAPs fit this face worse at the bound
    rep = _run(Calibration(model, targets, regions=["lips"], objective="fitted", rounds=1,
                           guard=False))
    for region, vals in rep["regions"].items():
        for k, v in vals.items():
            assert BOUNDS[k][0] - 1e-9 <= v <= BOUNDS[k][1] + 1e-9, (region, k, v)
    assert rep["regions"]["lips"]["muscle_gain"] > 1.05  # toward the truth, within the bound
    assert rep["bounds"] == {k: list(v) for k, v in BOUNDS.items()}


def test_the_solver_stops_at_a_bound_the_optimum_lies_past():
    A = np.array([[1.0, 0.2], [0.1, 1.0], [0.3, 0.3]])
    want = np.array([3.0, -2.0])  # the unbounded optimum

    def cost(x):
        yield
        return A @ (x - want)

    def jacobian(x, r):
        yield
        return A

    lo, hi = np.array([-1.0, -1.0]), np.array([1.0, 1.0])
    x, _ = drive(minimise(cost, jacobian, np.zeros(2), lo, hi, 20, 1e-12))
    assert x == pytest.approx([1.0, -1.0], abs=1e-6)


def test_parameters_map_to_bounded_vectors_and_back():
    base = _defaults()
    params = Parameters([("lips", "k_s"), ("lips", "rest_scale"), ("jaw", "muscle_gain")], base)
    x = params.vector()
    for r, k in params.entries:
        assert params.regions(x)[r][k] == pytest.approx(base[r][k])
    lo, hi = params.bounds()
    edge = params.regions(hi)
    assert edge["lips"]["k_s"] == pytest.approx(BOUNDS["k_s"][1])
    assert edge["lips"]["rest_scale"] == pytest.approx(BOUNDS["rest_scale"][1])
    assert params.regions(lo)["jaw"]["muscle_gain"] == pytest.approx(BOUNDS["muscle_gain"][0])


def test_bad_targets_are_refused_naming_them():
    model = _model()
    with pytest.raises(FapmuscleError, match="smile.obj: 10 vertices"):
        model.target_displacement(np.zeros((10, 3)), "smile.obj")
    with pytest.raises(FapmuscleError, match="does not move the face"):
        model.target_displacement(model.rest, "neutral.obj")
    with pytest.raises(FapmuscleError, match="no target"):
        Calibration(model, [])


@pytest.fixture(scope="module")
def ict(shared_data):
    folder = shared_data / "faces" / "ict"
    if not (folder / "expressions_dev.npz").exists():
        pytest.skip(f"{folder}/expressions_dev.npz is absent (ICT-FaceKit's captured shapes)")
    from fapmuscle.calibration import ict_model

    return ict_model(folder)


def test_on_ict_fitted_faps_beat_the_coding(ict):
    model, targets = ict
    rig = model.build(model.regions)
    for name in ("jawOpen", "eyeBlink_L"):
        target = dict(targets)[name]
        coded = coded_start(model, rig, target)
        before = relative_error(model.displacement(rig, coded), target)
        faps = drive(FapFit(model, rig, target).run(coded))
        after = relative_error(model.displacement(rig, faps), target)
        assert after < before, (name, before, after)


def test_the_shipped_fitted_preset_is_complete_and_within_bounds():
    from fapmuscle.calibration import fitted_presets
    from fapmuscle.calibration.bounds import check

    values = fitted_presets.values("captured")
    assert set(values) == set(_defaults())
    check(values)  # raises naming the region and key outside its bounds
    assert values != _defaults()
    with pytest.raises(FapmuscleError, match="no fitted preset"):
        fitted_presets.values("nonesuch")


A_TRADE = np.array([[1.0, 0.0], [0.0, 1.0], [0.2, 1.0]])  # rows 0-1: group 0; row 2: group 1
R_TRADE = np.array([-1.0, -1.0, 0.1])
GROUPS = [slice(0, 2), slice(2, 3)]


def _group_costs(d):
    r = R_TRADE + A_TRADE @ d
    return [float(r[g] @ r[g]) for g in GROUPS]


def test_a_step_raises_no_groups_cost():
    JtJ, Jtr, x = A_TRADE.T @ A_TRADE, A_TRADE.T @ R_TRADE, np.zeros(2)
    lo, hi = np.full(2, -5.0), np.full(2, 5.0)
    start = _group_costs(x)
    free = bounded_step(JtJ, Jtr, x, lo, hi, 0.0)
    agreed = agreed_step(JtJ, Jtr, A_TRADE, R_TRADE, GROUPS, x, lo, hi, 0.0)
    assert _group_costs(free)[1] > start[1]  # the free step trades group 1 for group 0
    assert all(c <= c0 + 1e-9 for c, c0 in zip(_group_costs(agreed), start))
    assert sum(_group_costs(agreed)) < sum(start) - 0.3  # and still lowers the total


@pytest.mark.parametrize("agree", [True, False])
def test_a_fit_with_groups_raises_no_groups_cost(agree):
    def cost(x):
        yield
        return R_TRADE + A_TRADE @ x

    def jacobian(x, r):
        yield
        return A_TRADE

    x, _ = drive(minimise(cost, jacobian, np.zeros(2), np.full(2, -5.0), np.full(2, 5.0), 20,
                          1e-12, GROUPS if agree else None))
    raised = _group_costs(x)[1] > _group_costs(np.zeros(2))[1] + 1e-9
    assert raised != agree  # with groups none rises; without, the fit trades


def test_the_guard_takes_the_largest_share_every_target_agrees_to():
    base = {"lips": {"muscle_gain": 1.0}}
    params = Parameters([("lips", "muscle_gain")], base)

    class Model:
        def build(self, regions):
            return regions["lips"]["muscle_gain"]

    def accept(gain):  # a target that gets worse past a gain of 2.1 (in logs: 4 ** 0.5 = 2)
        yield
        return "ok" if gain <= 2.1 else None

    proposed = params.vector({"lips": {"muscle_gain": 4.0}})
    regions, rig, share, found = drive(agreed(Model(), params, proposed, accept))
    assert share == 0.5 and found == "ok" and rig == pytest.approx(2.0)
    _, rig, share, found = drive(agreed(Model(), params, params.vector(
        {"lips": {"muscle_gain": 1e3}}), accept))
    assert (rig, share, found) == (None, 0.0, None)  # no share agreed: no change
