"""FAPs sent together (players send inner and outer lip FAPs as pairs) land each feature point
where its own FAP commands, not twice; FAPs of the same feature point still add."""

import numpy as np
import pytest
from fapmuscle.core import _core
from fapmuscle.samplehead import generate


@pytest.fixture(scope="module")
def rig_and_points():
    h = generate(vertices=4000)
    fp = {k: (p["vertex"] if p["object"] == "skin" and p["vertex"] >= 0 else tuple(p["co"]))
          for k, p in h.feature_points.items()}
    return _core.FaceRig(h.skin_vertices, h.skin_polygons, fp, parts=dict(h.parts)), fp, h


def moved(rig, fp, h, faps, point):
    f = np.zeros(68)
    for n, v in faps.items():
        f[n - 1] = v
    rig.evaluate(np.zeros(68))
    return rig.evaluate(f)["skin"][fp[point]] - h.skin_vertices[fp[point]]


@pytest.mark.parametrize("inner,outer,point,unit", [(6, 53, "2.4", "MW"), (4, 51, "2.2", "MNS"),
                                                    (12, 59, "2.4", "MNS"), (5, 52, "2.3", "MNS")])
def test_counterparts_together_do_not_double(rig_and_points, inner, outer, point, unit):
    rig, fp, h = rig_and_points
    info = _core.fap_table()[inner - 1]
    value = 0.3 * info["range"][1]
    commanded = value * rig.fapu[unit]
    d = moved(rig, fp, h, {inner: value, outer: value}, point)
    along = info["sign"] * d[info["axis"]]
    assert along == pytest.approx(commanded, rel=0.05), (along, commanded)


def test_faps_of_one_point_still_add(rig_and_points):
    rig, fp, h = rig_and_points
    d = moved(rig, fp, h, {6: 150, 12: 150}, "2.4")  # stretch (+x) and raise (+z) at 2.4
    assert d[0] == pytest.approx(150 * rig.fapu["MW"], rel=0.05)
    assert d[2] == pytest.approx(150 * rig.fapu["MNS"], rel=0.05)


@pytest.mark.parametrize("push,outer,point", [(17, 51, "2.2"), (16, 52, "2.3")])
def test_an_axis_no_fap_of_a_point_commands_is_free(rig_and_points, push, outer, point):
    """A lip pushed forward while the outer lip beside it is raised or lowered (a pucker): the
    outer point has no push FAP, so its depth follows the push's field and does not hold the
    push back."""
    rig, fp, h = rig_and_points
    info = _core.fap_table()[push - 1]
    value = 0.3 * info["range"][1]
    d = moved(rig, fp, h, {push: value, outer: -0.3 * info["range"][1]}, point)
    along = info["sign"] * d[info["axis"]]
    assert along == pytest.approx(value * rig.fapu["MNS"], rel=0.05), (along, value)
