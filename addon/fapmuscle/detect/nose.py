"""Nose feature points: tip (9.3), nose base (9.15), nostrils (9.1 left, 9.2 right)."""

import numpy as np

from .view import smooth1d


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
    """9.1/9.2: the lateral ends of the nose half way between tip and base: the knee of the
    row's depth profile where the nose's steep side wall flattens onto the cheek, taken a
    little inside it (on the ala's wall)."""
    z = 0.5 * z_base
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
        q, v = view.surface(side * max(xs[k] - 0.02, 0.03), z)
        pts[name] = (q, v, 0.5)
    return pts
