"""The face's pieces by geometry (fapmuscle.parts): ICT's one object of 56 loose parts and
MakeHuman's character of separate objects, their skin, eyeballs, teeth, gums, tongue, lashes and
eye shells (ICT's tongue cut out of its gums); binding to the skin, the head crop of a full body,
and the layout's scatter."""

from collections import Counter

import numpy as np
import pytest

import real_heads
from fapmuscle import parts
from fapmuscle.detect import mesh
from fapmuscle.io.obj import ObjFile
from fapmuscle.parts.bind import SurfaceBinding
from fapmuscle.parts.layout import Layout

ICT_KINDS = {"skin": 1, "gums": 1, "tongue": 1, "teeth_upper": 16, "teeth_lower": 16,
             "eyeball_l": 2, "eyeball_r": 2, "shell": 6, "lashes": 12}
ICT_PIECES = 57  # its 56 loose parts, the gums and tongue (one part) as two
MAKEHUMAN_KINDS = {"body": {"skin"}, "eye_l": {"eyeball_l"}, "eye_r": {"eyeball_r"},
                   "teeth_upper": {"teeth_upper"}, "teeth_lower": {"teeth_lower"},
                   "tongue": {"tongue"}, "lashes": {"lashes"}}


def _objects(obj, rename=False, scale=1.0):
    """{object name: (vertices in Blender axes, polygons)} of an ObjFile."""
    V = real_heads.blender_axes(obj.vertices) * scale
    return {(f"mesh{i}" if rename else name): (V, polys)
            for i, (name, polys) in enumerate(obj.objects.items())}


@pytest.fixture(scope="module")
def ict(shared_data):
    return ObjFile(shared_data / real_heads.ICT)


@pytest.fixture(scope="module")
def makehuman(shared_data):
    return ObjFile(shared_data / real_heads.MAKEHUMAN)


@pytest.mark.parametrize("scale", [1.0, 0.01])
def test_ict_loose_parts(ict, scale):
    pieces, kinds = parts.find(_objects(ict, scale=scale))
    assert len(pieces) == ICT_PIECES
    assert Counter(k for k, _ in kinds) == ICT_KINDS
    skin = next(p for p, (k, _) in zip(pieces, kinds) if k == "skin")
    assert len(skin) == 14062
    for p, (k, c) in zip(pieces, kinds):
        assert c >= 0.5, (k, c, len(p))
        if k in ("eyeball_l", "eyeball_r"):
            assert (p.shape["centre"][0] > 0) == (k == "eyeball_l"), "the face's left is +x"
    z = {k: [p.shape["centre"][2] for p, (kk, _) in zip(pieces, kinds) if kk == k]
         for k in ("teeth_upper", "teeth_lower")}
    assert min(z["teeth_upper"]) > max(z["teeth_lower"])


def test_ict_with_its_reference_points(ict, shared_data, tmp_path):
    points = real_heads.write_ict_points(shared_data, tmp_path / "fp.json")
    co = {k: np.asarray(p["co"]) for k, p in points.items()}
    _, kinds = parts.find(_objects(ict), co)
    assert Counter(k for k, _ in kinds) == ICT_KINDS


def test_ict_with_misplaced_points(ict, shared_data, tmp_path):
    """Detected points can be far off (lip points at the back of the mouth socket, the chin at
    the bottom of the bust): the kinds hold, and the crop takes the chin from the mouth."""
    points = real_heads.write_ict_points(shared_data, tmp_path / "fp.json")
    co = {k: np.asarray(p["co"]) for k, p in points.items() if not k.startswith("8.")}
    co["2.2"] = co["2.2"] + [0, 10, 0]
    co["2.3"] = co["2.3"] + [0, 10, 0]
    co["2.1"] = np.array([0.0, -5.8, -19.3])
    objects = _objects(ict)
    pieces, kinds = parts.find(objects, co)
    assert Counter(k for k, _ in kinds) == ICT_KINDS
    lay = Layout(next(iter(objects)), pieces, [k for k, _ in kinds],
                 {n: v for n, (v, _) in objects.items()}, co)
    assert lay.weight is not None and lay.skin_rest[:, 2].min() > -13.0, "no crop under the chin"


def test_ict_tongue_is_cut_out_of_its_gums(ict):
    pieces, kinds = parts.find(_objects(ict))
    of = {k: [p for p, (kk, _) in zip(pieces, kinds) if kk == k] for k in ICT_KINDS}
    tongue, gums = of["tongue"][0], of["gums"][0]
    assert tongue.source == gums.source and tongue.first != gums.first
    shared = np.intersect1d(tongue.index, gums.index)
    assert 0 < len(shared) < 0.3 * len(tongue), "they meet along a ring (137 of 576)"
    assert len(np.union1d(tongue.index, gums.index)) == 2977, "together, the kit's one part"
    lower = np.vstack([p.vertices for p in of["teeth_lower"]])
    upper = np.vstack([p.vertices for p in of["teeth_upper"]])
    T = tongue.vertices
    # seen from above it lies within the lower arch, its tip behind the front teeth; its top
    # is below the upper teeth's roots (not the palate)
    assert lower[:, 0].min() < T[:, 0].min() and T[:, 0].max() < lower[:, 0].max()
    assert T[:, 1].min() > lower[:, 1].min()
    assert np.median(T[:, 2]) < upper[:, 2].mean()
    assert 0.3 * np.ptp(lower[:, 0]) < np.ptp(T[:, 0]) < np.ptp(lower[:, 0])
    for p in (tongue, gums):  # every polygon uses its own piece's vertices
        assert all(0 <= v < len(p) for q in p.polygons for v in q)
    # the gums stay one piece (the tongue's tip, resting on the lower teeth, is the tongue's) and
    # the tongue meets them along one ring
    assert mesh.components(len(gums), gums.polygons)[1] == 1
    assert len(mesh.boundary_loops(tongue.polygons)) == 1
    # each is named by a vertex of its own (the Parts list keys them by it)
    assert tongue.first in tongue.index and tongue.first not in gums.index
    assert gums.first == int(np.min(np.union1d(tongue.index, gums.index)))


@pytest.mark.parametrize("rename", [False, True])
def test_makehuman_objects(makehuman, rename):
    objects = _objects(makehuman, rename=rename)
    pieces, kinds = parts.find(objects)
    names = dict(zip(objects, makehuman.objects))  # the kinds never come from the names
    got = {}
    for p, (k, _) in zip(pieces, kinds):
        got.setdefault(names[p.source], set()).add(k)
    assert got == MAKEHUMAN_KINDS


def test_no_eyes_no_guesses():
    """A lone open surface is the skin; a small box beside it is not recognised."""
    grid = np.array([[x, 0.0, z] for z in range(5) for x in range(5)], dtype=float)
    quads = [[r * 5 + c, r * 5 + c + 1, r * 5 + c + 6, r * 5 + c + 5]
             for r in range(4) for c in range(4)]
    box = np.array([[x, y, z] for x in (0, .1) for y in (0, .1) for z in (0, .1)]) + 2
    cube = [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]]
    V = np.vstack([grid, box])
    _, kinds = parts.find({"face": (V, quads + [[i + 25 for i in q] for q in cube])})
    assert [k for k, _ in kinds] == ["skin", "other"]


def test_binding_is_exact_at_rest_and_rides_the_surface():
    rng = np.random.default_rng(1)
    grid = np.array([[x, y, np.sin(x + y)] for y in np.linspace(0, 2, 9)
                     for x in np.linspace(0, 2, 9)])
    quads = [[r * 9 + c, r * 9 + c + 1, r * 9 + c + 10, r * 9 + c + 9]
             for r in range(8) for c in range(8)]
    pts = rng.uniform(0.2, 1.8, (50, 3)) * [1, 1, 0.3]
    b = SurfaceBinding(grid, quads, pts)
    assert np.abs(b.apply(grid) - pts).max() < 1e-12
    angle = 0.4
    R = np.array([[np.cos(angle), -np.sin(angle), 0], [np.sin(angle), np.cos(angle), 0], [0, 0, 1]])
    assert np.abs(b.apply(grid @ R.T + [1, 2, 3]) - (pts @ R.T + [1, 2, 3])).max() < 1e-9
    bent = grid.copy()
    bent[:, 2] += 0.3 * grid[:, 0]
    assert np.abs(b.apply(bent) - pts).max() > 0.1, "the points did not follow the surface"


def _makehuman_layout(makehuman, shared_data, tmp_path):
    points, _, _ = real_heads.write_makehuman_points(shared_data, tmp_path / "fp.json")
    objects = _objects(makehuman)
    pieces, kinds = parts.find(objects, points)
    neutral = {name: v for name, (v, _) in objects.items()}
    return Layout("body", pieces, [k for k, _ in kinds], neutral, points), points, neutral


def test_full_body_is_cropped_to_the_head(makehuman, shared_data, tmp_path):
    lay, points, neutral = _makehuman_layout(makehuman, shared_data, tmp_path)
    body = neutral["body"]
    used = np.unique(np.concatenate(makehuman.objects["body"]))
    kept = body[lay.skin_index]
    height = np.ptp(body[used, 2])
    assert 0 < len(kept) < len(used) and np.ptp(kept[:, 2]) < 0.2 * height, "not the head"
    chin, face = points["2.1"][2], points["3.5"][2] - points["2.1"][2]
    assert chin - 0.6 * face < kept[:, 2].min() < chin - 0.4 * face, "not cut below the chin"
    assert kept[:, 2].max() == pytest.approx(body[used, 2].max()), "the top of the head is cut"
    assert lay.weight.min() == 0.0 and lay.weight.max() == 1.0
    # the crop's edge: kept vertices sharing a polygon with a dropped one do not move
    dropped = np.ones(len(body), dtype=bool)
    dropped[lay.skin_index] = False
    edge = {v for p in makehuman.objects["body"] if dropped[p].any() for v in p if not dropped[v]}
    assert edge and lay.weight[lay.skin_map[sorted(edge)]].max() == 0.0


def test_scatter_moves_the_head_alone(makehuman, shared_data, tmp_path):
    lay, points, neutral = _makehuman_layout(makehuman, shared_data, tmp_path)
    shift = np.array([0.0, -0.1, 0.0])
    out = {"skin": lay.skin_rest + shift}
    out.update({name: np.vstack([p.vertices for p in ps]) + shift
                for name, ps in lay.parts.items()})
    pos = lay.scatter(out)
    body = pos["body"] - neutral["body"]
    moved = np.linalg.norm(body, axis=1) > 0
    assert moved.any() and set(np.flatnonzero(moved)) <= set(lay.skin_index.tolist())
    def used(name):
        return np.unique(np.concatenate(makehuman.objects[name]))

    assert np.allclose((pos["eye_l"] - neutral["eye_l"])[used("eye_l")], shift)
    lashes = np.linalg.norm(pos["lashes"] - neutral["lashes"], axis=1)
    assert np.allclose(lashes[used("lashes")], 0.1, atol=1e-9), "the lashes did not follow the lids"


def test_object_rig_answers_for_the_whole_object(ict, shared_data, tmp_path, core):
    """ICT rigged through its layout: evaluate and evaluate_track give every vertex of the
    object; the cropped bust and the teeth stay exactly still under an eyelid FAP."""
    from fapmuscle.parts.object_rig import ObjectRig, core_inputs

    points = real_heads.write_ict_points(shared_data, tmp_path / "fp.json")
    objects = _objects(ict)
    face = next(iter(objects))
    pieces, kinds = parts.find(objects, {k: p["co"] for k, p in points.items()})
    lay = Layout(face, pieces, [k for k, _ in kinds], {n: v for n, (v, _) in objects.items()},
                 {k: p["co"] for k, p in points.items()})
    given = {k: p.get("vertex", tuple(p["co"])) for k, p in points.items()}
    rig = ObjectRig(core.FaceRig(**core_inputs(lay, given)), lay)
    values = np.zeros((2, 68))
    values[1, 18] = 600  # close_t_l_eyelid
    frames = rig.evaluate_track(core.FapTrack(25.0, values))
    one = rig.evaluate(values[1])["skin"]
    V = objects[face][0]
    assert frames.shape == (2,) + V.shape and np.allclose(frames[1], one)
    assert np.array_equal(frames[0], V), "the neutral frame is not the mesh"
    moved = np.linalg.norm(one - V, axis=1)
    skin = next(p.index for p, (k, _) in zip(pieces, kinds) if k == "skin")
    teeth = np.concatenate([p.index for p, (k, _) in zip(pieces, kinds) if k.startswith("teeth")])
    lashes = np.concatenate([p.index for p, (k, _) in zip(pieces, kinds) if k == "lashes"])
    assert moved[teeth].max() == 0 and moved[lashes].max() > 0
    bust = np.setdiff1d(skin, lay.skin_index)
    assert len(bust) and moved[bust].max() == 0, "the bust below the neck moved"
