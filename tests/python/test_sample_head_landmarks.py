"""The sample head's points where real faces have them (it is the template every face is fitted
with): brows on the brow's upper edge at real faces' heights, the bottom of the chin where the
chin turns under, and each point placed between grid vertices known exactly at every density."""

import numpy as np
import pytest

from fapmuscle.detect import mesh
from fapmuscle.detect.template import template
from fapmuscle.samplehead import generate

# Brow heights above the eyes' line, in eye separations (MediaPipe's canonical face: inner 0.38,
# top 0.39, outer 0.26; ICT's kit landmarks 0.37, 0.42, 0.26), each within this much.
BROW_HEIGHTS = {"4.1": 0.37, "4.3": 0.40, "4.5": 0.26}
BROW_SLACK = 0.04


@pytest.fixture(scope="module")
def heads():
    return generate(vertices=1000), generate(vertices=200000)


def _eye_frame(points):
    """(origin, lateral unit, up unit, eye separation) from the lids' middles."""
    left = (points["3.1"] + points["3.3"]) / 2
    right = (points["3.2"] + points["3.4"]) / 2
    x = left - right
    es = float(np.linalg.norm(x))
    x /= es
    up = np.array([0.0, 0.0, 1.0]) - x[2] * x
    return (left + right) / 2, x, up / np.linalg.norm(up), es


def _points(h):
    V = np.asarray(h.skin_vertices)
    out = {k: V[p["vertex"]] for k, p in h.feature_points.items()
           if p["object"] == "skin" and p["vertex"] >= 0}
    out.update({k: np.asarray(c) for k, c in h.exact_points.items()})
    return out


def test_exact_spots_do_not_depend_on_the_density(heads):
    lo, hi = heads
    assert set(lo.exact_points) == set(hi.exact_points) and "4.3" in lo.exact_points
    for k in lo.exact_points:
        assert np.allclose(lo.exact_points[k], hi.exact_points[k], atol=1e-9), k
        # the dense grid's vertex lies on the spot, to its spacing
        v = np.asarray(hi.skin_vertices)[hi.feature_points[k]["vertex"]]
        assert np.linalg.norm(v - hi.exact_points[k]) < 0.001, k  # measured at most 0.6 mm


def test_brows_sit_at_real_faces_heights(heads):
    p = _points(heads[1])
    o, x, up, es = _eye_frame(p)
    for k, want in BROW_HEIGHTS.items():
        assert abs((p[k] - o) @ up / es - want) < BROW_SLACK, k
    assert ((p["4.3"] - o) @ up > (p["4.1"] - o) @ up > (p["4.5"] - o) @ up), "an arch"
    assert (p["4.1"] - o) @ x < (p["4.3"] - o) @ x < (p["4.5"] - o) @ x


def test_outer_brow_faces_sideways_and_the_chin_bottom_halfway_down(heads):
    h = heads[1]
    V = np.asarray(h.skin_vertices)
    N = mesh.vertex_normals(V, h.skin_polygons)
    outer = N[h.feature_points["4.5"]["vertex"]]
    assert outer[0] > 0.75 and abs(outer[2]) < 0.3, outer  # over the temple, not under the ridge
    chin = N[h.feature_points["2.1"]["vertex"]]
    facing = np.degrees(np.arctan2(-chin[2], -chin[1]))  # below the horizontal, facing forward
    assert 35 < facing < 55, facing


def test_the_template_reads_each_spot_off_its_surface():
    tpl = template()
    width = float(np.ptp(tpl.vertices[:, 0]))
    assert tpl.spots
    for k, (ids, w) in tpl.spots.items():
        assert len(ids) == 3 and min(w) >= -1e-12 and abs(sum(w) - 1) < 1e-9, k
        at = np.asarray(w) @ tpl.vertices[list(ids)]
        # the coarse template's triangles lie within a chord's sag of the smooth surface
        assert np.linalg.norm(at - tpl.exact_points[k]) < 0.01 * width, k
