"""FAP values from captured point motion, as the standard defines them, and back: each
translation FAP's value is its feature point's displacement along the FAP's axis over its FAPU."""

import numpy as np

from ..errors import FapmuscleError
from ..fap_names import NUM_FAPS


def coded_faps(table, fdps):
    """The translation FAPs whose feature point is one of `fdps`: (number, fdp, axis, sign, unit)."""
    return [(f["number"], f["fdp"], f["axis"], f["sign"], f["unit"]) for f in table
            if f["kind"] == "translation" and f["fdp"] in fdps]


def fap_values(faps, point_displacements, fapu):
    """(NUM_FAPS,) FAP i+1 at index i in FAPU; point_displacements FDP id -> (3,) Blender axes."""
    values = np.zeros(NUM_FAPS)
    for number, fdp, axis, sign, unit in faps:
        if not fapu.get(unit, 0) > 0:
            raise FapmuscleError(f"FAP {number}: its unit {unit} is not positive ({fapu})")
        values[number - 1] = sign * point_displacements[fdp][axis] / fapu[unit]
    return values


def point_displacements(faps, values, fapu):
    """FDP id -> (3,): each point moved by its FAPs' values times FAPU along their axes."""
    out = {}
    for number, fdp, axis, sign, unit in faps:
        d = out.setdefault(fdp, np.zeros(3))
        d[axis] += sign * values[number - 1] * fapu[unit]
    return out
