"""Feature points by fitting on the heads users bring: ICT-FaceKit's production head (one
object: skin with mouth and eye sockets, parts beside it) against the kit's own landmarks,
MakeHuman's standing body, and a re-fit around points the user fixed."""

import json

import numpy as np
import pytest

from fapmuscle.detect import detect_feature_points
from fapmuscle.io.axes import to_blender
from fapmuscle.io.obj import ObjFile

ICT_SKIN = 14062  # the skin part's vertices come first in the kit's OBJ
# Measured on the ICT head: median 1.6%, 22 of 24 within 3%, all within 5% (README).
ICT_MEDIAN = 2.0  # % of the head's width
ICT_WITHIN_3 = 22
ICT_WITHIN_5 = 24
# With its eyeballs given: median 1.55%, all 24 within 3% (the brow ridge, found above the eye
# openings, guides the fit), the lids and eye corners 0.9-1.6%.
ICT_MEDIAN_WITH_EYES = 1.7
ICT_WITHIN_3_WITH_EYES = 24
ICT_LIDS = 2.0


def _obj(path):
    obj = ObjFile(path)
    V = obj.vertices @ np.asarray(to_blender("+Z", "+Y")).T
    return V, obj


@pytest.fixture(scope="module")
def ict(shared_data):
    folder = shared_data / "faces" / "ict"
    if not (folder / "generic_neutral_mesh.obj").exists():
        pytest.skip(f"{folder} is absent")
    V, obj = _obj(folder / "generic_neutral_mesh.obj")
    polys = [p for ps in obj.objects.values() for p in ps]
    ref = json.loads((folder / "fp_reference.json").read_text())["feature_points"]
    truth = {k: np.asarray(v["co"]) for k, v in ref.items()}
    skin = V[:ICT_SKIN]
    eyes = np.mean([truth[k][2] for k in ("3.7", "3.11")])
    width = float(np.ptp(skin[np.abs(skin[:, 2] - eyes) < 0.05 * np.ptp(skin[:, 2]), 0]))
    return V, polys, truth, width


def _errors(points, truth, width):
    return {k: 100 * np.linalg.norm(np.asarray(points[k]["co"]) - c) / width
            for k, c in truth.items()}


def test_ict_whole_object_against_the_kits_landmarks(ict):
    V, polys, truth, width = ict
    r = detect_feature_points(V, polys)  # one object: the skin is found among the loose parts
    err = _errors(r["points"], truth, width)
    assert np.median(list(err.values())) <= ICT_MEDIAN, err
    assert sum(e <= 5 for e in err.values()) >= ICT_WITHIN_5, err
    assert sum(e <= 3 for e in err.values()) >= ICT_WITHIN_3, err
    for p in r["points"].values():  # every skin point is on the skin part, not a lash or tooth
        assert p["vertex"] < ICT_SKIN
    assert r["fit"]["accepted"] > 0.8 and r["fit"]["iterations"] > 0


def test_ict_with_its_eyeballs_the_sockets_open_at_the_lids(ict):
    """Given the eyeball parts (as Build Face Rig gives them), the skin lining their sockets is
    left out: the lids' margins become eye openings for the fit and the rules."""
    from fapmuscle.parts import find

    V, polys, truth, width = ict
    pieces, kinds = find({"ict": (V, polys)})
    parts = {n: (np.vstack([p.vertices for p, (k, _) in zip(pieces, kinds) if k == n]), [])
             for n in ("eyeball_l", "eyeball_r")}
    skin_polys = [p for p in polys if max(p) < ICT_SKIN]
    r = detect_feature_points(V[:ICT_SKIN], skin_polys, parts=parts)
    err = _errors(r["points"], truth, width)
    assert np.median(list(err.values())) <= ICT_MEDIAN_WITH_EYES, err
    assert sum(e <= 3 for e in err.values()) >= ICT_WITHIN_3_WITH_EYES, err
    for k in ("3.1", "3.2", "3.3", "3.4", "3.7", "3.8", "3.11", "3.12"):
        assert err[k] <= ICT_LIDS, (k, err[k])
    assert not any("eye openings" in w for w in r["warnings"]), r["warnings"]


def test_makehuman_with_its_eyeballs_finds_the_lids(shared_data):
    """MakeHuman's body runs its lids on into socket bags too: given its eye objects, the lids'
    margins become openings, and the sockets' backs are not taken for them."""
    from fapmuscle.detect import sockets
    from fapmuscle.detect.fit import Head

    path = shared_data / "faces" / "makehuman" / "makehuman_base.obj"
    if not path.exists():
        pytest.skip(f"{path} is absent")
    V, obj = _obj(path)
    parts = {}
    for kind, name in (("eyeball_l", "eye_l"), ("eyeball_r", "eye_r")):
        parts[kind] = (V[sorted({v for p in obj.objects[name] for v in p})], [])
    balls = sockets.eyeballs(parts)
    assert len(balls) == 2
    head = Head(V, obj.objects["body"], None, balls)
    assert len(head.surf.loops) == 3, "the neck's crop and the two eyes, no socket backs"
    r = detect_feature_points(V, obj.objects["body"], parts=parts)
    for fdp, (c, radius) in (("3.1", balls[0]), ("3.3", balls[0]), ("3.2", balls[1]),
                             ("3.4", balls[1])):
        q = np.asarray(r["points"][fdp]["co"])
        assert c[1] - q[1] > 0.8 * radius, fdp  # on the eyeball's front (the face looks -Y)
        assert np.linalg.norm(q - c) < 1.3 * radius, fdp
        assert r["points"][fdp]["confidence"] >= 0.8, fdp


def test_sockets_need_both_eyeballs_and_real_spheres():
    from fapmuscle.detect import sockets

    rng = np.random.default_rng(0)
    d = rng.normal(size=(200, 3))
    ball = d / np.linalg.norm(d, axis=1, keepdims=True) * 1.2 + [3.0, 0.0, 0.0]
    c, r = sockets.sphere(ball)
    assert np.allclose(c, [3, 0, 0]) and r == pytest.approx(1.2)
    disc = np.c_[rng.uniform(-1, 1, (200, 2)), np.zeros(200)]
    assert sockets.sphere(disc) is None
    assert sockets.sphere(ball[:5]) is None
    assert sockets.eyeballs({"eyeball_l": (ball, [])}) == []  # one eye: no socket is opened
    assert len(sockets.eyeballs({"eyeball_l": (ball, []), "eyeball_r": (ball - [6, 0, 0], [])})) == 2


def test_ict_refit_keeps_fixed_points_and_moves_the_rest(ict):
    V, polys, truth, width = ict
    free = detect_feature_points(V, polys, method="fit")
    fixed = {k: truth[k] for k in ("4.1", "4.2", "4.3", "4.4", "4.5", "4.6", "2.1")}
    r = detect_feature_points(V, polys, fixed=fixed)
    assert r["fit"]["fixed"] == sorted(fixed)
    for k, co in fixed.items():
        assert np.linalg.norm(np.asarray(r["points"][k]["co"]) - co) < 0.005 * width, k
        assert r["points"][k]["confidence"] == 1.0
    moved = [np.linalg.norm(np.asarray(r["points"][k]["co"]) - free["points"][k]["co"])
             for k in ("4.1", "4.3", "4.5")]
    assert max(moved) > 0  # the fixed points were not where the free fit had them


def test_makehuman_body_rigs_its_head(shared_data):
    path = shared_data / "faces" / "makehuman" / "makehuman_base.obj"
    if not path.exists():
        pytest.skip(f"{path} is absent")
    V, obj = _obj(path)
    r = detect_feature_points(V, obj.objects["body"])  # auto: the rules cannot read a body
    pts = {k: np.asarray(p["co"]) for k, p in r["points"].items()}
    height = np.ptp(V[:, 2])
    # the face's points are on the head (the top sixth of a standing body), upright
    for k in ("9.3", "2.1", "3.11", "3.8", "2.2", "2.3", "8.3", "4.1"):
        assert pts[k][2] > V[:, 2].max() - height / 6, k
    assert pts["4.1"][2] > pts["3.11"][2] > pts["9.3"][2] > pts["2.2"][2] > pts["2.1"][2]
    assert pts["3.11"][0] > 0 > pts["3.8"][0]  # the face's left is +X
    assert pts["9.3"][1] < pts["7.1"][1]  # the nose is in front of the head's centre


def test_sure_points_are_within_three_percent(ict):
    V, polys, truth, width = ict
    r = detect_feature_points(V, polys)
    err = _errors(r["points"], truth, width)
    sure = {k: round(e, 1) for k, e in err.items() if r["points"][k]["confidence"] >= 0.8}
    assert all(e <= 3.0 for e in sure.values()), sure
