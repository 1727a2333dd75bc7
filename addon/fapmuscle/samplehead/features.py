"""MPEG-4 feature points (FDP groups 2-11) of the sample head.

Points on the openings (lip corners and midpoints, eyelid middles and eye corners) are grid
breakpoints, so they are the same vertices of the same loops at every density; the others are
the grid vertex nearest to a fixed (alpha, beta). Odd numbers are the face's left (+X)."""

import numpy as np

from .brows import BROW_POINTS
from .params import RAD
from .skin_at import skin_at
from .surface import (CHIN_BETA, CUPID_ALPHA, EAR_ALPHA, EAR_BETA, EAR_HALF, lip_heights, menton_beta,
                      mouth_corner_alpha, nose_beta)

D = RAD  # degrees -> radians


def _nearest(lay, alpha, beta, exclude_rows=()):
    """Id of the head-grid vertex nearest to (alpha, beta), skipping removed ones."""
    rows = np.arange(1, len(lay.betas))
    ok = np.array([r not in exclude_rows for r in rows])
    rows = rows[ok]
    da = np.angle(np.exp(1j * (lay.alphas[None, :] - alpha))) * np.cos(lay.betas[rows])[:, None]
    db = lay.betas[rows][:, None] - beta
    d = da ** 2 + db ** 2
    d[lay.ids[rows] < 0] = np.inf
    r, c = np.unravel_index(np.argmin(d), d.shape)
    return int(lay.ids[rows[r], c])


def _col(lay, alpha):
    return int(np.argmin(np.abs(np.angle(np.exp(1j * (lay.alphas - alpha))))))


def _row(lay, beta):
    return int(np.argmin(np.abs(lay.betas - beta)))


def _hole_points(lay, h):
    """Upper and lower margin middles, lateral and medial corners of one eye hole."""
    a0, a1 = h.alpha_range
    b0, b1 = h.beta_range
    cm = _col(lay, h.side * h.alpha)
    top, bot, mid = lay.ids[_row(lay, b1), cm], lay.ids[_row(lay, b0), cm], _row(lay, h.beta)
    lateral = lay.ids[mid, _col(lay, a1 if h.side > 0 else a0)]
    medial = lay.ids[mid, _col(lay, a0 if h.side > 0 else a1)]
    # outer eyelid points: off the margin, on the lid itself
    rows = np.arange(len(lay.betas))
    up = rows[(lay.betas > b1 + 1e-9)]
    lo = rows[(lay.betas < b0 - 1e-9)]
    r_up = up[np.argmin(np.abs(lay.betas[up] - (h.beta + 2.2 * h.half_beta)))]
    r_lo = lo[np.argmin(np.abs(lay.betas[lo] - (h.beta - 2.0 * h.half_beta)))]
    return {"top": top, "bottom": bot, "lateral": lateral, "medial": medial,
            "outer_top": lay.ids[r_up, cm], "outer_bottom": lay.ids[r_lo, cm]}


def skin_points(P, lay, verts):
    """{fdp: grid vertex} and {fdp: (alpha, beta)}: the exact spot of each point placed by
    nearness, which a coarse grid only approximates."""
    fp, spots = {}, {}

    def at(fdp, alpha, beta, exclude_rows=()):
        spots[fdp] = (float(alpha), float(beta))
        fp[fdp] = _nearest(lay, alpha, beta, exclude_rows)
    amc = mouth_corner_alpha(P)
    r = lay.mouth_row
    cols = list(lay.slit_cols)
    jr, jl = lay.corner_cols

    def upper(alpha):
        return int(lay.ids[r, cols[int(np.argmin(np.abs(lay.alphas[cols] - alpha)))]])

    def lower(alpha):
        return int(lay.lower_ids[int(np.argmin(np.abs(lay.alphas[cols] - alpha)))])

    # group 2: inner lips on the slit, chin, jaw
    fp["2.2"], fp["2.3"] = upper(0.0), lower(0.0)
    fp["2.4"], fp["2.5"] = int(lay.ids[r, jl]), int(lay.ids[r, jr])
    fp["2.6"], fp["2.7"] = upper(amc / 2), upper(-amc / 2)
    fp["2.8"], fp["2.9"] = lower(amc / 2), lower(-amc / 2)
    col0 = _col(lay, 0.0)
    for fdp, beta in (("2.10", CHIN_BETA), ("2.1", menton_beta(P))):
        fp[fdp] = int(lay.ids[_row(lay, beta), col0])
        spots[fdp] = (0.0, beta)
    at("2.11", 9 * D, -53 * D)
    at("2.12", -9 * D, -53 * D)
    at("2.13", 84 * D, -60 * D)
    at("2.14", -84 * D, -60 * D)
    # group 3: eyelids and eye corners (3.5, 3.6 are on the eyeballs)
    left, right = (_hole_points(lay, h) for h in lay.holes)
    fp["3.1"], fp["3.2"], fp["3.3"], fp["3.4"] = left["top"], right["top"], left["bottom"], right["bottom"]
    fp["3.7"], fp["3.11"] = left["lateral"], left["medial"]  # left corner of the left eye is its outer one
    fp["3.8"], fp["3.12"] = right["medial"], right["lateral"]
    fp["3.9"], fp["3.10"] = left["outer_bottom"], right["outer_bottom"]
    fp["3.13"], fp["3.14"] = left["outer_top"], right["outer_top"]
    # group 4: eyebrows (inner end, top, outer end)
    ea = lay.holes[0].alpha
    for s, names in ((1, ("4.1", "4.3", "4.5")), (-1, ("4.2", "4.4", "4.6"))):
        for name, (da, b) in zip(names, BROW_POINTS):
            at(name, s * (ea + da * D), b * D)
    # group 5: cheeks, cheekbones
    # cheek centres lateral to the mouth corners, a little above them (as Candide-3 places them)
    at("5.1", 30 * D, -31 * D)
    at("5.2", -30 * D, -31 * D)
    at("5.3", 42 * D, -11 * D)
    at("5.4", -42 * D, -11 * D)
    # group 8: outer lip contour
    def border_up(alpha):
        return P.mouth_beta + float(lip_heights(np.array(alpha), P)[0])

    def border_lo(alpha):
        return P.mouth_beta - float(lip_heights(np.array(alpha), P)[1])

    ex = (r,)
    at("8.1", 0.0, border_up(0.0), ex)
    at("8.2", 0.0, border_lo(0.0), ex)
    fp["8.3"], fp["8.4"] = fp["2.4"], fp["2.5"]
    at("8.5", amc / 2, border_up(amc / 2), ex)
    at("8.6", -amc / 2, border_up(-amc / 2), ex)
    at("8.7", amc / 2, border_lo(amc / 2), ex)
    at("8.8", -amc / 2, border_lo(-amc / 2), ex)
    cb = border_up(CUPID_ALPHA)
    at("8.9", -CUPID_ALPHA, cb, ex)
    at("8.10", CUPID_ALPHA, cb, ex)
    # group 9: nose (the tip is the most forward skin point; 9.15 the base between the nostrils)
    fp["9.3"] = int(np.argmin(np.where(np.isfinite(lay.vert_beta), verts[:, 1], np.inf)))
    at("9.1", 10 * D, nose_beta(-21.0, P))
    at("9.2", -10 * D, nose_beta(-21.0, P))
    at("9.5", 6 * D, nose_beta(-25.0, P))
    at("9.4", -6 * D, nose_beta(-25.0, P))
    at("9.7", 3.5 * D, nose_beta(-1.5, P))
    at("9.6", -3.5 * D, nose_beta(-1.5, P))
    at("9.12", 0.0, nose_beta(-8.0, P))
    at("9.13", 4.5 * D, nose_beta(-8.0, P))
    at("9.14", -4.5 * D, nose_beta(-8.0, P))
    at("9.15", 0.0, nose_beta(-27.5, P))
    # group 10: ears
    ua, ub = EAR_HALF
    for s, ids in ((1, ("10.1", "10.3", "10.5", "10.7", "10.9")), (-1, ("10.2", "10.4", "10.6", "10.8", "10.10"))):
        at(ids[0], s * EAR_ALPHA, EAR_BETA + 0.85 * ub)
        at(ids[1], s * (EAR_ALPHA + 0.85 * ua), EAR_BETA + 2 * D)
        at(ids[2], s * (EAR_ALPHA - 1 * D), EAR_BETA - 0.85 * ub)
        at(ids[3], s * (EAR_ALPHA - 0.75 * ua), EAR_BETA - 0.6 * ub)
        at(ids[4], s * (EAR_ALPHA - 0.75 * ua), EAR_BETA + 0.6 * ub)
    # group 11: hairline, top and back of the skull
    at("11.1", 0.0, 47 * D)
    at("11.2", -38 * D, 41 * D)
    at("11.3", 38 * D, 41 * D)
    fp["11.4"] = 0
    at("11.6", np.pi, 10 * D)
    return fp, spots


def feature_points(P, lay, verts, part_verts, anchors):
    """FDP id -> {"object", "vertex", "co"} (off-surface points have vertex -1), and
    {fdp: (x, y, z)} the exact spots of the skin points placed by nearness."""
    out = {}
    fp, spots = skin_points(P, lay, verts)
    for k, v in fp.items():
        out[k] = {"object": "skin", "vertex": int(v), "co": [float(c) for c in verts[v]]}
    for k, (obj, v) in anchors.items():
        out[k] = {"object": obj, "vertex": int(v), "co": [float(c) for c in part_verts[obj][v]]}
    out["7.1"] = {"object": "skin", "vertex": -1, "co": [0.0, 0.012, -0.06]}
    top = verts[0]
    out["11.5"] = {"object": "skin", "vertex": -1, "co": [float(top[0]), float(top[1]), float(top[2] + 0.008)]}
    names = sorted(spots)
    at = skin_at(P, lay.holes, [spots[k][0] for k in names], [spots[k][1] for k in names], np.zeros(len(names)))
    exact = {k: [float(c) for c in co] for k, co in zip(names, at)}
    return dict(sorted(out.items(), key=lambda kv: tuple(int(x) for x in kv[0].split(".")))), exact
