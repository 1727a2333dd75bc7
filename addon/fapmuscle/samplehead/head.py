"""generate(): the skin grid, the openings, the mouth cavity and the parts, assembled."""

from dataclasses import dataclass, field, replace

import numpy as np

from . import grid, materials, mouth, parts
from .eyes import eye_holes
from .layout import build_layout, faces, ring0, ring_sign, ring_taus
from .params import proportions
from .sampling import alpha_breaks, beta_breaks, choose_spacing, metrics, neck_rows
from .surface import neck_radius, shape_warp
from .skin_at import skin_at

REGION_NAMES = ["other", "lips", "cheeks", "forehead", "brows", "eyelids", "nose", "jaw", "chin", "neck"]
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
    vertex_colors: dict = field(default_factory=dict)  # object name -> (n, 3) materials.MASKS
    # fdp -> (x, y, z): where a skin point placed by nearness really lies, between grid vertices
    exact_points: dict = field(default_factory=dict)


def generate(vertices=20000, shape=None):
    """A procedural head whose skin has about `vertices` vertices (see the package docstring)."""
    if isinstance(vertices, bool) or not isinstance(vertices, (int, np.integer)):
        raise ValueError(f"vertices must be an integer, got {vertices!r}")
    if not (MIN_VERTICES <= vertices <= MAX_VERTICES):
        raise ValueError(f"vertices={vertices} is outside {MIN_VERTICES}..{MAX_VERTICES}")
    P = proportions(shape)
    holes = eye_holes(P)
    ab, bb = alpha_breaks(P, holes), beta_breaks(P, holes)
    fa, la, fb, lb = metrics(P)
    spacing = choose_spacing(int(vertices), ab, bb, fa, la, fb, lb, holes)
    alphas, a_idx = grid.axis_samples(ab, fa, la, spacing)
    alphas = alphas[:-1]  # pi is -pi
    betas, _ = grid.axis_samples(bb, fb, lb, spacing)
    betas = betas[::-1]  # row 0 is the pole
    n_neck = neck_rows(spacing)
    lay = build_layout(P, holes, alphas, betas, n_neck, spacing)
    # a coarse lid's straight edges cut chords into the eyeball: lift the lids by the sagitta
    R = P.eye_radius
    P = replace(P, lid_gap=min(0.004, P.lid_gap + 1.3 * spacing ** 2 / (8 * R)))
    verts = _positions(P, lay)
    polys = faces(lay)
    from .features import feature_points
    from .brows import brow_field
    from .regions import D, hair_field, lip_field, skin_regions

    part_v, part_p, info, anchors = _parts(P, verts, lay, vertices)
    fps, exact = feature_points(P, lay, verts, part_v, anchors)
    regions = skin_regions(P, lay, verts)
    cavity = np.zeros(len(verts), bool)
    cavity[lay.cavity_ids[1:].ravel()] = True
    cavity[lay.cavity_cap] = True
    lips = lip_field(P, lay)
    lips[lay.lower_ids] = lips[lay.roof_ids] = lips[lay.cavity_ids[0]] = materials.MASK_RANGE
    on_grid = np.isfinite(lay.vert_beta)
    brows = np.where(on_grid, brow_field(np.nan_to_num(lay.vert_alpha, nan=0.0),
                                         np.nan_to_num(lay.vert_beta, nan=-90 * D),
                                         lay.holes[0].alpha), -np.pi)
    mats = {"skin": materials.skin_materials(polys, cavity)}
    for k in part_v:
        mats[k] = materials.part_materials(k, part_p[k], info[k])
    colors = {"skin": materials.skin_colors(hair_field(lay), brows, lips)}
    return Head(verts, polys, {k: (part_v[k], part_p[k]) for k in part_v}, info, fps, regions,
                shape=dict(shape or {}), face_materials=mats, vertex_colors=colors,
                exact_points=exact)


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
    verts[idx] = skin_at(P, lay.holes, a, b, side)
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
    front = ring0(lay)
    sign = ring_sign(len(lay.slit_cols))
    half_w = abs(verts[front[0], 0] - verts[front[len(lay.slit_cols) + 1], 0]) / 2
    rings, centre = mouth.cavity_rings(verts[front], sign, ring_taus(lay), half_w)
    verts[lay.cavity_ids] = rings
    verts[lay.cavity_cap] = centre
    return verts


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
