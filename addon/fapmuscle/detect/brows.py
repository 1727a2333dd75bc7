"""Eyebrows (4.1-4.6) and hairline (11.1-11.3): ridges of the front depth map above the eyes.

A brow point is the most forward point (the brow ridge) of the vertical profile above the
upper eyelid; with no ridge in reach it falls back on a typical height above the lid."""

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
        xs = (inner[0] - side * 0.01, centre[0] + 0.5 * (outer[0] - centre[0]),
              outer[0] + side * 0.06)
        for name, x in zip(names, xs):
            z, conf = _ridge(view, x, lid[2])
            if z is None:
                z, conf = lid[2] + 0.13, 0.3
            q, v = view.surface(x, z)
            pts[name] = (q, v, conf)
    return pts


def hairline(view, brow_z, outer_brow_x):
    """11.1 (middle), 11.2 (right), 11.3 (left): a guess without hair geometry, from typical
    proportions: the hairline runs about a third of a head width above the brows, its sides
    above the outer brows and a little lower; capped at the top of a face mask."""
    pts = {}
    z_mid = brow_z + 0.32
    for name, x, z in (("11.1", 0.0, z_mid), ("11.2", -0.85 * outer_brow_x, z_mid - 0.07),
                       ("11.3", 0.85 * outer_brow_x, z_mid - 0.07)):
        zs, _ = view.column(x, brow_z, z)
        if len(zs) == 0:
            continue
        q, v = view.surface(x, min(z, zs.max()))
        pts[name] = (q, v, 0.25)
    return pts
