"""generate(): the skin grid, the openings, the mouth cavity and the parts, assembled."""

from dataclasses import dataclass, field, replace

import numpy as np

from . import grid, materials, mouth, parts
from .eyes import apply_lids, eye_holes, round_rings
from .params import RAD, proportions
from .surface import (CHIN_BETA, CUPID_ALPHA, MENTON_BETA, TIP_DEG, face_points, lip_heights, mouth_corner_alpha,
                      neck_radius, nose_beta, shape_warp)

REGION_NAMES = ["other", "lips", "cheeks", "forehead", "brows", "eyelids", "nose", "jaw", "chin", "neck"]
BETA_SWITCH = -70 * RAD  # below this elevation the neck is lofted straight down
NECK_BOTTOM = -0.19
MIN_VERTICES, MAX_VERTICES = 500, 2_000_000


@dataclass
class Head:
    skin_vertices: np.ndarray
    skin_polygons: list
    parts: dict
    part_info: dict
    feature_points: dict
    regions: np.ndarray
    region_names: list = field(default_factory=lambda: list(REGION_NAMES))
    shape: dict = field(default_factory=dict)
    face_materials: dict = field(default_factory=dict)  # object name -> material name per polygon


@dataclass
class Layout:
    """Where everything is in the skin grid (used by the feature points and regions)."""
    alphas: np.ndarray  # (C,) column azimuths, -pi first
    betas: np.ndarray  # (Rh,) elevations of the head rows (row 0 is the pole)
    n_neck: int
    ids: np.ndarray  # (Rh + n_neck, C) vertex ids; the pole row is all the pole's id; -1 = removed
    mouth_row: int
    slit_cols: np.ndarray  # columns strictly between the corners
    corner_cols: tuple  # (right corner -X, left corner +X)
    lower_ids: np.ndarray  # lower-lip copies of the slit row, per slit column
    roof_ids: np.ndarray  # free roof edge, per slit column
    cavity_ids: np.ndarray  # (K, M) rings, then the cap centre id
    cavity_cap: int
    holes: list
    vert_alpha: np.ndarray  # per skin vertex (nan off the head grid)
    vert_beta: np.ndarray
    vert_kind: np.ndarray  # 0 head grid, 1 neck, 2 slit lower copy, 3 cavity roof side, 4 cavity floor side


def _alpha_breaks(P, holes):
    """Grid columns that must exist: the back seam, midline, mouth corners and the lips'
    midpoints, the cupid's bow, the eye holes' edges and middles."""
    amc = mouth_corner_alpha(P)
    b = [-np.pi, 0.0, amc, -amc, amc / 2, -amc / 2, CUPID_ALPHA, -CUPID_ALPHA, np.pi]
    for h in holes:
        a0, a1 = h.alpha_range
        b += [a0, a1, h.side * h.alpha]
    return np.unique(np.round(b, 12))


def _beta_breaks(P, holes):
    """Grid rows that must exist: the eye holes, the mouth slit, and the rows of the midline's
    feature points (brows, nose tip and base, lip borders, chin, bottom of the chin)."""
    h = holes[0]
    hu, hl = lip_heights(np.array(0.0), P)
    b = [BETA_SWITCH, P.mouth_beta, h.beta, h.beta - h.half_beta, h.beta + h.half_beta, np.pi / 2,
         nose_beta(TIP_DEG, P), nose_beta(-27.5, P), P.mouth_beta + float(hu), P.mouth_beta - float(hl),
         CHIN_BETA, MENTON_BETA, 10.3 * RAD, 47.0 * RAD]
    return np.unique(np.round(b, 12))


def _metrics(P):
    fa = np.linspace(-np.pi, np.pi, 1441)
    rows = np.array([25, 0, -20, -35.5, -50]) * RAD
    A, B = np.meshgrid(fa, rows)
    la = grid.arc_length(shape_warp(face_points(A, B, np.zeros_like(A), P), P))
    fb = np.linspace(BETA_SWITCH, np.pi / 2, 1201)
    cols = np.array([0, 0, 20, -20, 45, -45, 90, -90, 135, -135, 180]) * RAD
    B2, A2 = np.meshgrid(fb, cols)
    lb = grid.arc_length(shape_warp(face_points(A2, B2, np.zeros_like(A2), P), P))
    return fa, la, fb, lb


def _estimate(spacing, ab, bb, fa, la, fb, lb, holes):
    na = grid.axis_count(ab, fa, la, spacing) - 1
    nb = grid.axis_count(bb, fb, lb, spacing) - 1  # ring rows below the pole
    n_neck = max(2, int(round(0.055 / spacing)))
    removed = 0
    for h in holes:  # interior of a hole, roughly
        fr = (h.half_alpha * 2 * 0.09) * (h.half_beta * 2 * 0.09) / spacing ** 2
        removed += max(1, int(fr))
    slit = max(1, int(round(0.05 / spacing)))
    cav = len(mouth.ring_taus(spacing)) * 2 * (slit + 1) + slit
    return 1 + na * (nb + n_neck) - removed + slit + cav


def _choose_spacing(n, *args):
    lo, hi = 1e-4, 0.05
    for _ in range(40):
        mid = np.sqrt(lo * hi)
        if _estimate(mid, *args) > n:
            lo = mid
        else:
            hi = mid
    return np.sqrt(lo * hi)


def generate(vertices=20000, shape=None):
    """A procedural head whose skin has about `vertices` vertices (see the package docstring)."""
    if isinstance(vertices, bool) or not isinstance(vertices, (int, np.integer)):
        raise ValueError(f"vertices must be an integer, got {vertices!r}")
    if not (MIN_VERTICES <= vertices <= MAX_VERTICES):
        raise ValueError(f"vertices={vertices} is outside {MIN_VERTICES}..{MAX_VERTICES}")
    P = proportions(shape)
    holes = eye_holes(P)
    ab, bb = _alpha_breaks(P, holes), _beta_breaks(P, holes)
    fa, la, fb, lb = _metrics(P)
    spacing = _choose_spacing(int(vertices), ab, bb, fa, la, fb, lb, holes)
    alphas, a_idx = grid.axis_samples(ab, fa, la, spacing)
    alphas = alphas[:-1]  # pi is -pi
    betas, _ = grid.axis_samples(bb, fb, lb, spacing)
    betas = betas[::-1]  # row 0 is the pole
    n_neck = max(2, int(round(0.055 / spacing)))
    lay = _layout(P, holes, alphas, betas, n_neck, spacing)
    # a coarse lid's straight edges cut chords into the eyeball: lift the lids by the sagitta
    R = P.eye_radius
    P = replace(P, lid_gap=min(0.004, P.lid_gap + 1.3 * spacing ** 2 / (8 * R)))
    verts = _positions(P, lay)
    polys = _faces(lay)
    from .features import feature_points
    from .regions import hair_vertices, skin_regions, vermilion

    part_v, part_p, info, anchors = _parts(P, verts, lay, vertices)
    fps = feature_points(P, lay, verts, part_v, anchors)
    regions = skin_regions(P, lay, verts)
    cavity = np.zeros(len(verts), bool)
    cavity[lay.cavity_ids[1:].ravel()] = True
    cavity[lay.cavity_cap] = True
    hair = hair_vertices(lay, regions)
    red = vermilion(P, lay)
    red[lay.lower_ids] = red[lay.roof_ids] = True
    red[lay.cavity_ids[0]] = True
    mats = {"skin": materials.skin_materials(polys, regions, cavity, hair, red)}
    for k in part_v:
        mats[k] = materials.part_materials(k, part_p[k], info[k])
    return Head(verts, polys, {k: (part_v[k], part_p[k]) for k in part_v}, info, fps, regions,
                shape=dict(shape or {}), face_materials=mats)


def _layout(P, holes, alphas, betas, n_neck, spacing):
    C = len(alphas)
    Rh = len(betas)
    R = Rh + n_neck
    keep = np.ones((R, C), bool)
    for h in holes:
        a0, a1 = h.alpha_range
        b0, b1 = h.beta_range
        ia = (alphas > a0 + 1e-12) & (alphas < a1 - 1e-12)
        ib = np.zeros(R, bool)
        ib[:Rh] = (betas > b0 + 1e-12) & (betas < b1 - 1e-12)
        keep[np.ix_(ib, ia)] = False
    keep[0, :] = False
    ids = -np.ones((R, C), np.int64)
    n = 1 + int(keep.sum())
    ids[keep] = np.arange(1, n)
    ids[0, :] = 0
    mrow = int(np.argmin(np.abs(betas - P.mouth_beta)))
    amc = mouth_corner_alpha(P)
    jl = int(np.argmin(np.abs(alphas - amc)))
    jr = int(np.argmin(np.abs(alphas + amc)))
    slit_cols = np.arange(jr + 1, jl)
    m = len(slit_cols)
    lower = np.arange(n, n + m)
    n += m
    roof = np.arange(n, n + m)
    n += m
    taus = mouth.ring_taus(spacing)
    M = 2 * (m + 1)
    cav = np.arange(n, n + len(taus) * M).reshape(len(taus), M)
    n += len(taus) * M
    cap = n
    n += 1
    va = np.full(n, np.nan)
    vb = np.full(n, np.nan)
    kind = np.zeros(n, np.int64)
    rr, cc = np.nonzero(keep)
    head_rows = rr < Rh
    va[ids[rr, cc]] = alphas[cc]
    vb[ids[rr[head_rows], cc[head_rows]]] = betas[rr[head_rows]]
    kind[ids[rr[~head_rows], cc[~head_rows]]] = 1
    va[0], vb[0] = 0.0, np.pi / 2
    va[lower], vb[lower] = alphas[slit_cols], P.mouth_beta
    kind[lower] = 2
    va[roof], vb[roof] = alphas[slit_cols], P.mouth_beta
    kind[roof] = 3
    sign = _ring_sign(m)
    kind[cav] = np.where(sign > 0, 3, 4)[None, :]
    kind[cap] = 4
    return Layout(alphas, betas, n_neck, ids, mrow, slit_cols, (jr, jl), lower, roof, cav, cap,
                  holes, va, vb, kind)


def _ring_sign(m):
    """Ring order: right corner, floor (lower lip) left-going, left corner, roof right-going."""
    return np.concatenate([[0], -np.ones(m), [0], np.ones(m)])


def _ring0(lay):
    jr, jl = lay.corner_cols
    r = lay.mouth_row
    return np.concatenate([[lay.ids[r, jr]], lay.lower_ids, [lay.ids[r, jl]], lay.roof_ids[::-1]])


def _positions(P, lay):
    n = len(lay.vert_kind)
    verts = np.zeros((n, 3))
    grid_v = np.isfinite(lay.vert_beta) & (lay.vert_kind <= 2)
    a, b = lay.vert_alpha[grid_v], lay.vert_beta[grid_v]
    side = np.zeros(len(a))
    idx = np.nonzero(grid_v)[0]
    upper = np.zeros(n, bool)
    upper[lay.ids[lay.mouth_row, lay.slit_cols]] = True
    side[upper[idx]] = 1
    side[lay.vert_kind[idx] == 2] = -1
    a2, b2 = a.copy(), b.copy()
    for h in lay.holes:
        ra, rb, ring, _, _ = round_rings(h, a, b)
        near = ring < 3
        a2[near], b2[near] = ra[near], rb[near]
    pts = shape_warp(face_points(a2, b2, side, P), P)
    centers = [shape_warp(h.center[None], P)[0] for h in lay.holes]
    verts[idx] = apply_lids(pts, a, b, P, lay.holes, centers)
    # neck: loft the lowest head row straight down onto an elliptic cut
    Rh = len(lay.betas)
    top = verts[lay.ids[Rh - 1]]
    al = lay.alphas
    re = neck_radius(al) * 1.04  # the neck widens a little toward the shoulders
    bottom = np.stack([re * np.sin(al), -re * np.cos(al), np.full_like(al, NECK_BOTTOM)], -1)
    for k in range(1, lay.n_neck + 1):
        t = k / lay.n_neck
        e = 1 - (1 - t) ** 2
        p = top * (1 - e) + bottom * e
        p[:, 2] = top[:, 2] * (1 - t) + NECK_BOTTOM * t
        verts[lay.ids[Rh - 1 + k]] = p
    # the roof's free edge, then the cavity rings
    verts[lay.roof_ids] = mouth.roof_edge(verts[lay.ids[lay.mouth_row, lay.slit_cols]])
    ring0 = _ring0(lay)
    sign = _ring_sign(len(lay.slit_cols))
    half_w = abs(verts[ring0[0], 0] - verts[ring0[len(lay.slit_cols) + 1], 0]) / 2
    rings, centre = mouth.cavity_rings(verts[ring0], sign, _taus(lay), half_w)
    verts[lay.cavity_ids] = rings
    verts[lay.cavity_cap] = centre
    return verts


def _taus(lay):
    return mouth.taus(lay.cavity_ids.shape[0])


def _faces(lay):
    ids = lay.ids
    A = ids[:-1].copy()
    B = ids[1:]
    A[lay.mouth_row, lay.slit_cols] = lay.lower_ids
    A1, B1 = np.roll(A, -1, axis=1), np.roll(B, -1, axis=1)
    q = np.stack([A, B, B1, A1], axis=-1)[1:].reshape(-1, 4)
    q = q[(q >= 0).all(axis=1)]
    C = ids.shape[1]
    ring = ids[1]
    tris = np.stack([np.zeros(C, np.int64), ring, np.roll(ring, -1)], -1)
    # cavity: ring 0 is the slit loop, then the rings, then a fan to the cap
    rings = np.vstack([_ring0(lay)[None], lay.cavity_ids])
    R0, R1 = rings[:-1], rings[1:]
    cq = np.stack([R0, np.roll(R0, -1, axis=1), np.roll(R1, -1, axis=1), R1], -1).reshape(-1, 4)
    last = rings[-1]
    ct = np.stack([np.full(len(last), lay.cavity_cap), last, np.roll(last, -1)], -1)
    return tris.tolist() + q.tolist() + cq.tolist() + ct.tolist()


def _parts(P, skin, lay, n):
    q = int(np.sqrt(n))
    n_eye = int(np.clip(2 * round(q / 12), 16, 64))
    n_teeth = int(np.clip(2 * round(q / 10), 12, 80))
    n_tongue = int(np.clip(2 * round(q / 14), 12, 48))
    pv, pp, info, anchors = {}, {}, {}, {}
    for h, name in zip(lay.holes, ("eyeball_l", "eyeball_r")):
        c = shape_warp(h.center[None], P)[0]
        v, p, inf = parts.eyeball(c, P, n_eye)
        pv[name], pp[name], info[name] = v, p, inf
    r = lay.mouth_row
    zm = skin[[lay.ids[r, c] for c in lay.corner_cols], 2].mean()
    ym = skin[lay.lower_ids[len(lay.lower_ids) // 2], 1]
    roof = skin[lay.roof_ids[len(lay.roof_ids) // 2], 1]
    front = max(ym + 0.0085, roof + 0.003)  # behind both lips and the roof's free edge
    v, p, a = parts.teeth_row(n_teeth, front, 0.0235, 0.024, zm + 0.0085, zm - 0.0012, True)
    pv["teeth_upper"], pp["teeth_upper"] = shape_warp(v, P), p
    info["teeth_upper"] = {"midline_top": a["outer_top"], "midline_bottom": a["outer_bottom"]}
    anchors["9.8"], anchors["9.10"] = ("teeth_upper", a["outer_top"]), ("teeth_upper", a["outer_bottom"])
    v, p, a = parts.teeth_row(n_teeth, front + 0.0018, 0.0215, 0.022, zm - 0.0022, zm - 0.0125, False)
    pv["teeth_lower"], pp["teeth_lower"] = shape_warp(v, P), p
    info["teeth_lower"] = {"midline_top": a["outer_top"], "midline_bottom": a["outer_bottom"]}
    anchors["9.11"], anchors["9.9"] = ("teeth_lower", a["outer_top"]), ("teeth_lower", a["outer_bottom"])
    v, p, a = parts.tongue([0.0, front + 0.031, zm - 0.0105], (0.018, 0.021, 0.0068), n_tongue)
    pv["tongue"], pp["tongue"] = shape_warp(v, P), p
    info["tongue"] = {"tip": a["tip"], "body": a["body"], "left": a["left"], "right": a["right"]}
    for fp, key in (("6.1", "tip"), ("6.2", "body"), ("6.3", "left"), ("6.4", "right")):
        anchors[fp] = ("tongue", a[key])
    anchors["3.5"], anchors["3.6"] = ("eyeball_l", 0), ("eyeball_r", 0)
    return pv, pp, info, anchors
