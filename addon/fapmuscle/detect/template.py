"""The fitting template: the sample head, which knows every feature point exactly, with the part
of its skin the fit may match against the target (what can be seen from outside: not the
mouth cavity, not the eye sockets, not the bottom of the neck). numpy only; built once."""

from functools import lru_cache

import numpy as np

from ..samplehead import generate

# Skin vertices of the template: dense enough for lips and lids, light enough to fit in ~1 s.
TEMPLATE_VERTICES = 6000
# Visibility splats: cell and depth tolerance as fractions of the head's height.
_VIEW_CELL = 0.012
_VIEW_DEPTH = 0.02
_VIEWS = ((0, -1, 0), (1, 0, 0), (-1, 0, 0), (0, 0, 1), (0, 1, 0))
# The neck below the chin that still takes part, as a fraction of the head's height.
_NECK_KEPT = 0.15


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

    def vertex(self, fdp):
        p = self.points[fdp]
        return int(p["vertex"]) if p.get("object", "skin") == "skin" and p["vertex"] >= 0 else -1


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
