"""Muscle fields have no steps: region borders, the mouth corners and the midline fade along the
skin, so a fine mesh does not fold at the values tracks use."""

import numpy as np
import pytest

from rig_support import TABLE, head, inverted_polygons, one


@pytest.fixture(scope="module")
def dense():
    """A head fine enough (about 1.9 mm edges) that a step in a field folds it at 10%."""
    h = head(60000)
    return h, _rig(h)


def _rig(h, settings=None):
    from fapmuscle.core import _core

    return _core.FaceRig(h.skin_vertices, h.skin_polygons, h.feature_points, regions=h.regions,
                         parts=h.parts, settings=settings)


def _settings(**muscles):
    from fapmuscle.core import _core

    s = _core.RigSettings()
    for k, v in muscles.items():
        setattr(s.muscles, k, v)
    return s


def test_no_fap_folds_a_dense_head_at_a_tenth_of_its_range(dense):
    h, rig = dense
    folded = {}
    for row in TABLE[2:]:
        for end in row["range"]:
            if end:
                rig.evaluate(one(row["number"], 0.1 * end))
                if rig.last_report["folds_found"]:  # before any relaxation
                    folded[(row["name"], 0.1 * end)] = rig.last_report["folds_found"]
    assert folded == {}


def test_cheek_skin_below_a_lowered_brow_follows_it_fading():
    h = head(10000)
    rest = h.skin_vertices
    cheeks = np.flatnonzero(h.regions == h.region_names.index("cheeks"))
    fap = 35  # raise_l_o_eyebrow, lowered
    value = 0.1 * TABLE[fap - 1]["range"][0]
    moved = {}
    for fade in (0.0, 0.4):  # the muscles' own field: no skin solve, no relaxation
        s = _settings(region_fade=fade)
        s.skin_solve, s.fold_rounds = False, 0
        moved[fade] = np.linalg.norm(_rig(h, s).evaluate(one(fap, value))["skin"] - rest, axis=1)
    brow = h.feature_points["4.5"]["vertex"]
    # With a step the cheeks stay put; with the fade, cheek skin near the brow moves, less.
    assert moved[0.0][cheeks].max() == 0
    assert 0.05 * moved[0.4][brow] < moved[0.4][cheeks].max() < moved[0.4][brow]


def test_region_gain_zero_keeps_the_fade_out_too():
    from fapmuscle.core import _core

    h = head(10000)
    rest = h.skin_vertices
    cheeks = np.flatnonzero(h.regions == h.region_names.index("cheeks"))
    s = _core.RigSettings()
    s.set_region("cheeks", muscle_gain=0.0)
    s.skin_solve = False  # the muscles' own targets: the skin energy would drag the cheeks a little
    out = _rig(h, s).evaluate(one(35, 0.1 * TABLE[34]["range"][0]))["skin"]
    assert np.array_equal(out[cheeks], rest[cheeks])


def test_the_fade_does_not_pass_through_a_region_of_gain_zero():
    """The cheeks' edge ring relabelled as a region of gain 0: cheek skin behind it stays exactly
    still under a lowered brow; with the ring's gain 1 the fade reaches through it."""
    from fapmuscle.core import _core

    h = head(10000)
    rest = h.skin_vertices
    regions = np.array(h.regions)
    cheek, neck = h.region_names.index("cheeks"), h.region_names.index("neck")
    is_cheek = regions == cheek
    ring = np.zeros(len(rest), bool)
    for p in h.skin_polygons:
        if is_cheek[p].any() and not is_cheek[p].all():
            ring[p] = True
    ring &= is_cheek
    behind = is_cheek & ~ring
    regions[ring] = neck
    moved = {}
    for gain in (0.0, 1.0):
        s = _core.RigSettings()
        s.skin_solve, s.fold_rounds = False, 0  # the muscles' own targets
        s.set_region("neck", muscle_gain=gain)
        rig = _core.FaceRig(rest, h.skin_polygons, h.feature_points, regions=regions,
                            parts=h.parts, settings=s)
        out = rig.evaluate(one(35, 0.1 * TABLE[34]["range"][0]))["skin"]
        moved[gain] = np.linalg.norm(out - rest, axis=1)[behind]
    assert moved[0.0].max() == 0
    assert moved[1.0].max() > 0


def test_a_step_at_a_region_border_would_fold_the_dense_head(dense):
    """The fade is what keeps the dense head unfolded: with region_fade 0 the lowered brow folds
    the skin below it (so the first test above can fail)."""
    h, _ = dense
    s = _settings(region_fade=0.0)
    s.fold_rounds = 0
    rig = _rig(h, s)
    posed = rig.evaluate(one(35, 0.1 * TABLE[34]["range"][0]))["skin"]
    assert rig.last_report["folds_found"] > 0
    assert rig.last_report["folds_found"] == len(
        inverted_polygons(h.skin_vertices, posed, h.skin_polygons))


def test_a_pucker_and_a_frown_do_not_crease_the_midline():
    """Mirrored FAPs moving the same way (viseme 14 "u" pulls both lip corners in, anger both
    inner brows) overlap across paired_band; with the one-sided band anger folds the midline.
    (Viseme 14 no longer does: paired, the corners' wide fields stop at the midline.)"""
    h = head(10000)
    pucker, frown = (np.zeros(68), [14, 0, 63], None), (np.zeros(68), None, [3, 63, 0, 0])
    for paired, frames, folds in ((None, (pucker, frown), lambda n: n == 0),
                                  (0.16, (frown,), lambda n: n > 0)):
        s = _settings() if paired is None else _settings(paired_band=paired)
        s.fold_rounds = 0
        rig = _rig(h, s)
        for faps, viseme, expression in frames:
            rig.evaluate(faps, viseme, expression)
            assert folds(rig.last_report["folds_found"]), (paired, viseme, expression)


def test_a_mirrored_pair_lands_both_points_and_stays_symmetric():
    from rig_support import commanded, mirror_map

    h = head(10000)
    rest = h.skin_vertices
    rig = _rig(h)
    idx, _ = mirror_map(rest)
    for left, right, fraction in ((6, 7, -0.25), (37, 38, 0.2), (31, 32, -0.2)):
        value = fraction * TABLE[left - 1]["range"][1]
        f = one(left, value) + one(right, value)
        out = rig.evaluate(f)["skin"]
        for fap in (left, right):
            vi = h.feature_points[TABLE[fap - 1]["fdp"]]["vertex"]
            want = commanded(rig, fap, value)
            assert np.linalg.norm(out[vi] - rest[vi] - want) <= 0.02 * np.linalg.norm(want), fap
        m = out[idx].copy()
        m[:, 0] *= -1
        moved = np.linalg.norm(out - rest, axis=1).max()
        assert np.linalg.norm(out - m, axis=1).max() <= 0.01 * moved, (left, right)
