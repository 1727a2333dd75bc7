"""Eye sockets: production heads run the lids' skin on behind them, lining the eyeball's socket,
so the eye has no opening. Where the eyeballs are known, the skin that lies on an eyeball's
sphere (the lining and the lids' inner margins) is left out, and the lids' margins become the
openings the fit's rims and the rules' eye points need."""

import numpy as np

# Skin within this many radii of an eyeball's centre lies on it (ICT's head: the lining at
# 0.87-1.07, the lids from 1.07 out).
ON_EYEBALL = 1.07


def sphere(points):
    """(centre, radius) of the least-squares sphere through `points` (n,3)."""
    P = np.asarray(points, dtype=np.float64)
    A = np.c_[2 * P, np.ones(len(P))]
    x = np.linalg.lstsq(A, (P ** 2).sum(axis=1), rcond=None)[0]
    c = x[:3]
    return c, float(np.sqrt(max(x[3] + c @ c, 0.0)))


def eyeballs(parts):
    """[(centre, radius)] of the eyeball parts among `parts` {name: (vertices, polygons)}."""
    out = []
    for name in ("eyeball_l", "eyeball_r"):
        if parts and name in parts:
            v = parts[name][0] if isinstance(parts[name], (tuple, list)) else parts[name]
            if len(v) >= 4:
                out.append(sphere(v))
    return out


def lining(vertices, balls):
    """(n,) bool: the vertices lying on one of the eyeballs `balls` [(centre, radius)]."""
    V = np.asarray(vertices, dtype=np.float64)
    out = np.zeros(len(V), dtype=bool)
    for c, r in balls:
        out |= np.linalg.norm(V - c, axis=1) < ON_EYEBALL * r
    return out
