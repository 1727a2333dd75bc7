"""The procedural sample head at 1k, 20k and 200k vertices: counts, topology, openings, feature
points, eyeballs, regions, determinism and the file writers."""

import json

import numpy as np
import pytest
from test_sample_head_checks import (boundary_loops, components, crossings_along_y, edges, euler_characteristic,
                                      point_in_polygon, single_fans)

from fapmuscle.samplehead import REGION_NAMES, generate, write_fp_json, write_obj

SIZES = [1000, 20000, 200000]
_CACHE = {}


def head_at(n, **shape):
    key = (n, tuple(sorted(shape.items())))
    if key not in _CACHE:
        _CACHE[key] = generate(vertices=n, shape=shape or None)
    return _CACHE[key]


def signed_volume(v, polys):
    total = 0.0
    for k in sorted({len(p) for p in polys}):
        a = np.array([p for p in polys if len(p) == k])
        for j in range(1, k - 1):
            total += np.einsum("ij,ij->", v[a[:, 0]], np.cross(v[a[:, j]], v[a[:, j + 1]]))
    return total


def loops_of(head):
    """The skin's boundary loops by name: eye_l, eye_r, mouth, neck."""
    v = head.skin_vertices
    out = {}
    for loop in boundary_loops(head.skin_polygons):
        c = v[loop].mean(axis=0)
        if c[2] < -0.15:
            name = "neck"
        elif abs(c[0]) < 0.01:
            name = "mouth"
        else:
            name = "eye_l" if c[0] > 0 else "eye_r"
        assert name not in out, f"two boundary loops look like the {name}"
        out[name] = loop
    return out


@pytest.mark.parametrize("n", SIZES)
def test_vertex_count_and_quads(n):
    h = head_at(n)
    assert abs(len(h.skin_vertices) - n) <= 0.2 * n, len(h.skin_vertices)
    quads = sum(len(p) == 4 for p in h.skin_polygons)
    assert quads >= 0.9 * len(h.skin_polygons)
    assert all(len(p) in (3, 4) for p in h.skin_polygons)
    assert h.skin_vertices.shape == (len(h.skin_vertices), 3) and h.skin_vertices.dtype == np.float64


@pytest.mark.parametrize("n", SIZES)
def test_skin_is_one_oriented_manifold_with_four_openings(n):
    h = head_at(n)
    und, dire = edges(h.skin_polygons)
    assert max(und.values()) == 2, "an edge is shared by more than two faces"
    assert max(dire.values()) == 1, "neighbouring faces disagree on orientation"
    used = {i for p in h.skin_polygons for i in p}
    assert used == set(range(len(h.skin_vertices))), "unused skin vertices"
    assert components(h.skin_polygons, len(h.skin_vertices)) == 1
    loops = loops_of(h)
    assert set(loops) == {"eye_l", "eye_r", "mouth", "neck"}
    # one piece, genus 0, four boundary loops: V - E + F = 2 - 4 (a pinched vertex would change it)
    assert euler_characteristic(h.skin_polygons) == -2
    if n <= 20000:
        assert not single_fans(h.skin_polygons, len(h.skin_vertices))
    neck = h.skin_vertices[loops["neck"]]
    assert np.ptp(neck[:, 2]) < 1e-9, "the neck's cut is not flat"
    # outward: the signed volume of the skin closed by its openings is positive
    v = h.skin_vertices
    assert signed_volume(v, h.skin_polygons) > 0


@pytest.mark.parametrize("n", SIZES)
def test_openings_carry_their_feature_points(n):
    h = head_at(n)
    loops = loops_of(h)
    fp = {k: v["vertex"] for k, v in h.feature_points.items()}
    v = h.skin_vertices
    mouth = loops["mouth"]
    xs = v[mouth, 0]
    assert fp["2.4"] == mouth[int(np.argmax(xs))] and fp["2.5"] == mouth[int(np.argmin(xs))]
    assert fp["8.3"] == fp["2.4"] and fp["8.4"] == fp["2.5"]
    assert fp["2.2"] in mouth and fp["2.6"] in mouth and fp["2.7"] in mouth
    for k in ("2.2", "2.3"):
        assert abs(v[fp[k], 0]) < 1e-9
    assert v[fp["2.2"], 2] > v[fp["2.3"], 2], "the slit is not open"
    for k in ("3.1", "3.3", "3.7", "3.11"):
        assert fp[k] in loops["eye_l"], k
    for k in ("3.2", "3.4", "3.8", "3.12"):
        assert fp[k] in loops["eye_r"], k
    eye = v[loops["eye_l"]]
    assert v[fp["3.1"], 2] == pytest.approx(eye[:, 2].max(), abs=0.0015)
    assert v[fp["3.7"], 0] == pytest.approx(eye[:, 0].max()) and v[fp["3.11"], 0] == pytest.approx(eye[:, 0].min())
    # the nose tip is the most forward point of the whole head
    assert fp["9.3"] == int(np.argmin(v[:, 1]))
    assert abs(v[fp["9.3"], 0]) < 1e-9


EXPECTED = (["2.%d" % i for i in range(1, 15)] + ["3.%d" % i for i in range(1, 15)]
            + ["4.%d" % i for i in range(1, 7)] + ["5.%d" % i for i in range(1, 5)]
            + ["6.%d" % i for i in range(1, 5)] + ["7.1"] + ["8.%d" % i for i in range(1, 11)]
            + ["9.%d" % i for i in range(1, 16)] + ["10.%d" % i for i in range(1, 11)]
            + ["11.%d" % i for i in range(1, 7)])


@pytest.mark.parametrize("n", SIZES)
def test_feature_points_are_on_their_objects(n):
    h = head_at(n)
    assert set(h.feature_points) == set(EXPECTED)
    for k, fp in h.feature_points.items():
        obj, vi, co = fp["object"], fp["vertex"], np.array(fp["co"])
        if vi == -1:
            assert k in ("7.1", "11.5")
            continue
        verts = h.skin_vertices if obj == "skin" else h.parts[obj][0]
        assert np.allclose(verts[vi], co), k
    objs = {k: v["object"] for k, v in h.feature_points.items()}
    assert objs["3.5"] == "eyeball_l" and objs["3.6"] == "eyeball_r"
    assert {objs[k] for k in ("6.1", "6.2", "6.3", "6.4")} == {"tongue"}
    assert objs["9.8"] == objs["9.10"] == "teeth_upper" and objs["9.9"] == objs["9.11"] == "teeth_lower"


def _co(h, k):
    return np.array(h.feature_points[k]["co"])


@pytest.mark.parametrize("n", SIZES)
def test_feature_points_are_where_their_names_say(n):
    h = head_at(n)
    c = {k: _co(h, k) for k in h.feature_points}
    # left (odd) points of a pair are at +X, mirrored by the right ones
    pairs = [("2.4", "2.5"), ("3.1", "3.2"), ("3.5", "3.6"), ("4.1", "4.2"), ("4.5", "4.6"), ("5.1", "5.2"),
             ("5.3", "5.4"), ("8.3", "8.4"), ("9.1", "9.2"), ("10.1", "10.2"), ("11.3", "11.2"),
             ("3.7", "3.12"), ("3.11", "3.8"), ("2.13", "2.14"), ("8.10", "8.9"), ("9.5", "9.4")]
    for left, right in pairs:
        assert c[left][0] > 0.003 and c[right][0] < -0.003, (left, right)
        assert np.allclose(c[left] * [-1, 1, 1], c[right], atol=1e-6), (left, right)
    assert c["3.7"][0] > c["3.11"][0], "3.7 is the outer corner of the left eye"
    assert c["4.5"][0] > c["4.3"][0] > c["4.1"][0]
    z = {k: v[2] for k, v in c.items()}
    assert z["11.4"] > z["11.1"] > z["4.3"] > z["3.1"] > z["3.5"] > z["3.3"] > z["9.3"] > z["9.15"]
    assert z["9.15"] > z["8.1"] > z["2.2"] > z["2.3"] > z["8.2"] > z["2.10"] > z["2.1"]
    assert z["9.8"] > z["9.10"] > z["9.11"] > z["9.9"]
    # FAPU in realistic sizes (metres): eye separation, iris diameter, mouth width, eye-nose, mouth-nose
    assert 0.055 < c["3.5"][0] - c["3.6"][0] < 0.072
    assert 0.008 < z["3.1"] - z["3.3"] < 0.014
    assert 0.042 < c["8.3"][0] - c["8.4"][0] < 0.058
    assert 0.035 < z["3.5"] - z["9.15"] < 0.06
    assert 0.01 < z["9.15"] - z["2.2"] < 0.03
    assert z["11.4"] == h.skin_vertices[:, 2].max(), "11.4 is the top of the skull"
    # ear to ear about 0.15 m
    width = np.ptp(h.skin_vertices[:, 0])
    assert 0.14 < width < 0.2


def test_feature_points_stay_put_across_densities():
    lo, hi = head_at(1000), head_at(200000)
    exact = ["2.2", "2.3", "2.4", "2.5", "2.10", "2.1", "3.5", "3.6", "9.8", "9.9", "9.10", "9.11", "7.1"]
    for k in exact:
        assert np.allclose(_co(lo, k), _co(hi, k), atol=1e-6), k
    # the lids are lifted off the eyeball by a coarse mesh's chord sagitta (about 3 mm at 1k)
    for k in ("3.1", "3.2", "3.3", "3.4", "3.7", "3.8", "3.11", "3.12"):
        assert np.allclose(_co(lo, k), _co(hi, k), atol=0.004), k
    for k in lo.feature_points:
        d = np.linalg.norm(_co(lo, k) - _co(hi, k))
        assert d < 0.02, (k, d)


@pytest.mark.parametrize("n", SIZES)
def test_eyeballs_sit_behind_the_openings_without_piercing_the_lids(n):
    h = head_at(n)
    loops = loops_of(h)
    v = h.skin_vertices
    und, _ = edges(h.skin_polygons)
    for name, loop in (("eyeball_l", loops["eye_l"]), ("eyeball_r", loops["eye_r"])):
        info = h.part_info[name]
        c, r = np.array(info["center"]), info["radius"]
        ev = h.parts[name][0]
        assert np.allclose(np.linalg.norm(ev - c, axis=1), r)
        # no skin vertex (nor the middle of a skin edge) inside the eyeball
        assert np.linalg.norm(v - c, axis=1).min() >= r
        e = und.keys_
        mids = 0.5 * (v[e[:, 0]] + v[e[:, 1]])
        assert np.linalg.norm(mids - c, axis=1).min() >= r * 0.999
        # the pupil shows through the opening: inside the loop seen from the front, in front of the lids' centre
        pupil = ev[info["pupil_vertex"]]
        ring = v[loop]
        assert point_in_polygon(pupil[[0, 2]], ring[:, [0, 2]])
        assert c[1] > ring[:, 1].mean() > pupil[1] - 0.004
    assert h.part_info["eyeball_l"]["center"][0] > 0 > h.part_info["eyeball_r"]["center"][0]


@pytest.mark.parametrize("n", [1000, 20000])
def test_parts_are_closed_and_labelled(n):
    h = head_at(n)
    assert set(h.parts) == {"eyeball_l", "eyeball_r", "teeth_upper", "teeth_lower", "tongue"}
    for name, (verts, polys) in h.parts.items():
        und, dire = edges(polys)
        assert set(und.values()) == {2}, f"{name} is not closed"
        assert max(dire.values()) == 1, f"{name} is not consistently oriented"
        assert components(polys, len(verts)) == 1
        assert signed_volume(verts, polys) > 0, f"{name} faces inward"
    info = h.part_info["eyeball_l"]
    labels = np.array(info["labels"])
    names = info["label_names"]
    verts = h.parts["eyeball_l"][0]
    c = np.array(info["center"])
    angle = np.degrees(np.arccos(np.clip((verts - c) @ np.array(info["gaze"]) / info["radius"], -1, 1)))
    pupil, iris = names.index("pupil"), names.index("iris")
    assert (labels == pupil).sum() >= 1 and (labels == iris).sum() >= 8
    assert angle[labels == pupil].max() < angle[labels == iris].min() + 1e-9
    assert angle[labels == iris].max() < angle[labels == names.index("sclera")].min() + 1e-9
    assert np.degrees(np.arcsin(info["iris_radius"] / info["radius"])) == pytest.approx(angle[labels == iris].max())


@pytest.mark.parametrize("n", [1000, 20000])
def test_teeth_and_tongue_fit_inside_the_skin(n):
    h = head_at(n)
    fp = h.feature_points
    lips_y = min(fp["2.2"]["co"][1], fp["2.3"]["co"][1])
    for name in ("teeth_upper", "teeth_lower", "tongue"):
        verts = h.parts[name][0]
        assert verts[:, 1].min() > lips_y, f"{name} sticks out of the mouth"
        assert np.abs(verts[:, 0]).max() < 0.04


@pytest.mark.parametrize("n", SIZES)
def test_regions(n):
    h = head_at(n)
    assert h.region_names == REGION_NAMES == ["other", "lips", "cheeks", "forehead", "brows", "eyelids",
                                               "nose", "jaw", "chin", "neck"]
    r = np.asarray(h.regions)
    assert r.shape == (len(h.skin_vertices),)
    assert set(np.unique(r)) == set(range(len(REGION_NAMES)))
    fp = {k: v["vertex"] for k, v in h.feature_points.items()}
    name = {k: REGION_NAMES[r[v]] for k, v in fp.items() if h.feature_points[k]["object"] == "skin" and v >= 0}
    assert name["2.2"] == name["8.1"] == name["8.2"] == "lips"
    assert name["9.3"] == "nose" and name["3.1"] == "eyelids" and name["2.10"] == "chin"
    assert name["4.3"] == "brows" and name["5.1"] == "cheeks" and name["11.1"] in ("forehead", "other")
    assert REGION_NAMES[r[int(np.argmin(h.skin_vertices[:, 2]))]] == "neck"


def test_same_arguments_same_bytes(tmp_path):
    for n in (1000, 20000):
        for d in ("a", "b"):
            h = generate(n, {"nose_length": 1.1})
            (tmp_path / d).mkdir(exist_ok=True)
            write_obj(h, tmp_path / d / "h.obj")
            write_fp_json(h, tmp_path / d / "h.json")
        for f in ("h.obj", "h.mtl", "h.json"):
            assert (tmp_path / "a" / f).read_bytes() == (tmp_path / "b" / f).read_bytes(), f


def _read_obj(path):
    objs, cur = {}, None
    for line in path.read_text().splitlines():
        if line.startswith("o "):
            cur = objs.setdefault(line[2:], {"v": [], "f": []})
        elif line.startswith("v "):
            cur["v"].append([float(t) for t in line.split()[1:4]])  # then r g b on the skin
        elif line.startswith("f "):
            cur["f"].append([int(t) for t in line.split()[1:]])
    return objs


def test_obj_is_in_obj_axes_with_one_object_per_piece(tmp_path):
    h = head_at(1000)
    write_obj(h, tmp_path / "h.obj")
    objs = _read_obj(tmp_path / "h.obj")
    assert list(objs) == ["skin", "eyeball_l", "eyeball_r", "teeth_upper", "teeth_lower", "tongue"]
    skin = np.array(objs["skin"]["v"])
    bl = h.skin_vertices
    assert np.allclose(skin, np.stack([bl[:, 0], bl[:, 2], -bl[:, 1]], 1), atol=1e-6)
    assert np.argmax(skin[:, 2]) == h.feature_points["9.3"]["vertex"]  # the face looks along +Z
    assert [[i - 1 for i in f] for f in objs["skin"]["f"]] == [list(p) for p in h.skin_polygons]
    offset = len(skin)
    for name in ("eyeball_l", "eyeball_r"):
        pv, pp = h.parts[name]
        assert np.allclose(np.array(objs[name]["v"]), np.stack([pv[:, 0], pv[:, 2], -pv[:, 1]], 1), atol=1e-6)
        assert [[i - 1 - offset for i in f] for f in objs[name]["f"]] == [list(p) for p in pp]
        offset += len(pv)
    assert "newmtl lips" in (tmp_path / "h.mtl").read_text()


def test_fp_json(tmp_path):
    h = head_at(1000)
    write_fp_json(h, tmp_path / "fp.json")
    doc = json.loads((tmp_path / "fp.json").read_text())
    assert doc["axes"] == "blender"
    assert doc["region_names"] == REGION_NAMES
    assert len(doc["regions"]) == len(h.skin_vertices)
    assert doc["feature_points"]["9.3"]["object"] == "skin"
    assert doc["feature_points"]["9.3"]["vertex"] == h.feature_points["9.3"]["vertex"]
    assert set(doc["parts"]) == set(h.parts)
    assert doc["parts"]["eyeball_l"]["radius"] == h.part_info["eyeball_l"]["radius"]


def test_fapu_from_the_feature_points(core):
    h = head_at(20000)
    pts = {k: tuple(v["co"]) for k, v in h.feature_points.items()}
    fapu = core.fapu_from_points(pts)
    # one unit is 1/1024 of: eye separation ~63 mm, mouth width ~50 mm, eye-nose, mouth-nose, iris
    assert 0.055 / 1024 < fapu["ES"] < 0.072 / 1024
    assert 0.042 / 1024 < fapu["MW"] < 0.058 / 1024
    assert fapu["ENS"] > 0 and fapu["MNS"] > 0 and fapu["IRISD"] > 0


@pytest.mark.parametrize("n,shape", [(1000, {}), (3000, {}), (20000, {}), (1000, {"nose_length": 1.5}),
                                     (3000, {"jaw_width": 0.6, "lip_thickness": 1.5})])
def test_teeth_and_tongue_are_in_the_mouth_not_in_the_flesh(n, shape):
    # a ray toward the back of the head from a point in the mouth crosses the skin an even number
    # of times (cavity wall in, back of the head out); from inside the flesh, an odd number.
    h = head_at(n, **shape)
    for name in ("teeth_upper", "teeth_lower", "tongue"):
        c = crossings_along_y(h.parts[name][0], h.skin_vertices, h.skin_polygons)
        assert not np.any(c % 2), f"{name}: {np.count_nonzero(c % 2)} vertices inside the flesh"
