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
