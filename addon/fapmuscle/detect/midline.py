"""Landmarks of the midline profile below the nose tip, read from the front depth map.

Going down from the nose tip (all in the normalised frame): subnasale (deepest point under
the nose, 9.15), upper lip (most forward, 8.1), the lip line (deepest crease, or the mouth
opening), lower lip (8.2), the mentolabial sulcus, the chin boss (2.10) and the chin bottom
(2.1). y grows backwards, so bumps are minima of y and creases maxima."""

import numpy as np

from ..samplehead.surface import MENTON_FACING
from .view import local_extrema, smooth1d

# The chin's bottom vertex is looked for this close to the midline and to the profile's point
# (head widths).
MIDLINE_BAND = 0.015
CHIN_REACH = 0.05


def _argmin_in(zs, ys, lo, hi):
    m = (zs >= lo) & (zs <= hi)
    if not m.any():
        return None
    i = np.flatnonzero(m)
    return int(i[np.argmin(ys[i])])


def _argmax_in(zs, ys, lo, hi):
    m = (zs >= lo) & (zs <= hi)
    if not m.any():
        return None
    i = np.flatnonzero(m)
    return int(i[np.argmax(ys[i])])


def crease_strength(zs, ys, i, above=0.08, below=0.1):
    """How far the profile point i lies behind the bumps on both sides of it (0 if one side
    has none)."""
    z, y = zs[i], ys[i]
    up = (zs > z) & (zs <= z + above)
    dn = (zs < z) & (zs >= z - below)
    if not up.any() or not dn.any():
        return 0.0
    return float(y - max(ys[up].min(), ys[dn].min()))


def profile_landmarks(view, mouth_z=None):
    """Dict of midline landmark -> (z, y, confidence) on the normalised frame's x = 0 line.

    mouth_z: height of the lip line when a mouth opening gave it; otherwise the deepest
    crease between the lips is used (joined lips), with a lower confidence."""
    zs, ys = view.column(0.0, -1.0, 0.05)
    if len(zs) < 10:
        return {}
    ys = smooth1d(ys, 1.0)
    out = {}
    i = _argmax_in(zs, ys, -0.13, -0.02)
    out["subnasale"] = (zs[i], ys[i], 0.7)
    z_sn = zs[i]
    if mouth_z is None:
        pits = local_extrema(ys, "max")
        pits = [p for p in pits if z_sn - 0.22 <= zs[p] <= z_sn - 0.04]
        if pits:
            strength = [crease_strength(zs, ys, p) for p in pits]
            k = pits[int(np.argmax(strength))]
            out["lipline"] = (zs[k], ys[k], float(np.clip(max(strength) / 0.01, 0.2, 0.8)))
        else:
            z = z_sn - 0.1
            out["lipline"] = (z, float(np.interp(z, zs, ys)), 0.2)
    else:
        out["lipline"] = (mouth_z, float(np.interp(mouth_z, zs, ys)), 0.9)
    z_line = out["lipline"][0]
    i = _argmin_in(zs, ys, z_line + 0.008, z_sn - 0.01)
    if i is not None:
        # the upper vermilion border: between the lip's most forward point and the knee
        # above it where the philtrum's slope turns into the lip's bulge (thin lips put the
        # border at the bulge, full lips at the knee)
        d2 = np.gradient(np.gradient(ys, zs), zs)
        k = np.flatnonzero((zs < z_sn - 0.01) & (zs > zs[i]))
        z81 = zs[i] if not len(k) else 0.5 * (zs[i] + zs[k[np.argmin(d2[k])]])
        out["upper_lip"] = (z81, float(np.interp(z81, zs, ys)), 0.6)
    i = _argmin_in(zs, ys, z_line - 0.15, z_line - 0.008)
    if i is None:
        return out
    z_ll, y_ll = zs[i], ys[i]
    # below the lower lip the front silhouette ends at the chin (the profile jumps back to
    # the neck) or at a mask's border: everything chin-related lies above that end
    end = _silhouette_end(zs, ys, z_ll)
    z_end = zs[end]
    # the sulcus: the deepest crease under the lower lip, if the chin comes forward below it
    pits = [p for p in local_extrema(ys, "max") if max(z_ll - 0.22, z_end) < zs[p] <= z_ll - 0.02]
    strength = [crease_strength(zs, ys, p, above=0.1, below=min(0.2, zs[p] - z_end))
                for p in pits]
    if pits and max(strength) > 0.002:
        j = pits[int(np.argmax(strength))]
        # the lower vermilion border: below the lip's bulge, between a third of the way to
        # the sulcus and where the bulge falls away fastest into it
        slope = np.gradient(ys, zs)
        m = np.flatnonzero((zs < z_ll) & (zs > zs[j]))
        z_fall = zs[m[np.argmin(slope[m])]] if len(m) else z_ll
        z82 = 0.5 * (z_ll + 0.3 * (zs[j] - z_ll) + z_fall)
        out["lower_lip"] = (z82, float(np.interp(z82, zs, ys)), 0.6)
        out["sulcus"] = (zs[j], ys[j], 0.6)
        k = _argmin_in(zs, ys, max(zs[j] - 0.22, z_end), zs[j] - 0.02)
        if k is not None:
            out["chin"] = (zs[k], ys[k], 0.6)
    else:
        out["lower_lip"] = (z_ll, y_ll, 0.6)
        # no sulcus: the chin boss is the knee where the receding profile straightens
        m = np.flatnonzero((zs < z_ll - 0.02) & (zs > max(z_ll - 0.25, z_end)))
        if len(m) > 4:
            d2 = np.gradient(np.gradient(ys, zs), zs)
            k = int(m[np.argmin(d2[m])])
            out["chin"] = (zs[k], ys[k], 0.4)
    out["chin_bottom"] = chin_bottom(view, zs, ys, end, out.get("chin"))
    bottom = _chin_edge(view, zs, ys, end)
    if "sulcus" in out:
        out["chin"] = chin_boss(zs, ys, out["sulcus"], bottom) or out.get("chin")
    elif "chin" in out and len(bottom) > 3:
        # a whole head with a flat chin front: the lip's border is where the lip falls away
        # fastest toward the knee under it, and the boss lies between that knee and the
        # chin's lower edge, not at the knee
        slope = np.gradient(ys, zs)
        m = np.flatnonzero((zs < z_ll) & (zs > out["chin"][0]))
        if len(m):
            z82 = zs[m[np.argmin(slope[m])]]
            out["lower_lip"] = (z82, float(np.interp(z82, zs, ys)), 0.5)
        out["chin"] = chin_boss(zs, ys, out["chin"], bottom) or out["chin"]
    return out


def _silhouette_end(zs, ys, z_from):
    """Index of the last profile sample, going down from z_from, before the profile jumps
    back by more than 5% of the head width (or of the lowest sample)."""
    below = np.flatnonzero(zs < z_from)[::-1]  # going down
    if not len(below):
        return int(np.argmin(zs))
    for a, b in zip(below[:-1], below[1:]):
        if ys[b] - ys[a] > 0.05:
            return int(a)
    return int(below[-1])


def chin_bottom(view, zs, ys, end, chin=None):
    """2.1, the bottom of the chin: going down the profile from the chin's most forward point
    (`chin`) to the front silhouette's end (profile sample `end`), where the profile first faces
    halfway down (MENTON_FACING, as the template places it); the midline vertex nearest that.
    For a mask cut at the chin, the profile's lowest point."""
    z0, y0 = zs[end], ys[end]
    if end == int(np.argmin(zs)):
        return (z0, y0, 0.5)
    z, y = z0, y0
    if chin is not None:
        k = np.flatnonzero((zs <= chin[0]) & (zs >= z0))[::-1]  # going down
        for a, m, b in zip(k[:-2], k[1:-1], k[2:]):  # over two steps: one step can be noise
            if np.arctan2(ys[b] - ys[a], zs[a] - zs[b]) >= MENTON_FACING:
                z, y = zs[m], ys[m]
                break
    Q = view.Q
    m = view.surf.used & (np.abs(Q[:, 0]) < MIDLINE_BAND)
    m &= (np.abs(Q[:, 2] - z) < CHIN_REACH) & (np.abs(Q[:, 1] - y) < CHIN_REACH)
    idx = np.flatnonzero(m)
    if not len(idx):
        return (z, y, 0.5)
    v = idx[np.argmin((Q[idx, 1] - y) ** 2 + (Q[idx, 2] - z) ** 2)]
    return (float(Q[v, 2]), float(Q[v, 1]), 0.6, int(v))


def _chin_edge(view, zs, ys, end):
    """Where the front silhouette ends under the chin (profile sample `end`): the midline vertex
    on the chin's underside just behind that edge; for a mask cut at the chin, the profile's
    lowest point. The chin boss's chord ends there."""
    z0, y0 = zs[end], ys[end]
    if end == int(np.argmin(zs)):
        return (z0, y0, 0.5)
    Q = view.Q
    m = view.surf.used & (np.abs(Q[:, 0]) < MIDLINE_BAND) & (Q[:, 2] > z0 - 0.1) & (Q[:, 2] < z0 + 0.02)
    m &= (Q[:, 1] > y0 - 0.02) & (Q[:, 1] < y0 + 0.08)
    idx = np.flatnonzero(m)
    if not len(idx):
        return (z0, y0, 0.5)
    v = idx[np.argmin((Q[idx, 1] - y0 - 0.03) ** 2 + (Q[idx, 2] - z0 + 0.005) ** 2)]
    return (float(Q[v, 2]), float(Q[v, 1]), 0.6, int(v))


def chin_boss(zs, ys, sulcus, bottom):
    """2.10, the chin boss: half way between the chin's most forward point and its point
    furthest ahead of the chord from the mentolabial sulcus to the chin's edge (the two agree
    on a pointed chin and bracket the middle of a flat one)."""
    (za, ya), (zb, yb) = sulcus[:2], bottom[:2]
    m = np.flatnonzero((zs < za) & (zs > zb))
    if len(m) < 3:
        return None
    t = (zs[m] - za) / (zb - za)
    ahead = (ya + t * (yb - ya)) - ys[m]
    k = m[int(np.argmax(ahead))]
    f = m[int(np.argmin(ys[m]))]
    z = 0.5 * (zs[k] + zs[f])
    return (z, float(np.interp(z, zs, ys)), 0.6)
