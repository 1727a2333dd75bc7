"""Eye sockets: production heads run the lids' skin on behind them, lining the eyeball's socket,
so the eye has no opening. Where both eyeballs are known and neither eye has an opening, the
skin that lies on an eyeball's sphere (the lining and the lids' inner margins) is left out, and
the lids' margins become the openings the fit's rims and the rules' eye points need. A face
whose eyes are open holes already (MakeHuman's, with socket bags behind them) keeps its skin."""

import numpy as np

from . import mesh

# Skin within this many radii of an eyeball's centre lies on it (ICT's head: the lining at
# 0.87-1.07, the lids from 1.07 out).
ON_EYEBALL = 1.07
# An eye already has an opening when a boundary vertex of the skin lies within this many radii
# of its eyeball's centre (the lids' margins).
OPENING_REACH = 1.6
# An eyeball part is a sphere when its points lie within this fraction of its radius of the
# fitted sphere (RMS); a disc or a misread part is not.
SPHERE_TOLERANCE = 0.08
MIN_POINTS = 10


def sphere(points):
    """(centre, radius) of the least-squares sphere through `points` (n,3), or None when they
    do not lie on one."""
    P = np.asarray(points, dtype=np.float64)
    if len(P) < MIN_POINTS:
        return None
    A = np.c_[2 * P, np.ones(len(P))]
    x, _, rank, _ = np.linalg.lstsq(A, (P ** 2).sum(axis=1), rcond=None)
    c = x[:3]
    r2 = x[3] + c @ c
    if rank < 4 or not r2 > 0:
        return None
    r = float(np.sqrt(r2))
    rms = float(np.sqrt(np.mean((np.linalg.norm(P - c, axis=1) - r) ** 2)))
    return (c, r) if rms <= SPHERE_TOLERANCE * r else None


def eyeballs(parts):
    """[(centre, radius)] of the two eyeball parts among `parts` {name: (vertices, polygons)},
    or [] unless both are spheres."""
    out = []
    for name in ("eyeball_l", "eyeball_r"):
        if not parts or name not in parts:
            return []
        s = sphere(mesh.part_vertices(parts[name]))
        if s is None:
            return []
        out.append(s)
    return out


def lining(vertices, polygons, balls):
    """(n,) bool: the vertices lying on the eyeballs `balls` [(centre, radius)], when no eye has
    an opening yet; else none."""
    V = np.asarray(vertices, dtype=np.float64)
    out = np.zeros(len(V), dtype=bool)
    if not balls:
        return out
    rim = np.unique(np.concatenate(mesh.boundary_loops(polygons) or [np.zeros(0, np.int64)]))
    for c, r in balls:
        if len(rim) and (np.linalg.norm(V[rim] - c, axis=1) < OPENING_REACH * r).any():
            return np.zeros(len(V), dtype=bool)
        out |= np.linalg.norm(V - c, axis=1) < ON_EYEBALL * r
    return out
