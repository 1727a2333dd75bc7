"""On a symmetric face the detected left/right feature points are mirror images, so mirrored
FAPs move the two sides alike; an asymmetric face keeps what each side detected."""

import numpy as np
from fapmuscle.detect import detect_feature_points
from fapmuscle.detect.symmetric import fdp_pairs
from fapmuscle.samplehead import generate


def test_pairs_come_from_the_fap_table():
    pairs = fdp_pairs()
    assert ("9.1", "9.2") in pairs and ("2.4", "2.5") in pairs and ("10.1", "10.2") in pairs
    assert all(a != b for a, b in pairs)


def test_mirrored_points_on_the_sample_head():
    h = generate(vertices=12000, shape={"face_width": 1.1})
    res = detect_feature_points(h.skin_vertices, h.skin_polygons, parts=dict(h.parts))
    pts, width = res["points"], np.ptp(h.skin_vertices[:, 0])
    checked = 0
    for a, b in fdp_pairs():
        if a in pts and b in pts and pts[a]["object"] == pts[b]["object"] == "skin":
            pa, pb = np.array(pts[a]["co"]), np.array(pts[b]["co"])
            assert np.linalg.norm(pa - pb * [-1, 1, 1]) < 0.005 * width, (a, b, pa, pb)
            checked += 1
    assert checked >= 12


def test_an_asymmetric_face_keeps_its_own_points():
    h = generate(vertices=5000)
    V = h.skin_vertices.copy()
    left = V[:, 0] > 0.01
    V[left, 0] *= 1.15  # the face's left side wider: no longer a mirror image
    res = detect_feature_points(V, h.skin_polygons)
    pa, pb = np.array(res["points"]["2.4"]["co"]), np.array(res["points"]["2.5"]["co"])
    assert pa[0] > -pb[0] * 1.05  # the left corner stays where the wider side put it
