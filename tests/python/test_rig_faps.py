"""Each low-level FAP on the sample head (two densities and shapes): where its feature point
lands, how the skin around it moves, locality, mirror symmetry, no inverted polygons."""

import numpy as np
import pytest
from fapmuscle.core import _core

from rig_support import (HEADS, TABLE, commanded, head_for, inverted_polygons, mirror_map, one,
                         point_of, rest_of, rig_for, translation_faps)

IDS = [f"{n}v" + ("" if s is None else "-shaped") for n, s in HEADS]
# Eyelids slide over the eyeball (spherical mapping about the eye centre): their feature point
# lands at the commanded height, and moves in depth as the sphere requires.
LIDS = {19, 20, 21, 22}


@pytest.fixture(params=HEADS, ids=IDS, scope="module")
def face(request):
    return head_for(request.param), rig_for(request.param)


def half_range_values(fap):
    lo, hi = TABLE[fap - 1]["range"]
    return [v for v in (0.5 * hi, 0.5 * lo) if v != 0]


def test_every_fap_is_supported_on_the_sample_head(face):
    h, rig = face
    assert rig.unsupported_faps == {}


def test_feature_point_lands_on_the_commanded_displacement(face):
    h, rig = face
    failures = []
    for fap in translation_faps(rig):
        obj, vi = point_of(h, TABLE[fap - 1]["fdp"])
        for value in half_range_values(fap):
            out = rig.evaluate(one(fap, value))
            moved = out[obj][vi] - rest_of(h, obj)[vi]
            want = commanded(rig, fap, value)
            if fap in LIDS:
                axis = TABLE[fap - 1]["axis"]
                err = abs(moved[axis] - want[axis]) / np.linalg.norm(want)
                centre = np.array(rig.eye_centers["eyeball_l" if fap % 2 else "eyeball_r"])
                r0 = np.linalg.norm(rest_of(h, obj)[vi] - centre)
                assert np.linalg.norm(out[obj][vi] - centre) == pytest.approx(r0, rel=1e-9)
            else:
                err = np.linalg.norm(moved - want) / np.linalg.norm(want)
            if err > 0.02:
                failures.append((fap, TABLE[fap - 1]["name"], value, round(err, 4)))
    assert failures == []


def test_skin_around_the_point_moves_the_same_way(face):
    h, rig = face
    rest = h.skin_vertices
    for fap in translation_faps(rig):
        obj, vi = point_of(h, TABLE[fap - 1]["fdp"])
        if obj != "skin":
            continue
        value = half_range_values(fap)[0]
        moved = rig.evaluate(one(fap, value))["skin"] - rest
        want = commanded(rig, fap, value)
        unit = want / np.linalg.norm(want)
        # The ring of skin around the point (polygons sharing it) follows it, less than fully.
        ring = sorted({v for poly in h.skin_polygons if vi in poly for v in poly} - {vi})
        along = moved[ring] @ unit
        assert len(ring) >= 3, fap
        assert (along > 0).mean() >= 0.75, (fap, TABLE[fap - 1]["name"])
        if fap != 3:  # the jaw rotates: skin farther from its pivot than 2.1 moves farther
            assert along.max() <= np.linalg.norm(want) * 1.05, fap


def test_one_sided_faps_leave_the_other_half_alone(face):
    h, rig = face
    rest = h.skin_vertices
    margin = 0.1 * 1024 * rig.fapu["ES"]
    for row in TABLE[2:]:
        fap = row["number"]
        if not row["mirror"] or not row["fdp"] or fap in rig.unsupported_faps:
            continue
        side = np.sign(h.feature_points[row["fdp"]]["co"][0])
        for value in half_range_values(fap):
            d = np.linalg.norm(rig.evaluate(one(fap, value))["skin"] - rest, axis=1)
            if d.max() == 0:
                continue  # eyeball FAPs move parts only
            far = rest[:, 0] * side < -margin
            assert d[far].max() <= 0.05 * d.max(), (fap, row["name"], value)


def test_lower_lip_faps_do_not_move_the_upper_lip_points(face):
    h, rig = face
    rest = h.skin_vertices
    upper = [h.feature_points[p]["vertex"] for p in ("2.2", "2.6", "2.7", "8.1", "8.5", "8.6")]
    for fap in (5, 10, 11, 16, 52, 57, 58):
        for value in half_range_values(fap):
            out = rig.evaluate(one(fap, value))["skin"]
            worst = np.linalg.norm(out[upper] - rest[upper], axis=1).max()
            assert worst < 0.02 * np.linalg.norm(commanded(rig, fap, value)), (fap, value)


@pytest.mark.parametrize("fraction", [0.5, 1.0], ids=["half-range", "range-end"])
def test_mirrored_faps_give_mirrored_faces(face, fraction):
    """At the range ends too, where saturation scales the values back."""
    h, rig = face
    rest = h.skin_vertices
    idx, dist = mirror_map(rest)
    assert dist.max() < 1e-9 * np.abs(rest).max()  # the sample head is symmetric
    for row in TABLE[2:]:
        fap, other = row["number"], row["mirror"]
        if not other or other < fap or fap in rig.unsupported_faps:
            continue
        for half in half_range_values(fap):
            value = 2 * fraction * half
            a = rig.evaluate(one(fap, value))["skin"].copy()
            b = rig.evaluate(one(other, value))["skin"].copy()
            b = b[idx]
            b[:, 0] *= -1
            scale = max(np.linalg.norm(a - rest, axis=1).max(), 1e-9 * np.abs(rest).max())
            assert np.linalg.norm(a - b, axis=1).max() <= 0.01 * scale, (fap, other, value)


def test_zero_faps_give_exactly_the_neutral_face(face):
    h, rig = face
    rig.evaluate(one(3, 500))
    out = rig.evaluate(np.zeros(68))
    assert np.array_equal(out["skin"], h.skin_vertices)
    for name, (verts, _) in h.parts.items():
        assert np.array_equal(out[name], verts), name


def test_same_input_same_output(face):
    h, rig = face
    f = np.zeros(68)
    for row in TABLE[2:]:
        f[row["number"] - 1] = 0.2 * row["range"][1]
    first = rig.evaluate(f)["skin"].copy()
    again = type(rig)(h.skin_vertices, h.skin_polygons, h.feature_points, regions=h.regions,
                      parts=h.parts).evaluate(f)["skin"]
    assert np.array_equal(first, again)


def fold_counts(h, rig, fraction):
    """{(fap, value): (folded before relaxation, folded after)} over both ends of every range,
    checking the rig's own count against the test's."""
    rest = h.skin_vertices
    out = {}
    for row in TABLE[2:]:
        fap = row["number"]
        for end in row["range"]:
            if end == 0:
                continue
            posed = rig.evaluate(one(fap, fraction * end))["skin"]
            rep = rig.last_report
            assert rep["folds_left"] == len(inverted_polygons(rest, posed, h.skin_polygons))
            out[(fap, fraction * end)] = (rep["folds_found"], rep["folds_left"])
    return out


def test_no_inverted_polygon_at_a_twentieth_of_the_range(face):
    h, rig = face
    counts = fold_counts(h, rig, 0.05)
    assert {k: v for k, v in counts.items() if v != (0, 0)} == {}


def test_fold_relaxation_unfolds_most_polygons_at_a_quarter_and_half_range(face):
    h, rig = face
    for fraction, left_at_most in ((0.25, 0.15), (0.5, 0.3)):
        counts = fold_counts(h, rig, fraction).values()
        found = sum(c[0] for c in counts)
        left = sum(c[1] for c in counts)
        assert found > 0  # the muscle fields do fold here: relaxation has work to do
        assert left <= left_at_most * found, (fraction, found, left)


@pytest.mark.xfail(strict=True, reason="known gap: at half the (Greta editor) range some FAPs move "
                   "their point past a neighbouring structure that must stay (a lower lip raised "
                   "1.8 cm through the upper lip, an inner brow squeezed onto the other one); "
                   "up to fold_locality (half the range) relaxation keeps the other lip and the "
                   "other half still, so a few polygons stay folded")
def test_no_inverted_polygon_at_half_range(face):
    h, rig = face
    counts = fold_counts(h, rig, 0.5)
    assert {k: v for k, v in counts.items() if v[1]} == {}


def _rig_with(h, **settings):
    from fapmuscle.core import _core

    s = _core.RigSettings()
    for k, v in settings.items():
        setattr(s, k, v)
    return _core.FaceRig(h.skin_vertices, h.skin_polygons, h.feature_points, regions=h.regions,
                         parts=h.parts, settings=s)


def _locked(h):
    """The same rig, with locality kept at every value (fold_locality past any range)."""
    return _rig_with(h, fold_locality=1e9, fold_saturation_steps=0)


def test_past_half_range_relaxation_frees_still_skin_to_unfold(face):
    h, _ = face
    rig = _rig_with(h, fold_saturation_steps=0)  # relaxation alone
    ends = fold_counts(h, rig, 1.0).values()
    found, left = sum(c[0] for c in ends), sum(c[1] for c in ends)
    locked = _locked(h)
    kept = 0
    for row in TABLE[2:]:
        for end in row["range"]:
            if end:
                locked.evaluate(one(row["number"], end))
                kept += locked.last_report["folds_left"]
    assert left <= 0.12 * found, (found, left)
    assert left <= 0.5 * kept, (kept, left)


def test_no_inverted_polygon_at_the_range_ends(face):
    """Past half the range, FAPs that would still fold the skin saturate: each point moves the
    commanded way, by the reported fraction of the command, and no polygon folds."""
    h, rig = face
    counts = fold_counts(h, rig, 1.0)
    assert {k: v for k, v in counts.items() if v[1]} == {}
    saturated = 0
    for (fap, value), (found, _) in counts.items():
        rig.evaluate(one(fap, value))
        rep = rig.last_report
        if rep["saturation"] == 1.0:
            assert rep["saturated_faps"] == [], (fap, value)
            continue
        saturated += 1
        assert rep["saturated_faps"] == [fap] and found > 0, (fap, value)
        assert 0.3 <= rep["saturation"] < 1.0, (fap, value, rep["saturation"])
        obj, vi = point_of(h, TABLE[fap - 1]["fdp"])
        if fap in LIDS or obj != "skin":
            continue
        moved = rig.evaluate(one(fap, value))[obj][vi] - rest_of(h, obj)[vi]
        want = rep["saturation"] * commanded(rig, fap, value)
        assert np.linalg.norm(moved - want) <= 0.02 * np.linalg.norm(want), (fap, value)
    assert saturated >= 10  # the fields do fold there: saturation had work to do


def _limited(rig):
    """(fap, range end) of every side whose FAP saturates before its range end."""
    return [(row["number"], end) for row in TABLE[2:] for end in row["range"]
            if end and abs(rig.fold_limit(row["number"], end > 0) or abs(end)) < abs(end)]


def test_a_faps_limit_is_the_largest_value_that_folds_nothing(face):
    """fold_limit is where the FAP alone, relaxed as past half the range, stops folding nothing:
    at the limit no polygon folds, a bisection step past it one does; a FAP without an earlier
    limit folds nothing at its range end."""
    h, rig = face
    free = _rig_with(h, fold_locality=0.0, fold_saturation_steps=0)
    limited = _limited(rig)
    assert len(limited) >= 10
    for row in TABLE[2:]:
        fap = row["number"]
        for end in row["range"]:
            limit = rig.fold_limit(fap, end > 0) if end else None
            if limit is None:
                continue
            trials = [(limit, False)]
            if (fap, end) in limited:
                trials.append((limit + np.sign(end) * abs(end) / 256, True))
            for value, folds in trials:
                free.evaluate(np.zeros(68))  # from the neutral face, as the rig's trials
                free.evaluate(one(fap, value))
                assert (free.last_report["folds_left"] > 0) == folds, (fap, end, limit)


def _point_path(h, rig, fap, end, fractions):
    obj, vi = point_of(h, TABLE[fap - 1]["fdp"])
    rig.evaluate(np.zeros(68))
    return np.array([np.linalg.norm(rig.evaluate(one(fap, t * end))[obj][vi] - rest_of(h, obj)[vi])
                     for t in fractions])


def test_a_saturating_fap_moves_its_point_without_jumps_then_holds(face):
    """A track driving a FAP to its range end: the point follows, eases to the FAP's limit
    (down to it, where the limit is under half the range: as fast as the ease allows) and holds
    there; no jump between frames."""
    h, rig = face
    fractions = np.linspace(0.3, 1.0, 71)
    cases = [(fap, end) for fap, end in _limited(rig) if fap not in LIDS]
    assert len(cases) >= 10
    for fap, end in cases:
        path = _point_path(h, rig, fap, end, fractions)
        limit = abs(rig.fold_limit(fap, end > 0) / end)
        step = np.linalg.norm(commanded(rig, fap, end)) * (fractions[1] - fractions[0])
        # the ease: smoothstep over a tenth of the range, at most 1.5 x its height per tenth
        ease = 1.5 * max(0.0, 0.5 - limit) / 0.1
        assert np.abs(np.diff(path)).max() <= (1.2 + ease) * step, (fap, end)
        held = fractions >= max(limit, 0.6) + 1e-9
        if held.sum() > 1:
            assert np.ptp(path[held]) <= 1e-9 * path.max(), (fap, end)


def test_past_its_range_end_a_fap_holds_at_its_limit(face):
    """A value past the range end is never more than the range end, or the FAP's limit."""
    h, rig = face
    for row in TABLE[2:]:
        fap = row["number"]
        for end in row["range"]:
            limit = rig.fold_limit(fap, end > 0) if end else None
            if limit is None or abs(limit / end) < 0.6:
                continue
            past = rig.evaluate(one(fap, 1.5 * end))["skin"].copy()
            assert rig.last_report["folds_left"] == 0, (fap, end)
            assert rig.last_report["saturated_faps"] == [fap]
            at = rig.evaluate(one(fap, limit))["skin"]
            assert np.abs(past - at).max() <= 1e-9 * np.abs(at).max(), (fap, end)


def test_a_fap_below_half_its_range_is_not_scaled_by_its_partner_saturating(face):
    """A frown with one brow at 45% and the other driven past its limit: each FAP saturates
    on its own, so the first brow keeps its value and the second moves without jumps."""
    h, rig = face
    rest = h.skin_vertices
    p37 = point_of(h, TABLE[36]["fdp"])[1]
    p38 = point_of(h, TABLE[37]["fdp"])[1]
    values = np.linspace(400, 800, 21)
    path, saturated = [], 0
    for v38 in values:
        out = rig.evaluate(one(37, 405) + one(38, v38))["skin"]
        saturated += 38 in rig.last_report["saturated_faps"]
        assert 37 not in rig.last_report["saturated_faps"]
        path.append(np.linalg.norm(out[p38] - rest[p38]))
        assert np.linalg.norm(out[p37] - rest[p37]) > 0.9 * np.linalg.norm(commanded(rig, 37, 405))
    assert saturated >= 5
    step = np.linalg.norm(commanded(rig, 38, values[1] - values[0]))
    assert np.abs(np.diff(path)).max() <= 2 * step


def test_saturated_frame_does_not_depend_on_the_frame_before(face):
    h, rig = face
    end = TABLE[38]["range"][0]
    f = one(39, end)
    rig.evaluate(one(39, 0.99 * end))  # near: a frame of a track
    after_near = rig.evaluate(f)["skin"].copy()
    rig.evaluate(one(5, TABLE[4]["range"][1]))
    after_far = rig.evaluate(f)["skin"]
    assert rig.last_report["saturation"] < 1.0
    assert np.array_equal(after_near, after_far)


def test_freed_skin_stays_near_the_folds_the_head_stays_put(face):
    """Freeing still skin must not let relaxation translate the head: skin far from a muscle
    FAP's point moves no more after relaxation than before it."""
    from fapmuscle.core import _core

    h, rig = face
    rest = h.skin_vertices
    s = _core.RigSettings()
    s.fold_rounds = 0
    raw = _core.FaceRig(rest, h.skin_polygons, h.feature_points, regions=h.regions,
                        parts=h.parts, settings=s)
    for fap in sorted({m["fap"] for m in rig.muscles}):
        vi = h.feature_points[TABLE[fap - 1]["fdp"]]["vertex"]
        for end in TABLE[fap - 1]["range"]:
            if not end:
                continue
            before = np.linalg.norm(raw.evaluate(one(fap, end))["skin"] - rest, axis=1)
            after = np.linalg.norm(rig.evaluate(one(fap, end))["skin"] - rest, axis=1)
            far = np.linalg.norm(rest - rest[vi], axis=1) > 4 * before.max()
            if far.any():
                assert after[far].max() <= before[far].max() + 1e-9 * before.max(), (fap, end)


# The lower lip's and the corners' FAPs, whose points the jaw carries.
JAW_CARRIED = (5, 10, 12, 16, 52, 57, 59)
JAW_OPEN = 300  # open_jaw, MNS: a third of its range


def test_lip_faps_are_measured_from_the_neutral_face(face):
    """With the jaw open, a lower-lip FAP sent lands its point where the standard says, from the
    neutral face (the jaw's carry taken off); not sent, the point rides on the jaw."""
    h, rig = face
    rest = h.skin_vertices
    jaw_only = rig.evaluate(one(3, JAW_OPEN), copy=True)["skin"] - rest
    for fap in JAW_CARRIED:
        vi = point_of(h, TABLE[fap - 1]["fdp"])[1]
        axis = TABLE[fap - 1]["axis"]
        carry = jaw_only[vi, axis]
        for value in (0.5 * v for v in half_range_values(fap)):  # a quarter of the range
            f = one(3, JAW_OPEN)
            f[fap - 1] = value
            moved = rig.evaluate(f)["skin"][vi] - rest[vi]
            want = commanded(rig, fap, value)[axis]
            assert abs(moved[axis] - want) < 0.05 * abs(want), (fap, value, moved[axis], want)
            assert abs(carry) > 0.1 * abs(want) or fap in (12, 59), (fap, carry)  # the jaw moves it
    mouth = [point_of(h, p)[1] for p in ("2.2", "2.3")]
    assert jaw_only[mouth[1], 2] - jaw_only[mouth[0], 2] < -0.5 * JAW_OPEN * rig.fapu["MNS"]


def test_faps_added_to_the_jaw_when_asked(face):
    """faps_from_neutral off: a lower-lip FAP moves its point that far past where the jaw put it
    (Xface's player)."""
    h, _ = face
    rig = _core.FaceRig(h.skin_vertices, h.skin_polygons, h.feature_points, regions=h.regions,
                        parts=h.parts,
                        settings=_core.RigSettings.from_dict({"faps_from_neutral": False}))
    rest = h.skin_vertices
    vi = point_of(h, "2.3")[1]
    jaw_only = rig.evaluate(one(3, JAW_OPEN), copy=True)["skin"][vi] - rest[vi]
    f = one(3, JAW_OPEN)
    f[4] = -200  # raise_b_midlip
    moved = rig.evaluate(f)["skin"][vi] - rest[vi]
    want = jaw_only[2] + commanded(rig, 5, -200)[2]
    assert moved[2] == pytest.approx(want, rel=0.05)


def test_jaw_relative_values_are_what_the_muscles_get(face):
    """rig.jaw_relative: a lower-lip FAP sent with the jaw less the jaw's carry in its FAPU (the
    weight a linear mix of one-FAP shapes needs); FAPs not sent, and without the jaw, as given."""
    h, rig = face
    vi = point_of(h, "2.3")[1]
    carry = (rig.evaluate(one(3, JAW_OPEN), copy=True)["skin"][vi] - h.skin_vertices[vi])[2]
    f = np.stack([one(3, JAW_OPEN), one(5, -200), one(3, JAW_OPEN)])
    f[2, 4] = -200
    out = rig.jaw_relative(f)
    assert np.array_equal(out[:2], f[:2])
    want = -200 - TABLE[4]["sign"] * carry / rig.fapu["MNS"]
    assert out[2, 4] == pytest.approx(want, rel=1e-6) and out[2, 2] == JAW_OPEN
