"""The skin's position at grid parameters (alpha, beta): the one formula for the grid's vertices
and for feature points' exact spots between them."""

import numpy as np

from .eyes import apply_lids, round_rings
from .surface import face_points, shape_warp

# Square grid rings around an eye hole within this many rings are pulled onto circles.
ROUNDED_RINGS = 3


def skin_at(P, holes, alpha, beta, side):
    """(n, 3) skin positions; side: +1 on the upper lip's slit row, -1 on the lower lip's, else 0."""
    alpha, beta = np.asarray(alpha, dtype=np.float64), np.asarray(beta, dtype=np.float64)
    a2, b2 = alpha.copy(), beta.copy()
    for h in holes:
        ra, rb, ring, _, _ = round_rings(h, alpha, beta)
        near = ring < ROUNDED_RINGS
        a2[near], b2[near] = ra[near], rb[near]
    pts = shape_warp(face_points(a2, b2, np.asarray(side, dtype=np.float64), P), P)
    centers = [shape_warp(h.center[None], P)[0] for h in holes]
    return apply_lids(pts, alpha, beta, P, holes, centers)
