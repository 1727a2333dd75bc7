"""The region of every skin vertex (index into REGION_NAMES, the list of native/rig/regions.h),
decided from where the vertex sits in the (alpha, beta) grid; later rules win."""

import numpy as np

from .brows import brow_band
from .eyes import round_rings
from .params import RAD
from .surface import lip_heights, mouth_corner_alpha, nose, nose_beta

OTHER, LIPS, CHEEKS, FOREHEAD, BROWS, EYELIDS, NOSE, JAW, CHIN, NECK = range(10)
D = RAD


def lip_field(P, lay):
    """The red of the lips, between the slit and the lip borders, as a signed angular distance
    per skin vertex (radians, > 0 on the red; -pi off the head's grid)."""
    a = np.nan_to_num(lay.vert_alpha, nan=0.0)
    b = np.nan_to_num(lay.vert_beta, nan=-90 * D)
    hu, hl = lip_heights(a, P)
    db = b - P.mouth_beta
    d = np.minimum(np.minimum(hu + 0.2 * D - db, db + hl + 0.2 * D),
                   mouth_corner_alpha(P) * 1.02 - np.abs(a))
    return np.where(np.isfinite(lay.vert_beta), d, -np.pi)


def vermilion(P, lay):
    """The red of the lips (per skin vertex)."""
    return lip_field(P, lay) >= 0


def skin_regions(P, lay, verts):
    a = np.nan_to_num(lay.vert_alpha, nan=0.0)
    b = np.nan_to_num(lay.vert_beta, nan=-90 * D)
    aa = np.abs(a)
    reg = np.full(len(a), OTHER, np.int64)
    on_grid = np.isfinite(lay.vert_beta)
    ea = lay.holes[0].alpha
    reg[on_grid & (aa < 62 * D) & (b > 6 * D) & (b < 46 * D)] = FOREHEAD
    reg[on_grid & (aa > 8 * D) & (aa < 64 * D) & (b > -42 * D) & (b <= 6 * D)] = CHEEKS
    reg[on_grid & (aa >= 20 * D) & (aa < 100 * D) & (b <= -42 * D)] = JAW
    reg[on_grid & (aa < 20 * D) & (b <= -42 * D)] = CHIN
    reg[on_grid & (b < -64 * D)] = NECK
    reg[lay.vert_kind == 1] = NECK
    reg[on_grid & brow_band(a, b, ea)] = BROWS
    n = nose(a, b, P)
    reg[on_grid & (aa < 14 * D) & (b < nose_beta(6.0, P)) & (b > nose_beta(-29.0, P))
        & ((n > 0.0025) | (aa < 6 * D))] = NOSE
    for h in lay.holes:
        ring = round_rings(h, a, b)[2]
        reg[on_grid & (ring < 2.2)] = EYELIDS
    amc = mouth_corner_alpha(P)
    db = b - P.mouth_beta
    # the skin between the nose and the upper lip moves with the lips (orbicularis oris)
    reg[on_grid & (aa <= amc * 1.1) & (b < nose_beta(-27.0, P)) & (db > 0)] = LIPS
    reg[vermilion(P, lay)] = LIPS
    # inside the mouth: the lip edges and the cavity's first ring are lips, the rest follows the
    # jaw on the floor and the head on the roof
    reg[lay.vert_kind == 2] = LIPS
    reg[lay.roof_ids] = LIPS
    reg[lay.cavity_ids[0]] = LIPS
    cav = lay.cavity_ids[1:].ravel()
    reg[cav] = np.where(lay.vert_kind[cav] == 4, JAW, OTHER)
    reg[lay.cavity_cap] = OTHER
    return reg


def hair_field(lay):
    """Short hair over the skull down to the nape, not on the ears, as a signed angular distance
    from the hairline per skin vertex (radians, > 0 on the hair). Only used for the colour (the
    hair is painted on, not modelled)."""
    a = np.abs(np.nan_to_num(lay.vert_alpha, nan=0.0))
    b = np.nan_to_num(lay.vert_beta, nan=-90 * D)
    # a gently rounded hairline across the forehead, then down the sides and the back
    line = np.interp(a / D, [0, 12, 24, 40, 55, 75, 95, 115, 140, 180],
                     [45.5, 45.8, 45.0, 39.5, 32, 20, 14, 12, -22, -30]) * D
    ear = np.maximum(np.abs(a - 95 * D) - 16 * D, np.abs(b + 12 * D) - 24 * D)  # > 0 off the ear
    d = np.minimum(b - line, ear)
    return np.where(np.isfinite(lay.vert_beta) & (lay.vert_kind == 0), d, -np.pi)
