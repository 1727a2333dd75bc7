"""Eye openings: where the holes sit in the (alpha, beta) grid, how the grid's rectangular rings
around a hole become round, and the eyelids that wrap the eyeball around the opening."""

from dataclasses import dataclass

import numpy as np

from .interp import smoothstep

WARP_REACH = 2.6  # rings out to this (normalised) distance are rounded
LID_FULL, LID_REACH = 1.7, 3.0  # all lid out to LID_FULL, blended into the face by LID_REACH
KX = 1.7


@dataclass(frozen=True)
class EyeHole:
    side: int  # +1 the face's left eye (+X), -1 the right
    center: np.ndarray  # eyeball centre (before the shape warp)
    alpha: float  # hole rectangle in the grid: middle column, half width
    half_alpha: float
    beta: float
    half_beta: float

    @property
    def alpha_range(self):
        a0 = self.side * self.alpha
        return (a0 - self.half_alpha, a0 + self.half_alpha)

    @property
    def beta_range(self):
        return (self.beta - self.half_beta, self.beta + self.half_beta)


def lid_direction(P, side, yaw, pitch):
    """Unit vectors from the eyeball centre; yaw > 0 is lateral (away from the nose)."""
    cp = np.cos(pitch)
    return np.stack([side * np.sin(yaw) * cp, -np.cos(yaw) * cp, np.sin(pitch)], axis=-1)


def margin_angles(P, cos_t, sin_t, ring=1.0):
    """Yaw and pitch of the lid at ring distance `ring` (1 = the margin), angle t around it."""
    grow = ring - 1.0
    yaw = P.corner_yaw * cos_t * (1 + 0.22 * grow)
    pitch_m = np.where(sin_t > 0, P.upper_pitch, P.lower_pitch)
    pitch = pitch_m * sin_t * (1 + 1.6 * grow) + P.canthal_tilt * cos_t
    return yaw, pitch


def eye_holes(P):
    holes = []
    for side in (1, -1):
        c = np.array([side * P.eye_center_x, P.eye_y, P.eye_z])
        dist = P.eye_radius + P.lid_gap
        pts = []
        for ct, st in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            yaw, pitch = margin_angles(P, np.array(float(ct)), np.array(float(st)))
            pts.append(c + dist * lid_direction(P, side, yaw, pitch))
        pts = np.array(pts)
        a = np.arctan2(pts[:, 0], -pts[:, 1]) * side
        b = np.arctan2(pts[:, 2], np.hypot(pts[:, 0], pts[:, 1]))
        holes.append(EyeHole(side, c, 0.5 * (a[0] + a[1]), 0.5 * abs(a[0] - a[1]),
                             0.5 * (b[2] + b[3]), 0.5 * (b[2] - b[3])))
    return holes


def local_coords(hole, alpha, beta):
    """Normalised coordinates around the hole: x lateral, y up; the hole is the unit square."""
    px = hole.side * (alpha - hole.side * hole.alpha) / hole.half_alpha
    py = (beta - hole.beta) / hole.half_beta
    return px, py


def _stretch(x):
    """Beyond the hole's sides, horizontal distance counts KX times: the rings reach as far
    toward the nose and the temple as they reach up and down, not three eye widths."""
    ax = np.abs(x)
    return np.sign(x) * np.where(ax > 1, 1 + (ax - 1) * KX, ax)


def _unstretch(x):
    ax = np.abs(x)
    return np.sign(x) * np.where(ax > 1, 1 + (ax - 1) / KX, ax)


def round_rings(hole, alpha, beta):
    """Grid parameters with the square rings around the hole pulled onto circles (fading out),
    plus the fully rounded ring radius and angle (cos t, sin t) for the lids."""
    px, py = local_coords(hole, alpha, beta)
    px = _stretch(px)
    s = np.maximum(np.abs(px), np.abs(py))
    n = np.maximum(np.hypot(px, py), 1e-12)
    k = s / n
    w = 1 - smoothstep(1.0, WARP_REACH, s)
    f = 1 + w * (k - 1)
    a2 = hole.side * (hole.alpha + _unstretch(px * f) * hole.half_alpha)
    b2 = hole.beta + py * f * hole.half_beta
    return a2, b2, s, px / n, py / n


def apply_lids(pts, alpha, beta, P, holes, centers):
    """Blend the skin near each hole onto a shell around the eyeball, then keep every skin point
    outside the eyeball by the lid gap (the lids never cut into the eye)."""
    out = pts.copy()
    for hole, c in zip(holes, centers):
        _, _, ring, ct, st = round_rings(hole, alpha, beta)
        near = ring < LID_REACH
        if not np.any(near):
            continue
        r, cn, sn = ring[near], ct[near], st[near]
        yaw, pitch = margin_angles(P, cn, sn, r)
        grow = np.maximum(r - 1, 0.0)
        # lid thickness grows away from the margin; a shallow crease above the upper lid
        dist = P.eye_radius + P.lid_gap + 0.0030 * np.sqrt(grow) + 0.0008 * grow
        dist = dist - 0.0024 * np.exp(-((r - 2.0) / 0.3) ** 2) * np.clip(sn, 0, 1) ** 2
        lid = c + dist[:, None] * lid_direction(P, hole.side, yaw, pitch)
        w = (1 - smoothstep(LID_FULL, LID_REACH, r))[:, None]
        out[near] = w * lid + (1 - w) * out[near]
    for c in centers:
        d = out - c
        n = np.linalg.norm(d, axis=1)
        lim = P.eye_radius + P.lid_gap
        bad = n < lim
        out[bad] = c + d[bad] / n[bad, None] * lim
    return out
