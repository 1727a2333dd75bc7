"""The project's own procedural sample head (numpy only, no bpy).

    from fapmuscle.samplehead import generate, write_obj, write_fp_json
    head = generate(vertices=20000, shape={"nose_length": 1.2})

A human head in Blender's axes (face along -Y, +Z up, the face's left at +X), in metres. The skin
is one connected quad mesh with the mouth cavity; the eye openings and the mouth are open
boundary loops and the neck is open at the bottom. Parts: eyeball_l, eyeball_r, teeth_upper,
teeth_lower, tongue. Feature points are MPEG-4 FDP ids; regions index REGION_NAMES.

The mouth: the lower lip's rolled edge runs on into the cavity floor, back wall and roof; the
roof's front edge is free, tucked behind the upper lip's edge. So the mouth's boundary loop is the
upper lip's edge (2.2, 2.6, 2.7 on it) plus the roof's edge, joined at the corners (2.4 = 8.3,
2.5 = 8.4, the loop's x extremes); 2.3, 2.8, 2.9 are on the lower lip's edge of the slit, which
is not a boundary. 9.15 is the nose base (as ENS0 and MNS0 use it); 7.1 and 11.5 lie off the
surface (vertex -1)."""

from .head import REGION_NAMES, Head, generate
from .objio import to_obj_axes, write_fp_json, write_obj
from .params import SHAPE_DEFAULTS

__all__ = ["generate", "write_obj", "write_fp_json", "Head", "REGION_NAMES", "SHAPE_DEFAULTS",
           "to_obj_axes"]
