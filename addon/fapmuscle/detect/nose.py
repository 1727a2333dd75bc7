"""Nose feature points: tip (9.3), nose base (9.15), nostrils (9.1 left, 9.2 right)."""

import numpy as np

from .view import local_extrema, smooth1d


def tip(view):
    """9.3: the most forward vertex near the midline close to the frame's nose tip."""
    Q = view.Q
    near = view.front & (np.abs(Q[:, 0]) < 0.02) & (np.linalg.norm(Q, axis=1) < 0.06)
    if not near.any():
        q, v = view.surface(0.0, 0.0)
        return q, v, 0.6
    idx = np.flatnonzero(near)
    v = int(idx[np.argmin(Q[idx, 1])])
    return Q[v].copy(), v, 0.9


def nostrils(view, z_base):
    """9.1/9.2: the nostrils' outer walls a third of the way from tip to base, on the row's
    depth profile: inside the knee where the nose's steep side wall flattens onto the cheek."""
    z = 0.3 * z_base
    pts = {}
    for side, name in ((1, "9.1"), (-1, "9.2")):
        xs, ys = view.row(z, 0.0, 0.3) if side > 0 else view.row(z, -0.3, 0.0)
        if len(xs) < 10:
            q, v = view.surface(side * 0.1, z)
            pts[name] = (q, v, 0.2)
            continue
        order = np.argsort(side * xs)
        xs, ys = side * xs[order], smooth1d(ys[order], 2.5)
        d2 = np.gradient(np.gradient(ys, xs), xs)
        m = np.flatnonzero((xs > 0.07) & (xs < 0.22))
        k = m[np.argmin(d2[m])] if len(m) else int(np.argmin(np.abs(xs - 0.12)))
        # a bulging ala in front of the knee: the nostril point sits on its outer wall,
        # half way from the bulge's front to the knee; a flat-sided nose: just inside the knee
        bumps = [b for b in local_extrema(ys, "min") if 0.03 < xs[b] < xs[k] - 0.01]
        x = 0.5 * (xs[bumps[-1]] + xs[k]) if bumps else xs[k] - 0.01
        q, v = view.surface(side * max(x, 0.03), z)
        pts[name] = (q, v, 0.5)
    return pts
