"""Proportions of the sample head and its shape parameters.

Lengths are metres in Blender axes (face along -Y, +Z up, the face's left at +X). The origin is
on the neck's axis at pupil height; the surface is a radial function of the direction from it,
azimuth alpha (0 = straight ahead, + toward the face's left) and elevation beta (+ up)."""

import math
from dataclasses import dataclass

SHAPE_DEFAULTS = {"face_width": 1.0, "jaw_width": 1.0, "nose_length": 1.0,
                  "lip_thickness": 1.0, "eye_spacing": 1.0}
SHAPE_RANGE = (0.6, 1.6)

RAD = math.pi / 180.0


@dataclass(frozen=True)
class Proportions:
    """Everything that depends on the shape parameters, derived once per head."""
    face_width: float
    jaw_width: float
    nose_length: float
    lip_thickness: float
    eye_spacing: float
    # eyeballs
    eye_x: float = 0.0315
    eye_y: float = -0.0685
    eye_z: float = 0.0
    eye_radius: float = 0.0125
    iris_radius: float = 0.0058
    pupil_radius: float = 0.0022
    lid_gap: float = 0.0009  # margin of the lids above the eyeball surface
    corner_yaw: float = 66.0 * RAD  # eye corners, seen from the eyeball centre
    upper_pitch: float = 20.0 * RAD  # upper lid margin above the eye's axis
    lower_pitch: float = 21.0 * RAD
    canthal_tilt: float = 4.0 * RAD  # outer corner higher than the inner one
    # mouth
    mouth_beta: float = -35.5 * RAD  # the slit's row
    mouth_half_width: float = 0.025
    mouth_gap: float = 0.0035  # the slit is open this much in the middle

    @property
    def eye_center_x(self):
        return self.eye_x * self.eye_spacing


def proportions(shape=None):
    """Proportions for a shape dict NAME -> float (1.0 = default); unknown names -> ValueError."""
    values = dict(SHAPE_DEFAULTS)
    for name, value in (shape or {}).items():
        if name not in SHAPE_DEFAULTS:
            raise ValueError(f"unknown shape parameter {name!r}; known: {', '.join(SHAPE_DEFAULTS)}")
        value = float(value)
        if not (SHAPE_RANGE[0] <= value <= SHAPE_RANGE[1]):
            raise ValueError(f"shape parameter {name}={value} is outside {SHAPE_RANGE[0]}..{SHAPE_RANGE[1]}")
        values[name] = value
    return Proportions(**values)
