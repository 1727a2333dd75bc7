"""The Rig API of _core (docs/ARCHITECTURE.md) and fapmuscle.rigging on the sample head."""

import threading

import numpy as np
import pytest

from fapmuscle.errors import FapmuscleError
from rig_support import head, one

N = 2500


@pytest.fixture(scope="module")
def h():
    return head(N)


@pytest.fixture
def rig(core, h):
    return core.FaceRig(h.skin_vertices, h.skin_polygons, h.feature_points, regions=h.regions,
                        parts=h.parts)


def test_regions_and_settings_round_trip(core):
    assert list(core.REGIONS)[:3] == ["other", "lips", "cheeks"]
    s = core.RigSettings()
    s.set_region("lips", k_s=2.5, muscle_gain=0.5)
    s.regions["brows"].k_b = 0.7
    s.muscles.zone_angle = 1.2
    s.dpa.jaw_pivot = (0.0, 0.01, -0.05)
    s.fold_locality, s.fold_saturation_steps = 0.7, 5
    s.muscles.region_fade, s.muscles.paired_band = 0.25, 0.5
    d = s.to_dict()
    assert d["regions"]["lips"]["k_s"] == 2.5 and d["regions"]["brows"]["k_b"] == 0.7
    assert (d["fold_locality"], d["fold_saturation_steps"]) == (0.7, 5)
    assert (d["muscles"]["region_fade"], d["muscles"]["paired_band"]) == (0.25, 0.5)
    back = core.RigSettings.from_dict(d)
    assert back.to_dict() == d
    with pytest.raises(ValueError, match="unknown region 'lip'"):
        s.set_region("lip", k_s=1)
    with pytest.raises(ValueError, match="unknown parameter 'ks'"):
        s.set_region("lips", ks=1)
    with pytest.raises(ValueError, match="rest_scale"):
        core.RigSettings.from_dict({"regions": {"lips": {"rest_scale": 0}}})
    with pytest.raises(ValueError, match="region_fade"):
        core.RigSettings.from_dict({"muscles": {"region_fade": float("inf")}})
    with pytest.raises(ValueError, match="fold_locality"):
        core.RigSettings.from_dict({"fold_locality": -1.0})
    with pytest.raises(ValueError, match="fold_saturation_steps"):
        core.RigSettings.from_dict({"fold_saturation_steps": -1})


def test_evaluate_returns_read_only_views_of_the_rig_buffers(rig, h):
    a = rig.evaluate(one(3, 300))
    assert set(a) == {"skin", *h.parts}
    assert a["skin"].shape == (rig.vertex_count, 3) and a["skin"].dtype == np.float64
    assert not a["skin"].flags.writeable
    b = rig.evaluate(one(3, 200))
    assert np.shares_memory(a["skin"], b["skin"])  # no copy: the same buffer, updated


def test_fapu_report_and_properties(rig, h):
    assert set(rig.fapu) == {"MNS", "MW", "ES", "ENS", "IRISD", "AU"}
    es = abs(h.feature_points["3.5"]["co"][0] - h.feature_points["3.6"]["co"][0])
    assert rig.fapu["ES"] == pytest.approx(es / 1024)
    assert rig.fapu["AU"] == 1e-5
    rig.evaluate(one(4, 200))
    rep = rig.last_report
    assert rep["iterations"] >= 0 and rep["energy"] > 0
    assert set(rig.eye_centers) == {"eyeball_l", "eyeball_r"}
    centre = np.array(h.part_info["eyeball_l"]["center"])
    assert np.allclose(rig.eye_centers["eyeball_l"], centre, atol=1e-9)
    assert rig.vertex_count == len(h.skin_vertices)


def test_jaw_pivot_is_settable_and_changes_the_jaw(rig, h):
    chin = h.feature_points["2.1"]["vertex"]
    low = h.feature_points["2.10"]["vertex"]
    before = rig.evaluate(one(3, 400))["skin"][low].copy()
    p = np.array(rig.jaw_pivot)
    rig.jaw_pivot = tuple(p + [0, 0.03, 0.02])
    assert np.allclose(rig.jaw_pivot, p + [0, 0.03, 0.02])
    out = rig.evaluate(one(3, 400))["skin"]
    assert not np.allclose(out[low], before)
    # 2.1 still lands where open_jaw puts it
    assert out[chin][2] - h.skin_vertices[chin][2] == pytest.approx(-400 * rig.fapu["MNS"],
                                                                     rel=1e-6)


def test_muscles_are_editable(rig):
    ms = rig.muscles
    assert len(ms) > 50
    first = dict(ms[0])
    assert set(first) >= {"fap", "v1", "v2", "phi", "rs", "rf", "k", "gain"}
    before = rig.evaluate(one(first["fap"], 200))["skin"].copy()
    for m in ms:
        if m["fap"] == first["fap"]:
            m["phi"] *= 0.6
            m["gain"] = 2.0
    rig.muscles = ms
    assert rig.muscles[0]["phi"] == pytest.approx(first["phi"] * 0.6)
    after = rig.evaluate(one(first["fap"], 200))["skin"]
    assert not np.allclose(before, after)
    ms[0]["rf"] = ms[0]["rs"] * 0.5
    with pytest.raises(ValueError, match="muscle 0"):
        rig.set_muscles(ms)


def test_missing_tongue_is_reported_unsupported(core, h):
    parts = {k: v for k, v in h.parts.items() if k != "tongue"}
    rig = core.FaceRig(h.skin_vertices, h.skin_polygons, h.feature_points, parts=parts)
    for fap in (43, 44, 45, 46, 47):
        assert "no tongue part" in rig.unsupported_faps[fap]
    # eyeball FAPs without eyeballs, pupils too
    bare = core.FaceRig(h.skin_vertices, h.skin_polygons, h.feature_points)
    assert "eyeball_l" in bare.unsupported_faps[23]
    assert 29 in bare.unsupported_faps


def test_errors_name_the_element(core, h):
    v, p, fp = h.skin_vertices, h.skin_polygons, h.feature_points
    with pytest.raises(ValueError, match=r"polygon 1 uses vertex"):
        core.FaceRig(v, [p[0], [0, 1, 10**7]], fp)
    with pytest.raises(ValueError, match="feature point 2.1: vertex"):
        core.FaceRig(v, p, {**fp, "2.1": 10**7})
    with pytest.raises(ValueError, match="unknown part 'tooth'"):
        core.FaceRig(v, p, fp, parts={"tooth": h.parts["tongue"]})
    with pytest.raises(ValueError, match="region id"):
        core.FaceRig(v, p, fp, regions=np.full(len(v), 99, dtype=np.int32))
    rig = core.FaceRig(v, p, fp)
    with pytest.raises(ValueError, match="68 values"):
        rig.evaluate(np.zeros(5))
    with pytest.raises(ValueError, match="viseme_select1"):
        rig.evaluate(np.zeros(68), viseme=(20, 0, 63))
    bad = np.zeros(68)
    bad[5] = np.nan
    with pytest.raises(ValueError, match=r"FAP 6 \(stretch_l_cornerlip\)"):
        rig.evaluate(bad)


def test_regions_are_derived_when_not_given(core, h):
    rig = core.FaceRig(h.skin_vertices, h.skin_polygons, h.feature_points, parts=h.parts)
    assert rig.unsupported_faps == {}
    out = rig.evaluate(one(4, 200))["skin"]
    vi = h.feature_points["2.2"]["vertex"]
    assert out[vi][2] - h.skin_vertices[vi][2] == pytest.approx(-200 * rig.fapu["MNS"], rel=1e-6)


def test_visemes_and_expressions_compose_low_level_faps(rig, h):
    rest = h.skin_vertices
    chin = h.feature_points["2.1"]["vertex"]
    a = rig.evaluate(np.zeros(68), viseme=(10, 0, 63))["skin"]  # "a": jaw open
    assert a[chin][2] < rest[chin][2] - 100 * rig.fapu["MNS"]
    corner = h.feature_points["8.3"]["vertex"]
    joy = rig.evaluate(np.zeros(68), expression=(1, 63, 0, 0))["skin"][corner].copy()
    assert joy[2] > rest[corner][2]  # corners up
    half = rig.evaluate(np.zeros(68), expression=(1, 31.5, 0, 0))["skin"][corner]
    assert 0.3 < (half[2] - rest[corner][2]) / (joy[2] - rest[corner][2]) < 0.7
    # combined with a low-level FAP in the same frame, the values add at the point (the fields
    # are scaled jointly, so the cheekbone lands at joy's lift plus the extra, to a few percent)
    cheek = h.feature_points["5.3"]["vertex"]
    joy_cheek = rig.evaluate(np.zeros(68), expression=(1, 63, 0, 0))["skin"][cheek].copy()
    both = rig.evaluate(one(41, 100), expression=(1, 63, 0, 0))["skin"][cheek]
    assert both[2] - joy_cheek[2] == pytest.approx(100 * rig.fapu["ENS"], rel=0.05)


def test_evaluate_track_equals_sequential_evaluation(core, h):
    frames = 6
    values = np.zeros((frames, 68))
    values[:, 2] = np.linspace(0, 500, frames)
    values[:, 11] = np.linspace(0, 200, frames)
    track = core.FapTrack(25.0, values)
    a = core.FaceRig(h.skin_vertices, h.skin_polygons, h.feature_points, parts=h.parts)
    b = core.FaceRig(h.skin_vertices, h.skin_polygons, h.feature_points, parts=h.parts)
    out = a.evaluate_track(track)
    assert out.shape == (frames, len(h.skin_vertices), 3)
    for f in range(frames):
        assert np.array_equal(out[f], b.evaluate(values[f])["skin"])
    parts = a.evaluate_track_parts(track)
    assert parts["teeth_lower"].shape == (frames, len(h.parts["teeth_lower"][0]), 3)


def test_rigs_evaluate_in_parallel_threads(core, h):
    rigs = [core.FaceRig(h.skin_vertices, h.skin_polygons, h.feature_points) for _ in range(2)]
    expect = rigs[0].evaluate(one(3, 300))["skin"].copy()
    rigs[0].evaluate(np.zeros(68))
    results = [None, None]

    def work(i):
        for _ in range(3):
            results[i] = rigs[i].evaluate(one(3, 300))["skin"].copy()

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert np.allclose(results[0], expect) and np.allclose(results[1], expect)


def test_one_rig_shared_by_threads_gives_each_its_own_frame(core, h):
    """evaluate(copy=True) copies the frame under the rig's lock: two threads alternating two
    poses on one rig each get their own pose whole, never the other's or a mix; the muscle,
    jaw and eye getters wait for the lock too."""
    rig = core.FaceRig(h.skin_vertices, h.skin_polygons, h.feature_points, parts=h.parts)
    poses = [one(3, 300), one(3, 0)]
    expect = [rig.evaluate(f, copy=True) for f in poses]
    assert not np.shares_memory(expect[0]["skin"], rig.evaluate(poses[0])["skin"])
    scale = np.ptp(h.skin_vertices, axis=0).max()
    bad = []

    def work(i):
        for _ in range(20):
            out = rig.evaluate(poses[i], copy=True)
            for name, a in out.items():
                if np.abs(a - expect[i][name]).max() > 1e-3 * scale:
                    bad.append((i, name))
            assert rig.muscles and rig.jaw_pivot and rig.eye_centers is not None

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not bad


def test_build_rig_checks_inputs(h):
    from fapmuscle.rigging import build_rig

    rig = build_rig(h.skin_vertices, h.skin_polygons, h.feature_points, parts=h.parts,
                    settings={"regions": {"lips": {"k_s": 2.0}}, "max_iterations": 5})
    assert rig.unsupported_faps == {}
    with pytest.raises(FapmuscleError, match="polygon 0 has 2 corners"):
        build_rig(h.skin_vertices, [[0, 1]], h.feature_points)
    with pytest.raises(FapmuscleError, match="feature point 2.1: vertex"):
        build_rig(h.skin_vertices, h.skin_polygons, {**h.feature_points, "2.1": -5})
    with pytest.raises(FapmuscleError, match="part 'teeth'"):
        build_rig(h.skin_vertices, h.skin_polygons, h.feature_points,
                  parts={"teeth": h.parts["tongue"]})
    with pytest.raises(FapmuscleError, match="rig settings"):
        build_rig(h.skin_vertices, h.skin_polygons, h.feature_points, settings={"bogus": 1})
    with pytest.raises(FapmuscleError, match="no FAPU feature points"):
        build_rig(h.skin_vertices, h.skin_polygons, {"11.1": 0})


def test_eye_center_override_moves_the_turning_point(core, h):
    rig = core.FaceRig(h.skin_vertices, h.skin_polygons, h.feature_points, parts=h.parts)
    centre = np.array(rig.eye_centers["eyeball_l"])
    yaw = one(23, 20000)  # yaw_l_eyeball, 0.2 rad
    moved = centre + np.array([0.0, 0.004, 0.0])  # 4 mm deeper
    rig.set_eye_center("eyeball_l", tuple(moved))
    assert np.allclose(rig.eye_centers["eyeball_l"], moved)
    ball_rest = np.asarray(h.parts["eyeball_l"][0])
    ball = rig.evaluate(yaw)["eyeball_l"]
    # a rotation about the new centre keeps every vertex's distance from it
    assert np.allclose(np.linalg.norm(ball - moved, axis=1),
                       np.linalg.norm(ball_rest - moved, axis=1), atol=1e-9)
    with pytest.raises(ValueError, match="eyeball_x"):
        rig.set_eye_center("eyeball_x", (0, 0, 0))


def test_fold_limit_is_a_value_inside_the_range_or_none(core, rig, h):
    """The value past which a FAP saturates: where it alone starts to fold, or its range end."""
    limit = rig.fold_limit(39, positive=False)  # puff_l_cheek sucked in: folds before -900
    assert limit is not None and -900 < limit < 0
    assert rig.fold_limit(39, positive=False) == limit  # found once, kept
    rig.evaluate(one(39, -900))
    assert rig.last_report["saturated_faps"] == [39]
    assert 900 * rig.last_report["saturation"] == pytest.approx(-limit, rel=1e-12)
    assert rig.fold_limit(3, positive=True) == 1080  # open_jaw folds nothing up to its end
    assert rig.fold_limit(48, positive=True) is None  # head pitch folds no skin
    assert rig.fold_limit(3, positive=False) is None  # open_jaw has no negative side
    s = core.RigSettings()
    s.fold_saturation_steps = 0
    off = core.FaceRig(h.skin_vertices, h.skin_polygons, h.feature_points, regions=h.regions,
                       parts=h.parts, settings=s)
    assert off.fold_limit(39, positive=False) is None
    with pytest.raises(ValueError, match="FAP 1 is not 3..68"):
        rig.fold_limit(1)


def test_fold_limits_follow_the_rig_when_it_changes(core, rig, h):
    before = rig.fold_limit(39, positive=False)
    muscles = rig.muscles
    for m in [m for m in muscles if m["fap"] == 39][1::2]:
        m["gain"] *= 0.25  # every other muscle of puff_l_cheek's set weaker: another field
    rig.muscles = muscles
    fresh = core.FaceRig(h.skin_vertices, h.skin_polygons, h.feature_points, regions=h.regions,
                         parts=h.parts)
    fresh.muscles = muscles
    assert rig.fold_limit(39, positive=False) == fresh.fold_limit(39, positive=False) != before
