"""The skin's topology on the (alpha, beta) grid: which vertices exist (eye holes removed, the
slit row doubled for the lower lip), the mouth cavity's rings, and the faces."""

from dataclasses import dataclass

import numpy as np

from . import mouth
from .surface import mouth_corner_alpha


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


def build_layout(P, holes, alphas, betas, n_neck, spacing):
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
    sign = ring_sign(m)
    kind[cav] = np.where(sign > 0, 3, 4)[None, :]
    kind[cap] = 4
    return Layout(alphas, betas, n_neck, ids, mrow, slit_cols, (jr, jl), lower, roof, cav, cap,
                  holes, va, vb, kind)


def ring_sign(m):
    """Ring order: right corner, floor (lower lip) left-going, left corner, roof right-going."""
    return np.concatenate([[0], -np.ones(m), [0], np.ones(m)])


def ring0(lay):
    jr, jl = lay.corner_cols
    r = lay.mouth_row
    return np.concatenate([[lay.ids[r, jr]], lay.lower_ids, [lay.ids[r, jl]], lay.roof_ids[::-1]])


def ring_taus(lay):
    return mouth.taus(lay.cavity_ids.shape[0])


def faces(lay):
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
    rings = np.vstack([ring0(lay)[None], lay.cavity_ids])
    R0, R1 = rings[:-1], rings[1:]
    cq = np.stack([R0, np.roll(R0, -1, axis=1), np.roll(R1, -1, axis=1), R1], -1).reshape(-1, 4)
    last = rings[-1]
    ct = np.stack([np.full(len(last), lay.cavity_cap), last, np.roll(last, -1)], -1)
    return tris.tolist() + q.tolist() + cq.tolist() + ct.tolist()
