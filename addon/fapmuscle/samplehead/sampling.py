"""Where the skin grid's lines go: the breakpoints every density keeps, the surface's arc length
along each axis, and the spacing that gives the requested vertex count."""

import numpy as np

from . import grid, mouth
from .params import RAD
from .surface import (CHIN_BETA, CUPID_ALPHA, TIP_DEG, face_points, lip_heights, menton_beta,
                      mouth_corner_alpha, nose_beta, shape_warp)

BETA_SWITCH = -70 * RAD  # below this elevation the neck is lofted straight down
NECK_LENGTH = 0.055  # of the lofted neck, for the count of its rows


def alpha_breaks(P, holes):
    """Grid columns that must exist: the back seam, midline, mouth corners and the lips'
    midpoints, the cupid's bow, the eye holes' edges and middles."""
    amc = mouth_corner_alpha(P)
    b = [-np.pi, 0.0, amc, -amc, amc / 2, -amc / 2, CUPID_ALPHA, -CUPID_ALPHA, np.pi]
    for h in holes:
        a0, a1 = h.alpha_range
        b += [a0, a1, h.side * h.alpha]
    return np.unique(np.round(b, 12))


def beta_breaks(P, holes):
    """Grid rows that must exist: the eye holes, the mouth slit, and the rows of the midline's
    feature points (brows, nose tip and base, lip borders, chin, bottom of the chin)."""
    h = holes[0]
    hu, hl = lip_heights(np.array(0.0), P)
    b = [BETA_SWITCH, P.mouth_beta, h.beta, h.beta - h.half_beta, h.beta + h.half_beta, np.pi / 2,
         nose_beta(TIP_DEG, P), nose_beta(-27.5, P), P.mouth_beta + float(hu), P.mouth_beta - float(hl),
         CHIN_BETA, menton_beta(P), 10.3 * RAD, 47.0 * RAD]
    return np.unique(np.round(b, 12))


def metrics(P):
    fa = np.linspace(-np.pi, np.pi, 1441)
    rows = np.array([25, 0, -20, -35.5, -50]) * RAD
    A, B = np.meshgrid(fa, rows)
    la = grid.arc_length(shape_warp(face_points(A, B, np.zeros_like(A), P), P))
    fb = np.linspace(BETA_SWITCH, np.pi / 2, 1201)
    cols = np.array([0, 0, 20, -20, 45, -45, 90, -90, 135, -135, 180]) * RAD
    B2, A2 = np.meshgrid(fb, cols)
    lb = grid.arc_length(shape_warp(face_points(A2, B2, np.zeros_like(A2), P), P))
    return fa, la, fb, lb


def _estimate(spacing, ab, bb, fa, la, fb, lb, holes):
    na = grid.axis_count(ab, fa, la, spacing) - 1
    nb = grid.axis_count(bb, fb, lb, spacing) - 1  # ring rows below the pole
    n_neck = max(2, int(round(NECK_LENGTH / spacing)))
    removed = 0
    for h in holes:  # interior of a hole, roughly
        fr = (h.half_alpha * 2 * 0.09) * (h.half_beta * 2 * 0.09) / spacing ** 2
        removed += max(1, int(fr))
    slit = max(1, int(round(0.05 / spacing)))
    cav = len(mouth.ring_taus(spacing)) * 2 * (slit + 1) + slit
    return 1 + na * (nb + n_neck) - removed + slit + cav


def choose_spacing(n, *args):
    lo, hi = 1e-4, 0.05
    for _ in range(40):
        mid = np.sqrt(lo * hi)
        if _estimate(mid, *args) > n:
            lo = mid
        else:
            hi = mid
    return np.sqrt(lo * hi)


def neck_rows(spacing):
    return max(2, int(round(NECK_LENGTH / spacing)))
