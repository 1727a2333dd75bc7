"""Points that follow a surface: each is bound to its nearest skin triangle (barycentric position
plus its offset in the triangle's own frame), so lashes, shells and gums ride on the skin they sit
on. At the rest shape the bound points come back exactly."""

import numpy as np

from ..detect import mesh


class SurfaceBinding:
    def __init__(self, skin_vertices, skin_polygons, points):
        S = np.asarray(skin_vertices, dtype=np.float64)
        P = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        self.tris = mesh.triangulate(skin_polygons)[0]
        near = _nearest_vertices(S, P)
        self.tri, self.bary = _nearest_triangles(S, self.tris, P, near)
        self.vertex = near  # for points whose every nearby triangle has no area
        foot, frame = self._frames(S)
        self.offset = np.einsum("mij,mj->mi", frame, P - foot)

    def _frames(self, S):
        """(foot points (m,3), frames (m,3,3) rows t1, t2, n) of the bound triangles in shape S."""
        m = len(self.tri)
        frame = np.tile(np.eye(3), (m, 1, 1))
        foot = S[self.vertex].copy()
        ok = self.tri >= 0
        if ok.any():
            a, b, c = (S[self.tris[self.tri[ok], k]] for k in range(3))
            foot[ok] = np.einsum("mk,kmi->mi", self.bary[ok], np.stack([a, b, c]))
            t1 = _unit(b - a)
            n = _unit(np.cross(b - a, c - a))
            frame[ok] = np.stack([t1, np.cross(n, t1), n], axis=1)
        return foot, frame

    def apply(self, skin_positions):
        """The bound points (m,3) on the skin shape `skin_positions` (same vertices as at rest)."""
        foot, frame = self._frames(np.asarray(skin_positions, dtype=np.float64))
        return foot + np.einsum("mij,mi->mj", frame, self.offset)


def _nearest_vertices(S, P, chunk=512, margin=0.05):
    """Nearest skin vertex of each point: queries in spatially sorted chunks, each against the
    skin vertices in its box grown by `margin` of the skin's size; a point farther than that
    from every vertex there is searched against the whole skin."""
    out = np.empty(len(P), dtype=np.int64)
    pad = margin * float(np.ptp(S, axis=0).max()) if len(S) else 0.0
    order = np.lexsort(P.T[::-1]) if len(P) else np.zeros(0, dtype=np.int64)
    for s in range(0, len(P), chunk):
        q = order[s : s + chunk]
        lo, hi = P[q].min(0) - pad, P[q].max(0) + pad
        inside = np.flatnonzero(((S >= lo) & (S <= hi)).all(1))
        k, d = mesh.nearest(S[inside], P[q]) if len(inside) else (np.zeros(len(q), int), np.full(len(q), np.inf))
        far = d > pad
        out[q] = inside[k] if len(inside) else 0
        if far.any():
            out[q[far]] = mesh.nearest(S, P[q[far]])[0]
    return out


def _unit(v):
    n = np.linalg.norm(v, axis=1, keepdims=True)
    return v / np.where(n > 0, n, 1.0)


def _nearest_triangles(S, tris, P, near):
    """Per point, among the triangles around its nearest vertex: the closest one with an area
    (-1 if none) and the barycentric coordinates of the point's clamped projection on it."""
    order = np.argsort(tris.ravel(), kind="stable")
    owner = order // 3
    start = np.searchsorted(tris.ravel()[order], np.arange(len(S) + 1))
    counts = start[near + 1] - start[near]
    point = np.repeat(np.arange(len(P)), counts)
    first = np.repeat(start[near] - (np.cumsum(counts) - counts), counts)
    cand = owner[first + np.arange(len(point))]
    a, b, c = (S[tris[cand, k]] for k in range(3))
    bary, dist = _project(P[point], a, b, c)
    order = np.lexsort((dist, point))
    head = order[np.r_[True, point[order][1:] != point[order][:-1]]] if len(order) else order
    head = head[np.isfinite(dist[head])]
    best_tri = np.full(len(P), -1, dtype=np.int64)
    best_bary = np.zeros((len(P), 3))
    best_tri[point[head]], best_bary[point[head]] = cand[head], bary[head]
    return best_tri, best_bary


def _project(p, a, b, c):
    """Barycentric coordinates of p's projection on triangle abc, clamped into it, and the
    distance to that point (inf for triangles without area)."""
    e1, e2, d = b - a, c - a, p - a
    d11, d12, d22 = (e1 * e1).sum(1), (e1 * e2).sum(1), (e2 * e2).sum(1)
    det = d11 * d22 - d12 * d12
    ok = det > 1e-12 * np.maximum(d11 * d22, 1e-300)
    det = np.where(ok, det, 1.0)
    p1, p2 = (d * e1).sum(1), (d * e2).sum(1)
    v = (d22 * p1 - d12 * p2) / det
    w = (d11 * p2 - d12 * p1) / det
    bary = np.clip(np.column_stack([1 - v - w, v, w]), 0.0, None)
    bary /= np.maximum(bary.sum(1, keepdims=True), 1e-300)
    q = bary[:, :1] * a + bary[:, 1:2] * b + bary[:, 2:] * c
    return bary, np.where(ok, np.linalg.norm(p - q, axis=1), np.inf)
