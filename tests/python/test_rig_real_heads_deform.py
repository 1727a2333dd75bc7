"""Deformation on a production head whose lips touch in the neutral: ICT-FaceKit's skin part (its
skin runs on past the lips into a mouth socket), rigged with the kit's 24 reference points and
the other points fitted. The lips must be told apart along the skin, not by their height alone.
Also the sample head rigged as a user's face is: a pucker must not squeeze its middle."""

import json

import numpy as np
import pytest

from rig_support import inverted_polygons

ICT_SKIN = 14062  # the skin part's vertices come first in the kit's OBJ
POSES = [("viseme", v) for v in range(1, 15)] + [("expression", e) for e in range(1, 7)]
LIPS_ASIDE = 0.75  # MNS0 above and below the mouth line: lips that pucker may fold at the middle
# degrees; measured on ICT at most 11 (disgust's wrinkled nose); viseme 14 creased the face from
# the chin up the nose by 40 when both lip corners' wide fields reached past the midline
MAX_CREASE = 15.0


@pytest.fixture(scope="module")
def ict(core, shared_data):
    folder = shared_data / "faces" / "ict"
    if not (folder / "generic_neutral_mesh.obj").exists():
        pytest.skip(f"{folder} is absent")
    from fapmuscle.detect import detect_feature_points
    from fapmuscle.io.axes import to_blender
    from fapmuscle.io.obj import ObjFile

    obj = ObjFile(folder / "generic_neutral_mesh.obj")
    V = (obj.vertices @ np.asarray(to_blender("+Z", "+Y")).T)[:ICT_SKIN].copy()
    polys = [list(map(int, p)) for ps in obj.objects.values() for p in ps if max(p) < ICT_SKIN]
    ref = json.loads((folder / "fp_reference.json").read_text())["feature_points"]
    found = detect_feature_points(V, polys, fixed={k: np.asarray(p["co"]) for k, p in ref.items()})
    points = {}
    for fdp, p in found["points"].items():
        if fdp in ref and len(ref[fdp]["vertices"]) == 1:
            points[fdp] = int(ref[fdp]["vertices"][0])  # the kit's own vertex
        elif p["object"] == "skin" and p["vertex"] >= 0:
            points[fdp] = int(p["vertex"])
        elif p["object"] == "skin":
            points[fdp] = tuple(p["co"])
    return V, polys, points


def _rig(core, ict, **muscles):
    V, polys, points = ict
    s = core.RigSettings()
    for k, v in muscles.items():
        setattr(s.muscles, k, v)
    return core.FaceRig(V, polys, points, settings=s)


@pytest.fixture(scope="module")
def rig(core, ict):
    return _rig(core, ict)


def _pose(rig, kind, n):
    z = np.zeros(68)
    if kind == "viseme":
        return rig.evaluate(z, viseme=(n, n, 63))["skin"].copy()
    return rig.evaluate(z, expression=(n, 63, 0, 0))["skin"].copy()


def _mns0(rig):
    return 1024 * rig.fapu["MNS"]


def _lip_gap(ict, out):
    V, _, points = ict
    up, lo = points["2.2"], points["2.3"]
    return (out[up, 2] - out[lo, 2]) - (V[up, 2] - V[lo, 2])


def test_the_lips_touch_in_the_neutral(ict, rig):
    V, _, points = ict
    assert np.linalg.norm(V[points["2.2"]] - V[points["2.3"]]) < 0.1 * _mns0(rig)


def test_viseme_a_opens_the_touching_lips_by_what_it_commands(ict, rig):
    out = _pose(rig, "viseme", 10)
    # 'a' drops the jaw by 520 MNS and raises the upper lip by 60: the inner lips part by their sum
    commanded = (520 + 60) / 1024
    gap = _lip_gap(ict, out) / _mns0(rig)
    assert gap >= 0.4, gap
    assert gap >= 0.9 * commanded, (gap, commanded)


def test_the_jaw_leaves_the_upper_lip_where_it_is(core, ict, rig):
    V, _, points = ict
    f = np.zeros(68)
    f[2] = 400  # open_jaw, MNS
    out = rig.evaluate(f)["skin"]
    assert np.linalg.norm(out[points["2.2"]] - V[points["2.2"]]) < 0.02 * _mns0(rig)
    # by height alone the jaw took the upper lip's edge, within a hair of the mouth line, along
    by_height = _rig(core, ict, lip_split=0.0).evaluate(f)["skin"]
    assert np.linalg.norm(by_height[points["2.2"]] - V[points["2.2"]]) > 0.05 * _mns0(rig)


def _lip_strain(ict, out, rig):
    """The largest displacement difference over an edge's rest length on the lips between the
    corners: a lip torn into a jagged edge has neighbours moving far apart."""
    V, polys, points = ict
    mns = _mns0(rig)
    lip = V[points["2.2"]]
    near = ((np.abs(V[:, 0] - lip[0]) < abs(V[points["8.3"], 0] - lip[0]))
            & (np.abs(V[:, 2] - lip[2]) < 0.4 * mns) & (V[:, 1] < lip[1] + 0.6 * mns))
    E = np.array(sorted({(min(a, b), max(a, b)) for p in polys for a, b in zip(p, p[1:] + p[:1])}))
    E = E[near[E[:, 0]] & near[E[:, 1]]]
    D = out - V
    return (np.linalg.norm(D[E[:, 0]] - D[E[:, 1]], axis=1)
            / np.linalg.norm(V[E[:, 0]] - V[E[:, 1]], axis=1)).max()


def test_disgust_raises_the_upper_lip_without_tearing_it(core, ict, rig):
    strain = _lip_strain(ict, _pose(rig, "expression", 5), rig)
    assert strain < 1.0, strain
    by_height = _lip_strain(ict, _pose(_rig(core, ict, lip_split=0.0), "expression", 5), rig)
    assert by_height > 2 * strain, (by_height, strain)  # the case this guards against


@pytest.mark.parametrize("kind,n", POSES)
def test_no_fold_at_full_intensity(ict, rig, kind, n):
    V, polys, _ = ict
    out = _pose(rig, kind, n)
    assert rig.last_report["folds_left"] == 0
    assert len(inverted_polygons(V, out, polys)) == 0


def _vertex_normals(X, polys):
    n = np.zeros_like(X)
    for p in polys:
        q = X[p]
        n[p] += np.cross(q, np.roll(q, -1, axis=0)).sum(axis=0)
    return n / np.linalg.norm(n, axis=1, keepdims=True)


def _midline_crease(ict, rig, out):
    """The largest change (degrees) of the angle between the normals of the front skin at a
    hair's width each side of the midline, from the chin to the brows, lips aside (a pucker rounds
    them): a crease shades one half of the face differently from the other."""
    V, polys, points = ict
    mns = _mns0(rig)
    lip = V[points["2.2"]]
    n0, n = _vertex_normals(V, polys), _vertex_normals(out, polys)
    worst = 0.0
    for dz in np.arange(-1.5, 4.01, 0.25):
        if abs(dz) < LIPS_ASIDE:
            continue
        row = np.flatnonzero((np.abs(V[:, 2] - lip[2] - dz * mns) < 0.04 * mns)
                             & (V[:, 1] < lip[1] + 2.5 * mns))
        for off in (0.05, 0.12):
            sides = [row[np.abs(V[row, 0] - lip[0] - s * off * mns) < 0.03 * mns] for s in (1, -1)]
            if min(map(len, sides)) == 0:
                continue
            a, b = (s[np.argmin(V[s, 1])] for s in sides)  # the front-most: skin, not a cavity
            angle = lambda m: np.degrees(np.arccos(np.clip(m[a] @ m[b], -1, 1)))  # noqa: E731
            worst = max(worst, angle(n) - angle(n0))
    return worst


@pytest.mark.parametrize("kind,n", POSES)
def test_no_midline_crease_at_full_intensity(ict, rig, kind, n):
    assert _midline_crease(ict, rig, _pose(rig, kind, n)) < MAX_CREASE


def test_the_mouth_socket_follows_the_jaw_without_folding(ict, rig):
    """open_jaw at its range end: the socket's floor behind the lower lip goes down with the jaw,
    its roof stays with the skull, and no polygon of the skin folds."""
    V, polys, points = ict
    mns = _mns0(rig)
    f = np.zeros(68)
    f[2] = 1080  # open_jaw's range end, MNS
    out = rig.evaluate(f)["skin"]
    assert rig.last_report["folds_left"] == 0
    assert len(inverted_polygons(V, out, polys)) == 0
    lip, up, lo = V[points["2.2"]], V[points["2.2"], 2], V[points["2.3"], 2]
    drop = V[points["2.3"], 2] - out[points["2.3"], 2]
    mouth = 0.5 * (up + lo)
    inside = ((V[:, 1] > lip[1] + 0.4 * mns) & (V[:, 1] < lip[1] + 1.5 * mns)
              & (np.abs(V[:, 0] - lip[0]) < abs(V[points["8.3"], 0] - lip[0])))
    floor = inside & (V[:, 2] < mouth - 0.2 * mns) & (V[:, 2] > mouth - 1.6 * mns)
    roof = inside & (V[:, 2] > mouth + 0.2 * mns) & (V[:, 2] < mouth + 1.6 * mns)
    assert floor.sum() > 100 and roof.sum() > 100  # the socket is there
    assert np.median(V[floor, 2] - out[floor, 2]) > 0.7 * drop
    assert np.linalg.norm(out[roof] - V[roof], axis=1).max() < 0.2 * drop


def test_a_pucker_does_not_squeeze_the_middle_of_the_face(core):
    """Viseme 14 draws both lip corners in. On the sample head rigged as a user's face is (its
    regions derived from the points, so nothing fences the lips off the nose) the corners' wide
    fields, spread past the midline, squeezed the skin between the upper lip and the nose to half
    its width (median 0.52); paired, they stop at the midline."""
    from rig_support import head

    h = head(2500)
    rig = core.FaceRig(h.skin_vertices, h.skin_polygons, h.feature_points, parts=h.parts)
    out = rig.evaluate(np.zeros(68), viseme=(14, 14, 63))["skin"]
    V, es = h.skin_vertices, 1024 * rig.fapu["ES"]
    lip, nose = V[h.feature_points["2.2"]["vertex"], 2], h.feature_points["9.15"]["co"][2]
    near = ((np.abs(V[:, 0]) > 0.03 * es) & (np.abs(V[:, 0]) < 0.15 * es)
            & (V[:, 2] > lip + 0.3 * (nose - lip)) & (V[:, 2] < nose + 0.5 * (nose - lip)))
    assert near.sum() > 10
    squeeze = -(out[near, 0] - V[near, 0]) / V[near, 0]  # toward the midline, of the distance
    assert np.median(squeeze) < 0.1, np.median(squeeze)
