"""Rotations between a file's axes and Blender's face axes (face looks along -Y, +Z up).
A file is described by the axis its face looks along and its up axis, e.g. OBJ's usual
forward "+Z", up "+Y" (what Blender's OBJ importer assumes)."""

import numpy as np

from ..errors import FapmuscleError

AXES = {"+X": (1, 0, 0), "-X": (-1, 0, 0), "+Y": (0, 1, 0), "-Y": (0, -1, 0), "+Z": (0, 0, 1),
        "-Z": (0, 0, -1)}


def axis(name, what):
    key = name.upper() if name[0] in "+-" else "+" + name.upper()
    if key not in AXES:
        raise FapmuscleError(f"{what} {name!r} is not one of {', '.join(AXES)}")
    return np.array(AXES[key], dtype=np.float64)


def to_blender(forward="+Z", up="+Y"):
    """(3,3) R with R @ p_file = p_blender: forward -> -Y, up -> +Z, and up x forward -> +X."""
    f, u = axis(forward, "forward axis"), axis(up, "up axis")
    if abs(f @ u) > 0.5:
        raise FapmuscleError(f"forward {forward} and up {up} must be different axes")
    src = np.column_stack([np.cross(u, f), f, u])
    dst = np.column_stack([(1.0, 0, 0), (0, -1.0, 0), (0, 0, 1.0)])
    return dst @ src.T
