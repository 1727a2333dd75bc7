"""The rig on a real face: MediaPipe's canonical face, its feature points detected
(fapmuscle.detect), no parts. FAP points land; no polygon inverts at small values."""

import numpy as np
import pytest

from rig_support import TABLE, commanded, inverted_polygons, one


@pytest.fixture(scope="module")
def mediapipe(core, shared_data):
    path = shared_data / "faces" / "mediapipe" / "canonical_face_model.obj"
    if not path.exists():
        pytest.skip(f"{path} is absent")
    detect = pytest.importorskip("fapmuscle.detect")
    from fapmuscle.io.axes import to_blender
    from fapmuscle.io.obj import ObjFile

    obj = ObjFile(path)
    verts = obj.vertices @ np.asarray(to_blender("+Z", "+Y")).T
    polys = [p for ps in obj.objects.values() for p in ps]
    found = detect.detect_feature_points(verts, polys, forward="-Y")["points"]
    points = {}
    for fdp, p in found.items():
        if p.get("vertex") is not None and p["vertex"] >= 0:
            points[fdp] = int(p["vertex"])
        elif p.get("co") is not None:
            points[fdp] = tuple(p["co"])
    rig = core.FaceRig(verts, polys, points)
    return verts, polys, points, rig


def test_parts_faps_are_unsupported_without_parts(mediapipe):
    *_, rig = mediapipe
    for fap in (23, 24, 25, 26, 27, 28, 29, 30, 43, 44, 45, 46, 47):
        assert fap in rig.unsupported_faps


def test_points_land_and_nothing_inverts_at_small_values(mediapipe):
    verts, polys, points, rig = mediapipe
    checked = 0
    for row in TABLE[2:]:
        fap = row["number"]
        if fap in rig.unsupported_faps or row["kind"] != "translation" or fap in (19, 20, 21, 22):
            continue
        vi = points.get(row["fdp"])
        if not isinstance(vi, int):
            continue
        for end in row["range"]:
            if end == 0:
                continue
            value = 0.05 * end
            out = rig.evaluate(one(fap, value))["skin"]
            want = commanded(rig, fap, value)
            assert np.linalg.norm(out[vi] - verts[vi] - want) <= 0.02 * np.linalg.norm(want), fap
            assert len(inverted_polygons(verts, out, polys)) == 0, (fap, value)
            checked += 1
    assert checked > 40


@pytest.fixture(scope="module")
def candide3(core, shared_data):
    """Candide-3 (113 vertices, mixed triangle winding) with the FDPs its FAP annotations give,
    the points they do not give detected, as a user's rig would get them."""
    if not (shared_data / "faces" / "candide3" / "candide3.wfm").exists():
        pytest.skip("Candide-3 is absent from ../shared/data/faces")
    detect = pytest.importorskip("fapmuscle.detect")
    from test_detect_support import candide

    verts, faces, truth = candide(shared_data, shared_data.parent / "mpeg4" / "fap_table.csv")
    verts = np.asarray(verts, dtype=float)
    polys = [[int(v) for v in f] for f in faces]
    points = {}
    for fdp, co in truth.items():
        d = np.linalg.norm(verts - co, axis=1)
        points[fdp] = int(d.argmin()) if d.min() < 1e-9 else tuple(float(c) for c in co)
    for fdp, p in detect.detect_feature_points(verts, polys, forward="-Y")["points"].items():
        if fdp not in points and p.get("vertex") is not None and p["vertex"] >= 0:
            points[fdp] = int(p["vertex"])
        elif fdp not in points and p.get("co") is not None:
            points[fdp] = tuple(p["co"])
    return verts, polys, points, core.FaceRig(verts, polys, points)


def slivers(verts, polys):
    """Polygons with an area under 1% of their longest edge squared (no meaningful normal)."""
    out = set()
    for i, p in enumerate(polys):
        q = verts[p]
        area = 0.5 * np.linalg.norm(np.cross(q, np.roll(q, -1, axis=0)).sum(axis=0))
        longest = (np.linalg.norm(q - np.roll(q, -1, axis=0), axis=1) ** 2).max()
        if area < 0.01 * longest:
            out.add(i)
    return out


def test_candide3_rigs_despite_its_mixed_winding_and_its_points_land(candide3):
    verts, polys, points, rig = candide3
    thin = slivers(verts, polys)
    checked = 0
    for row in TABLE[2:]:
        fap = row["number"]
        if fap in rig.unsupported_faps or row["kind"] != "translation" or fap in (19, 20, 21, 22):
            continue
        vi = points.get(row["fdp"])
        if not isinstance(vi, int):
            continue
        for end in row["range"]:
            for fraction in (0.05, 0.25):
                value = fraction * end
                if value == 0:
                    continue
                out = rig.evaluate(one(fap, value))["skin"]
                want = commanded(rig, fap, value)
                err = np.linalg.norm(out[vi] - verts[vi] - want) / np.linalg.norm(want)
                assert err <= 0.02, (fap, value, err)
                if fraction == 0.05:
                    assert rig.last_report["folds_left"] == 0, (fap, value)
                    assert set(inverted_polygons(verts, out, polys)) <= thin, (fap, value)
                checked += 1
    assert checked > 60


@pytest.mark.parametrize("face", ["mediapipe", "candide3"])
def test_no_inverted_polygon_at_the_range_ends(face, request):
    """At both ends of every range the real faces fold nowhere: relaxation unfolds, and what
    it cannot unfold saturates (the point stops short of the command, by the reported scale)."""
    verts, polys, points, rig = request.getfixturevalue(face)
    thin = slivers(verts, polys)
    saturated = 0
    for row in TABLE[2:]:
        fap = row["number"]
        if fap in rig.unsupported_faps:
            continue
        for end in row["range"]:
            if end == 0:
                continue
            out = rig.evaluate(one(fap, end))["skin"]
            rep = rig.last_report
            assert rep["folds_left"] == 0, (fap, end)
            assert set(inverted_polygons(verts, out, polys)) <= thin, (fap, end)
            saturated += rep["saturation"] < 1.0
    assert saturated > 0
