"""The fitting template: the sample head, which knows every feature point exactly, with the part
of its skin the fit may match against the target (what can be seen from outside: not the
mouth cavity, not the eye sockets, not the bottom of the neck). numpy only; built once."""

from functools import lru_cache

import numpy as np

from ..samplehead import generate
from ..samplehead.regions import EYELIDS, LIPS
from . import mesh

# Skin vertices of the template: dense enough for lips and lids, light enough to fit in ~1 s.
TEMPLATE_VERTICES = 6000
# Visibility splats: cell and depth tolerance as fractions of the head's height.
_VIEW_CELL = 0.012
_VIEW_DEPTH = 0.02
_VIEWS = ((0, -1, 0), (1, 0, 0), (-1, 0, 0), (0, 0, 1), (0, 1, 0))
# The neck below the chin that still takes part, as a fraction of the head's height.
_NECK_KEPT = 0.15
# A point's exact spot is looked for on the triangles around this many nearest vertices.
_SPOT_VERTICES = 8


class Template:
    def __init__(self, head):
        self.vertices = np.asarray(head.skin_vertices, dtype=np.float64)
        self.polygons = [list(map(int, p)) for p in head.skin_polygons]
        self.points = head.feature_points  # fdp -> {"object", "vertex", "co"} (Blender axes)
        self.regions = np.asarray(head.regions, dtype=np.int32)
        self.height = float(np.ptp(self.vertices[:, 2]))
        chin = self.vertices[self.points["2.1"]["vertex"]][2]
        self.data_mask = _seen_from_outside(self.vertices, self.height) & (
            self.vertices[:, 2] > chin - _NECK_KEPT * self.height)
        self.exact_points = {k: np.asarray(co, dtype=np.float64) for k, co in head.exact_points.items()
                             if self.vertex(k) >= 0}
        touching = [[] for _ in range(len(self.vertices))]
        for p in self.polygons:
            for v in p:
                touching[v].append(p)
        self.spots = {k: _on_surface(self.vertices, touching, co)
                      for k, co in self.exact_points.items()}
        rim = np.unique(np.concatenate(mesh.boundary_loops(self.polygons)))
        # the openings' rims: they match the target's rims where it has the same opening
        self.rims = {"mouth": rim[self.regions[rim] == LIPS], "eyes": rim[self.regions[rim] == EYELIDS]}

    def vertex(self, fdp):
        p = self.points[fdp]
        return int(p["vertex"]) if p.get("object", "skin") == "skin" and p["vertex"] >= 0 else -1

    def reading(self, fdp):
        """(vertex ids, weights) whose blend of (fitted) template vertices is the point: its
        exact spot on the surface where the sample head knows one, else its vertex."""
        return self.spots.get(fdp, ((self.vertex(fdp),), (1.0,)))


def _on_surface(V, touching, co):
    """The template triangle nearest to `co` and co's barycentric weights in it; touching: the
    polygons at each vertex."""
    co = np.asarray(co, dtype=np.float64)
    near = np.argsort(np.linalg.norm(V - co, axis=1))[:_SPOT_VERTICES]
    best = (np.inf, None, None)
    for p in {tuple(p) for v in near for p in touching[v]}:
        for k in range(1, len(p) - 1):  # a fan of triangles
            tri = (p[0], p[k], p[k + 1])
            w = _closest_weights(V[list(tri)], co)
            d = float(np.linalg.norm(w @ V[list(tri)] - co))
            if d < best[0]:
                best = (d, tri, w)
    return best[1], tuple(float(x) for x in best[2])


def _closest_weights(T, q):
    """Barycentric weights of the point of triangle T nearest to q (clamped onto the triangle)."""
    a, b, c = T
    ab, ac = b - a, c - a
    G = np.array([[ab @ ab, ab @ ac], [ab @ ac, ac @ ac]])
    st = np.linalg.lstsq(G, np.array([ab @ (q - a), ac @ (q - a)]), rcond=None)[0]
    if st.min() >= 0 and st.sum() <= 1:
        return np.array([1 - st.sum(), st[0], st[1]])
    best = None
    for i, j in ((0, 1), (1, 2), (2, 0)):  # outside: the nearest point on an edge
        e = T[j] - T[i]
        t = float(np.clip((q - T[i]) @ e / max(e @ e, 1e-30), 0.0, 1.0))
        w = np.zeros(3)
        w[i], w[j] = 1 - t, t
        d = np.linalg.norm(w @ T - q)
        if best is None or d < best[0]:
            best = (d, w)
    return best[1]


def _seen_from_outside(V, height):
    """Vertices in front along one of the views, by splatting them into a depth grid."""
    seen = np.zeros(len(V), dtype=bool)
    cell, tol = _VIEW_CELL * height, _VIEW_DEPTH * height
    for d in _VIEWS:
        d = np.asarray(d, dtype=np.float64)
        a = np.cross(d, (0, 0, 1) if abs(d[2]) < 0.9 else (1, 0, 0))
        a /= np.linalg.norm(a)
        b = np.cross(d, a)
        depth = V @ d
        ij = np.floor(np.stack([V @ a, V @ b], 1) / cell).astype(np.int64)
        ij -= ij.min(0)
        key = ij[:, 0] * (ij[:, 1].max() + 1) + ij[:, 1]
        front = np.full(key.max() + 1, np.inf)
        np.minimum.at(front, key, depth)
        seen |= depth <= front[key] + tol
    return seen


@lru_cache(maxsize=1)
def template():
    return Template(generate(vertices=TEMPLATE_VERTICES))
