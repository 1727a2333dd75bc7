"""The skin as a radial function of direction (alpha, beta) from the origin.

The base is three midline/side profiles (front, side, back) joined by a superellipse around each
elevation; face features are smooth radial displacement fields on top. Angles are radians."""

import numpy as np

from .interp import bump, pchip, smoothstep
from .params import RAD

# Profile points (horizontal distance, height) in metres: front midline (face, under the nose),
# back midline and side (ear line). They become ray distance as a function of elevation.
FRONT = [(0.040, 0.118), (0.068, 0.100), (0.080, 0.082), (0.090, 0.055), (0.095, 0.030),
         (0.097, 0.016), (0.092, 0.006), (0.091, -0.005), (0.093, -0.020), (0.095, -0.040),
         (0.096, -0.050), (0.097, -0.060), (0.095, -0.067), (0.094, -0.075), (0.0915, -0.087),
         (0.0895, -0.098), (0.086, -0.108), (0.079, -0.127), (0.070, -0.160), (0.050, -0.250)]
BACK = [(0.040, 0.118), (0.075, 0.095), (0.097, 0.060), (0.106, 0.025), (0.104, -0.005),
        (0.097, -0.030), (0.088, -0.055), (0.080, -0.080), (0.070, -0.120), (0.060, -0.260)]
SIDE = [(0.056, 0.113), (0.074, 0.088), (0.078, 0.050), (0.0775, 0.020), (0.076, 0.000),
        (0.072, -0.025), (0.065, -0.050), (0.060, -0.070), (0.057, -0.090), (0.055, -0.120),
        (0.054, -0.260)]
TOP = 0.1275
# superellipse exponent of the front half by elevation (flatter forehead, rounder lower face)
FRONT_EXP = [(-90, 2.0), (-60, 2.0), (-45, 2.3), (-25, 2.5), (0, 2.5), (20, 2.4), (60, 2.1), (90, 2.0)]
BACK_EXP = 2.1
# Under the jaw and the skull: a floor at this height (by |azimuth|, degrees) meets the neck, an
# elliptic column about the origin; the face is cut by it, which makes the jaw line.
FLOOR = ([0, 20, 45, 70, 85, 100, 120, 150, 180],
         [-0.114, -0.111, -0.105, -0.098, -0.094, -0.088, -0.078, -0.072, -0.074])
NECK_HALF = (0.057, 0.053)
NECK_CENTER_Y = 0.010
JAW_SMOOTH = 0.005


def _profile(points):
    pts = np.array(points, float)
    beta = np.arctan2(pts[:, 1], pts[:, 0])
    r = np.hypot(pts[:, 0], pts[:, 1])
    beta = np.append(beta, np.pi / 2)
    r = np.append(r, TOP)
    order = np.argsort(beta)
    return beta[order], r[order]


_FRONT, _BACK, _SIDE = _profile(FRONT), _profile(BACK), _profile(SIDE)
_FEXP = (np.array([p[0] for p in FRONT_EXP]) * RAD, np.array([p[1] for p in FRONT_EXP]))


def directions(alpha, beta):
    cb = np.cos(beta)
    return np.stack([np.sin(alpha) * cb, -np.cos(alpha) * cb, np.sin(beta)], axis=-1)


def neck_radius(alpha):
    """Horizontal distance from the origin to the neck's surface at azimuth alpha (the neck's
    axis is a little behind the origin)."""
    ux, uy = np.sin(alpha), -np.cos(alpha)
    ax, ay, cy = NECK_HALF[0], NECK_HALF[1], NECK_CENTER_Y
    qa = (ux / ax) ** 2 + (uy / ay) ** 2
    qb = -2 * uy * cy / ay ** 2
    qc = (cy / ay) ** 2 - 1
    return (-qb + np.sqrt(qb * qb - 4 * qa * qc)) / (2 * qa)


def _smin(a, b, k):
    h = np.clip(0.5 + 0.5 * (b - a) / k, 0, 1)
    return b + (a - b) * h - k * h * (1 - h)


def base_radius(alpha, beta):
    f = pchip(*_FRONT, beta)
    b = pchip(*_BACK, beta)
    w = pchip(*_SIDE, beta)
    ca, sa = np.cos(alpha), np.abs(np.sin(alpha))
    front = ca >= 0
    depth = np.where(front, f, b)
    p = np.where(front, pchip(*_FEXP, beta), BACK_EXP)
    p = 2 + (p - 2) * (1 - smoothstep(60 * RAD, 88 * RAD, beta))  # round about the crown
    head = ((np.abs(ca) / depth) ** p + (sa / w) ** p) ** (-1.0 / p)
    # below the floor only the neck remains: the ray leaves through the floor or the neck's side
    sb = np.minimum(np.sin(beta), -1e-6)
    floor = pchip(FLOOR[0], FLOOR[1], np.abs(alpha) / RAD) / sb
    floor = np.where(beta < 0, floor, 10.0)
    neck = neck_radius(alpha) / np.maximum(np.cos(beta), 1e-6)
    return _smin(head, np.maximum(floor, neck), JAW_SMOOTH)


NASION_DEG, TIP_DEG = 3.0, -16.5  # nose landmarks in the profile's degrees
NOSE_SCALE = 0.9  # the profile is drawn 10% long
CUPID_ALPHA = 4.0 * RAD  # the peaks of the cupid's bow (8.9, 8.10)
CHIN_BETA = -48.5 * RAD  # chin boss (2.10)
# The bottom of the chin (2.1): where the midline profile, turning under the chin, faces halfway
# between forward and down (MediaPipe's canonical face: 44 degrees below the horizontal; ICT's
# landmark: 53). Looked for between the chin boss and the neck.
MENTON_FACING = 45 * RAD
_MENTON_SEARCH = (-50 * RAD, -70 * RAD, 801)


def menton_beta(P):
    """Elevation (radians) of the bottom of the chin on the midline (see MENTON_FACING)."""
    b = np.linspace(*_MENTON_SEARCH)
    zero = np.zeros_like(b)
    p = face_points(zero, b, zero, P)  # on the midline, shape_warp (which scales x) does nothing
    t = np.gradient(p, axis=0)  # downward along the profile
    facing = np.arctan2(t[:, 1], -t[:, 2])  # the outward normal (0, t_z, -t_y), below horizontal
    k = int(np.argmax(facing >= MENTON_FACING))
    if k == 0 or facing[k] < MENTON_FACING:
        raise ValueError("the sample head's profile does not turn under the chin in the search")
    f0, f1 = facing[k - 1], facing[k]
    return float(b[k - 1] + (b[k] - b[k - 1]) * (MENTON_FACING - f0) / (f1 - f0))


def nose_beta(deg, P):
    """Elevation (radians) of a nose landmark given in degrees for the default nose length."""
    return (NASION_DEG + (deg - NASION_DEG) * NOSE_SCALE * P.nose_length) * RAD


def nose(a, b, P):
    """Nose ridge, tip, alae and nostril pockets (radial metres)."""
    L = P.nose_length
    d = b / RAD  # degrees below the eyes are negative
    tip = TIP_DEG
    # stretch the nose about the nasion by its length
    dn = NASION_DEG + (d - NASION_DEG) / (NOSE_SCALE * L)
    prof_b = [-29, -27.5, -25.5, -23.5, -21, -18.5, -16.5, -15, -12, -8, -3, 1, 4]
    prof_r = [0, 0.0012, 0.0055, 0.0105, 0.0175, 0.025, 0.028, 0.0265, 0.0195, 0.0135, 0.0085, 0.0045, 0]
    height = pchip(prof_b, prof_r, dn) * (0.85 + 0.15 * L)
    height = np.where((dn < -29) | (dn > 4), 0.0, height)
    half = pchip([-27, -22, -16, -10, -3, 4], [8, 7.5, 5.6, 4.0, 3.3, 4.0], dn) * RAD
    ridge = height * np.exp(-np.abs(a / half) ** 2.4)
    ala = 0.0085 * bump(np.abs(a) - 8.3 * RAD, b - nose_beta(tip - 4.8, P), 3.4 * RAD, 3.6 * RAD)
    nostril = -0.0065 * bump(np.abs(a) - 3.9 * RAD, b - nose_beta(tip - 5.4, P), 1.6 * RAD, 1.3 * RAD)
    return ridge + ala + nostril


def lips(a, b, P):
    """Vermilion of both lips, the mouth corners' dimples (radial metres)."""
    amc = mouth_corner_alpha(P)
    x = np.clip(np.abs(a) / amc, 0, 1)
    inside = np.sqrt(np.clip(1 - x * x, 0, 1))
    t = P.lip_thickness
    hu, hl = lip_heights(a, P)
    db = b - P.mouth_beta
    fu = np.clip(db / np.maximum(hu, 1e-9), 0, 1)
    fl = np.clip(-db / np.maximum(hl, 1e-9), 0, 1)
    up = np.where((db > 0) & (fu < 1), np.sin(np.pi * fu ** 0.8), 0.0) * 0.0040
    lo = np.where((db < 0) & (fl < 1), np.sin(np.pi * fl ** 0.9), 0.0) * 0.0046
    body = (up + lo) * t * inside ** 0.7
    dimple = -0.0022 * bump(np.abs(a) - amc, db, 3.0 * RAD, 3.5 * RAD)
    return body + dimple


def lip_heights(a, P):
    """Angular heights of the upper and lower vermilion above/below the slit (cupid's bow: the
    upper border peaks beside the midline)."""
    amc = mouth_corner_alpha(P)
    x = np.clip(np.abs(a) / amc, 0, 1)
    inside = np.sqrt(np.clip(1 - x * x, 0, 1))
    t = P.lip_thickness
    hu = (4.2 + 0.7 * np.exp(-((np.abs(a) - CUPID_ALPHA) / (4.0 * RAD)) ** 2)) * RAD * t * inside ** 1.1
    hl = 5.2 * RAD * t * inside ** 0.9
    return hu, hl


def mouth_corner_alpha(P):
    return np.arctan2(P.mouth_half_width, 0.086)


def slit_fields(a, b, side, P):
    """Roll of the lips into the slit and the opening: (depth, vertical) offsets. side is +1 for
    the upper lip's copy of the slit row, -1 for the lower's; elsewhere the sign of beta - mouth."""
    amc = mouth_corner_alpha(P)
    m = np.sqrt(np.clip(1 - (a / amc) ** 2, 0, 1))
    db = b - P.mouth_beta
    sgn = np.where(side != 0, side, np.sign(db))
    roll = -0.0042 * P.lip_thickness * m * np.exp(-(db / (1.6 * RAD)) ** 2)
    lift = sgn * 0.5 * P.mouth_gap * m * np.exp(-(db / (2.6 * RAD)) ** 2)
    return roll, lift


def features(a, b, P):
    """Forehead, brows, sockets, cheekbones, cheeks, chin, temples and ears (radial metres)."""
    aa = np.abs(a)
    ex = eye_alpha(P)
    r = 0.0
    r = r + 0.0035 * bump(aa - ex, b - 9 * RAD, 13 * RAD, 4.5 * RAD)  # brow ridges
    r = r + 0.0020 * bump(a, b - 8 * RAD, 6 * RAD, 4 * RAD)  # glabella
    r = r - 0.0085 * bump(aa - ex, b - 0.5 * RAD, 10 * RAD, 7 * RAD)  # eye sockets
    r = r + 0.0035 * bump(aa - 42 * RAD, b + 11 * RAD, 12 * RAD, 7 * RAD)  # cheekbones
    r = r + 0.0042 * bump(aa - 37 * RAD, b + 22 * RAD, 14 * RAD, 12 * RAD)  # cheeks
    r = r + 0.0030 * bump(a, b + 33 * RAD, 24 * RAD, 9 * RAD)  # the teeth's arch under the lips
    r = r + 0.0045 * bump(a, b - CHIN_BETA, 10 * RAD, 5 * RAD)  # chin boss
    r = r - 0.0030 * bump(a, b + 44 * RAD, 13 * RAD, 2.5 * RAD)  # fold under the lower lip
    r = r - 0.0020 * bump(aa - 62 * RAD, b - 14 * RAD, 12 * RAD, 10 * RAD)  # temples
    r = r + ear(a, b)
    return r


EAR_ALPHA, EAR_BETA = 95 * RAD, -12 * RAD
EAR_HALF = (10.5 * RAD, 20 * RAD)


def ear(a, b):
    u = np.abs(a) - EAR_ALPHA
    v = b - EAR_BETA
    su = EAR_HALF[0] * (1 - 0.25 * smoothstep(0, -EAR_HALF[1], v))  # narrower lobe
    flap = 0.017 * bump(u, v, su, EAR_HALF[1], 4.0)
    concha = -0.009 * bump(u + 2 * RAD, v + 2 * RAD, 4.5 * RAD, 7 * RAD, 2.5)
    return flap + concha


def eye_alpha(P):
    return np.arctan2(P.eye_center_x, -P.eye_y)


def face_points(alpha, beta, side, P):
    """Skin positions before eyelids (and before the shape warp)."""
    r = base_radius(alpha, beta)
    r = r + nose(alpha, beta, P) + lips(alpha, beta, P) + features(alpha, beta, P)
    roll, lift = slit_fields(alpha, beta, side, P)
    pts = directions(alpha, beta) * r[..., None]
    # the roll goes straight back (not along the ray, which would also lift it) so the rows near
    # the slit stay in order from top to bottom
    pts[..., 1] -= roll
    pts[..., 2] += lift
    return pts


def shape_warp(pts, P):
    """Face and jaw width: scale x on the face's front, and more so low on the jaw."""
    y, z = pts[..., 1], pts[..., 2]
    wf = smoothstep(0.01, -0.06, y)
    wj = wf * smoothstep(-0.03, -0.09, z)
    out = pts.copy()
    out[..., 0] *= 1 + (P.face_width - 1) * wf + (P.jaw_width - 1) * wj
    return out
