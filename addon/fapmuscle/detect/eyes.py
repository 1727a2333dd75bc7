"""Eye feature points: eyelids (3.1-3.4), pupils (3.5, 3.6), corners (3.7, 3.8, 3.11, 3.12).

Open eyes are boundary loops: corners are their lateral extremes, eyelid mid points the top
and bottom of the loop half way between the corners. Closed eyes (a skin surface across the
eye) are found from proportions and the eye crease: the pupil's distance from the midline is
about 1.27 times the mouth's outer half-width (anthropometric intercanthal / mouth width
ratios), its height the strongest horizontal crease of the depth map in the eye band."""

import numpy as np

from .openings import upper_lower
from .view import smooth1d

# MPEG-4 names: 3.1/3.3 left upper/lower lid, 3.2/3.4 right; 3.5/3.6 left/right pupil;
# 3.7 left eye's outer corner, 3.11 its inner; 3.8 right eye's inner, 3.12 its outer.
_SIDE = {1: {"up": "3.1", "lo": "3.3", "pupil": "3.5", "outer": "3.7", "inner": "3.11"},
         -1: {"up": "3.2", "lo": "3.4", "pupil": "3.6", "outer": "3.12", "inner": "3.8"}}


def from_loop(view, loop, side):
    """Points of one open eye from its boundary loop (side +1 = face's left)."""
    Q = view.Q
    P = Q[loop]
    o = int(np.argmax(side * P[:, 0]))  # outer corner: furthest from the midline
    i = int(np.argmin(side * P[:, 0]))
    up, lo = upper_lower(Q, loop, o, i)
    xc = 0.5 * (P[o, 0] + P[i, 0])
    names = _SIDE[side]
    pts = {names["outer"]: (Q[loop[o]], loop[o], 0.9), names["inner"]: (Q[loop[i]], loop[i], 0.9)}
    for key, chain in (("up", up), ("lo", lo)):
        v = chain[int(np.argmin(np.abs(Q[chain, 0] - xc)))]
        pts[names[key]] = (Q[v], v, 0.9)
    zc = 0.5 * (pts[names["up"]][0][2] + pts[names["lo"]][0][2])
    yc = float(P[:, 1].mean())
    # no eyeball given: the pupil sits just behind the opening's centre
    pts[names["pupil"]] = (np.array([xc, yc + 0.01, zc]), -1, 0.6)
    return pts


_ACROSS, _UP = 0, 2  # the head frame's axes (its R's rows): across the face, depth, up


def pupil_between_lids(R, pupil, upper, lower):
    """A pupil with no eyeball part, moved across the face and in height to midway between its
    lids' mid points (the fit and the openings land those on the eye itself; a pupil carried
    with the template, or placed by proportions, can miss the eye by a tenth of its width on
    another face); its depth is kept. Points in the input's axes, R the head frame's."""
    R = np.asarray(R, dtype=np.float64)
    mid = R @ (0.5 * (np.asarray(upper, dtype=np.float64) + np.asarray(lower, dtype=np.float64)))
    q = R @ np.asarray(pupil, dtype=np.float64)
    q[[_ACROSS, _UP]] = mid[[_ACROSS, _UP]]
    return (R.T @ q).tolist()


def _crease_height(view, x_e):
    """Height of the strongest horizontal (eyelid) crease near x_e in the eye band, or None:
    the sum over columns around x_e of the profile's concave curvature, per height."""
    D = view.D
    x_e = abs(x_e)
    acc = {}
    for side in (1, -1):
        for x in np.arange(0.6 * x_e, 1.4 * x_e, D.cell):
            zs, ys = view.column(side * x, 0.0, 0.7, half=0)
            if len(zs) < 30:
                continue
            ysm = smooth1d(ys, 2.5)
            d2 = np.zeros_like(ysm)
            d2[1:-1] = ysm[2:] + ysm[:-2] - 2 * ysm[1:-1]  # < 0 in a crease (y has a maximum)
            inner = slice(8, len(zs) - 8)  # the ends of a cut profile are no crease
            for g, val in zip(np.round(zs[inner] / D.cell).astype(np.int64),
                              np.maximum(-d2[inner], 0.0)):
                acc[g] = acc.get(g, 0.0) + val
    if not acc:
        return None
    g = np.array(sorted(acc))
    s = smooth1d(np.array([acc[k] for k in g]), 2.0)
    z = g * D.cell
    band = (z > 0.08) & (z < 0.55)
    if not band.any():
        return None
    i = np.flatnonzero(band)
    return float(z[i[np.argmax(s[i])]])


def closed(view, side, mouth_half_width, crease_z=None):
    """Points of one eye with no opening, from proportions and the eyelid crease."""
    names = _SIDE[side]
    x_e = 1.27 * mouth_half_width if mouth_half_width else 0.21
    z_e = crease_z if crease_z is not None else _crease_height(view, x_e)
    conf = 0.4 if z_e is not None else 0.2
    if z_e is None:
        z_e = 0.25
    half = 0.45 * x_e  # eye half-width
    pts = {}
    for key, x, z in (("outer", x_e + half, z_e), ("inner", x_e - half, z_e),
                      ("up", x_e, z_e + 0.25 * half), ("lo", x_e, z_e - 0.25 * half)):
        q, v = view.surface(side * x, z)
        pts[names[key]] = (q, v, conf)
    q, _ = view.surface(side * x_e, z_e)
    pts[names["pupil"]] = (q + np.array([0.0, 0.01, 0.0]), -1, conf)
    return pts


def pupil_from_part(view, verts, side):
    """Pupil of an eyeball part: its most forward point (the cornea's apex), frame coords."""
    P = (np.asarray(verts, dtype=np.float64) - view.tip) @ view.R.T / view.w
    k = int(np.argmin(P[:, 1]))
    return P[k], k
