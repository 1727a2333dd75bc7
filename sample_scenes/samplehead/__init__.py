"""The project's own procedural sample head (numpy only, no bpy).

    from samplehead import generate, write_obj, write_fp_json
    head = generate(vertices=20000, shape={"nose_length": 1.2})

A human head in Blender's axes (face along -Y, +Z up, the face's left at +X), in metres. The skin
is one connected quad mesh with the mouth cavity; the eye openings and the mouth are open
boundary loops and the neck is open at the bottom. Parts: eyeball_l, eyeball_r, teeth_upper,
teeth_lower, tongue. Feature points are MPEG-4 FDP ids; regions index REGION_NAMES."""

from .head import REGION_NAMES, Head, generate
from .objio import to_obj_axes, write_fp_json, write_obj
from .params import SHAPE_DEFAULTS

__all__ = ["generate", "write_obj", "write_fp_json", "Head", "REGION_NAMES", "SHAPE_DEFAULTS",
           "to_obj_axes"]
