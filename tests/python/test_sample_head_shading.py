"""Issue 15, pictures 3: the sample head's hair, brows and lips are smooth vertex masks (signed
distances from their edges), not per-polygon materials cut along the polygon edges."""

import numpy as np

from fapmuscle.samplehead import generate, materials


def _corner_values(head, channel):
    """The channel at the corners of each skin polygon the mask shader colours."""
    c = head.vertex_colors["skin"][:, channel]
    return [c[p] for p, m in zip(head.skin_polygons, head.face_materials["skin"]) if m == "skin"]


def test_only_the_mouth_inside_is_a_polygon_material():
    head = generate(vertices=6000)
    assert set(head.face_materials["skin"]) == {"skin", "mouth"}
    assert head.vertex_colors["skin"].shape == (len(head.skin_vertices), len(materials.MASKS))


def test_each_mask_is_a_distance_field_whose_edge_cuts_through_polygons():
    head = generate(vertices=6000)
    for channel, name in enumerate(materials.MASKS):
        values = _corner_values(head, channel)
        cut = [v for v in values if v.min() < 0.5 < v.max()]
        assert len(cut) >= 8, name  # the edge crosses polygons rather than following them
        # between 0 and 1 near the edge: a ramp the renderer interpolates, not a 0/1 label
        ramp = np.concatenate(cut)
        assert np.mean((ramp > 0.02) & (ramp < 0.98)) > 0.9, name


def test_the_lips_red_agrees_with_the_lip_region():
    from fapmuscle.samplehead.regions import LIPS

    head = generate(vertices=6000)
    red = head.vertex_colors["skin"][:, materials.MASKS.index("lips")] > 0.5
    assert red.sum() > 20 and np.all(head.regions[red] == LIPS)
