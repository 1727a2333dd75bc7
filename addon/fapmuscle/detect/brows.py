"""Eyebrows (4.1-4.6) and hairline (11.1-11.3): ridges of the front depth map above the eyes.

A brow point is the most forward point (the brow ridge) of the vertical profile above the
upper eyelid; with no ridge in reach it falls back on a typical height above the lid."""

import numpy as np

from .view import local_extrema, smooth1d

_BROW = {1: ("4.1", "4.3", "4.5"), -1: ("4.2", "4.4", "4.6")}


def _ridge(view, x, z_lid):
    zs, ys = view.column(x, z_lid + 0.03, z_lid + 0.32)
    if len(zs) < 8:
        return None, 0.0
    ys = smooth1d(ys, 2.0)
    mins = [i for i in local_extrema(ys, "min") if 2 < i < len(ys) - 3]
    if not mins:
        return None, 0.0
    k = min(mins, key=lambda i: ys[i])
    return float(zs[k]), 0.6


def brows(view, eye):
    """eye: {side: (inner corner q, centre q, outer corner q, upper lid q)} -> brow points."""
    pts = {}
    for side, names in _BROW.items():
        inner, centre, outer, lid = eye[side]
        xs = (inner[0] - side * 0.01, centre[0] + 0.25 * (outer[0] - centre[0]),
              outer[0] + side * 0.05)
        for name, x in zip(names, xs):
            z, conf = _ridge(view, x, lid[2])
            if z is None:
                z, conf = lid[2] + 0.13, 0.3
            q, v = view.surface(x, z)
            pts[name] = (q, v, conf)
    return pts


def hairline(view, brow_z, eye_x):
    """11.1 (middle), 11.2 (right), 11.3 (left): where the forehead turns back (slope past
    45 deg) above the brows, or the top of the surface; a guess without hair geometry."""
    pts = {}
    for name, x in (("11.1", 0.0), ("11.2", -eye_x), ("11.3", eye_x)):
        zs, ys = view.column(x, brow_z + 0.05, 1.2)
        if len(zs) < 5:
            continue
        slope = np.gradient(smooth1d(ys, 2.0), zs)
        steep = np.flatnonzero(slope > 1.0)
        k = int(steep[0]) if len(steep) else len(zs) - 1
        q, v = view.surface(x, zs[k])
        pts[name] = (q, v, 0.3)
    return pts
