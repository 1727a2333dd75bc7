"""The sample head's eyebrows: their feature points and the painted brow through them.

MPEG-4 puts 4.1/4.2 at the brow's inner corner, 4.3/4.4 at its uppermost point and 4.5/4.6 at
its outer corner, on the brow's upper edge (where the 68-point iBUG layout marks it too). The
heights follow real faces, in eye separations above the eyes' line: inner 0.37, top 0.40, outer
0.26 (MediaPipe's canonical face 0.38/0.39/0.26; a brow that rises to its top over the iris's
outer edge and falls to the tail)."""

import numpy as np

from .params import RAD

D = RAD
BROW_HALF_LENGTH = 16.5 * D
# (inner, top, outer): (degrees of alpha from the eye's centre, beta in degrees) on the upper edge.
# The outer end sits where the skin has turned to face sideways over the temple (normal 0.84
# lateral, as on MediaPipe's face and ICT's head), not under the brow ridge.
BROW_POINTS = ((-14.5, 13.0), (1.0, 14.7), (17.0, 10.3))
# The brow's ends, in BROW_HALF_LENGTH from the eye's alpha, and its half-thickness (degrees) at
# the middle and how much it thins toward the ends.
_END = 1.1
_HALF_MIDDLE, _HALF_THINNING = 2.5, 1.3
# The points lie this far (degrees) inside the upper edge, so the brows region holds them where
# the grid resolves the brow (a coarse grid's nearest vertex may fall on the forehead).
_POINT_INSET = 0.4
# The upper edge as beta(u), u = -1 at the inner end .. +1 at the outer: the parabola through the
# three points.
_UPPER = np.polyfit([da * D / BROW_HALF_LENGTH for da, _ in BROW_POINTS],
                    [b * D for _, b in BROW_POINTS], 2)


def brow_field(a, b, ea):
    """The eyebrow, an arch from above the inner eye corner out past the outer one, as a signed
    angular distance (radians): > 0 inside, 0 on its edge."""
    u = (np.abs(a) - ea) / BROW_HALF_LENGTH
    half = (_HALF_MIDDLE - _HALF_THINNING * np.abs(u)) * D
    centre = np.polyval(_UPPER, u) + _POINT_INSET * D - half
    return np.minimum(half - np.abs(b - centre), (_END - np.abs(u)) * BROW_HALF_LENGTH)


def brow_band(a, b, ea):
    return brow_field(a, b, ea) >= 0
