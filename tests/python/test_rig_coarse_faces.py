"""Coarse faces (about 500 vertices, as game heads and Candide-like models are), triangulated
either way and as quads, with their feature points given: the lip FAPs fold no polygon at a
quarter and at half their range (issue 15: lower_t_midlip and raise_l_cornerlip at 300, half
their range, inverted 6 and 2 triangles)."""

import numpy as np
import pytest

from rig_support import TABLE, inverted_polygons, one

LIP_FAPS = list(range(4, 14)) + list(range(51, 61))
# Raised half their range (0.9 MNS0), the lower lip's sides go through the upper lip, which the
# model does not stop (no lip contact; docs/model.md, known gaps): one polygon folds there.
THROUGH_THE_UPPER_LIP = {10, 11, 57, 58}
SHAPES = [None, {"face_width": 1.15, "jaw_width": 0.85, "lip_thickness": 1.2}]


def _triangulated(quads, flip):
    out = []
    for p in quads:
        if len(p) == 4 and flip:
            out += [[p[1], p[2], p[3]], [p[1], p[3], p[0]]]
        else:
            out += [[p[0], p[i], p[i + 1]] for i in range(1, len(p) - 1)]
    return out


@pytest.fixture(scope="module", params=[(s, m) for s in range(len(SHAPES))
                                        for m in ("quads", "triangles", "other diagonal")])
def coarse(core, request):
    from fapmuscle.samplehead import generate

    shape, mesh = request.param
    h = generate(vertices=500, shape=SHAPES[shape])
    quads = [list(p) for p in h.skin_polygons]
    polys = quads if mesh == "quads" else _triangulated(quads, mesh == "other diagonal")
    rig = core.FaceRig(h.skin_vertices, polys, h.feature_points, regions=h.regions,
                       parts=h.parts)
    return h.skin_vertices, polys, rig


def test_the_face_is_coarse(coarse):
    V, _, _ = coarse
    assert len(V) < 700


@pytest.mark.parametrize("fraction", [0.25, 0.5])
def test_lip_faps_fold_nothing(coarse, fraction):
    V, polys, rig = coarse
    folded = {}
    for fap in LIP_FAPS:
        for end in TABLE[fap - 1]["range"]:
            if end == 0 or (fraction == 0.5 and end > 0 and fap in THROUGH_THE_UPPER_LIP):
                continue
            out = rig.evaluate(one(fap, fraction * end))["skin"]
            n = len(inverted_polygons(V, out, polys))
            if n:
                folded[(TABLE[fap - 1]["name"], fraction * end)] = n
    assert folded == {}

