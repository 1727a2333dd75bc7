"""The baseline: a thin-plate RBF warp of the FAP-coded point displacements, held still by
zero-displacement anchors on the back of the head."""

import numpy as np
from scipy.interpolate import RBFInterpolator

BACK_FRACTION = 0.8  # anchors: skin vertices this far back along the head's depth (+Y) or more
KERNEL = "thin_plate_spline"


def back_anchors(vertices):
    """Indices of the skin vertices on the back of the head (the face looks along -Y)."""
    y = vertices[:, 1]
    return np.nonzero(y >= y.min() + BACK_FRACTION * (y.max() - y.min()))[0]


def thin_plate_warp(sources, displacements, anchors, targets):
    """(T, 3) displacements at `targets`: sources (K, 3) moved by displacements (K, 3),
    anchors (A, 3) kept still."""
    centres = np.vstack([sources, anchors])
    values = np.vstack([displacements, np.zeros_like(anchors)])
    return RBFInterpolator(centres, values, kernel=KERNEL)(targets)
