"""A face as pieces: the connected components of a mesh (its loose parts), or separate objects,
each with the geometry the classifier reads. Positions are in face axes (looking along -Y, +Z up)."""

import numpy as np

from ..detect import mesh


class Piece:
    """One connected piece. `source` names the object it belongs to, `index` (m,) numbers its
    vertices in that object; `vertices` (m,3) face axes, `polygons` numbered within the piece."""

    def __init__(self, source, index, vertices, polygons, cut=False, first=None):
        self.source = source
        self.cut = cut  # cut out of a loose part (split_off), not a loose part of its own
        self.index = np.asarray(index, dtype=np.int64)
        self.vertices = np.asarray(vertices, dtype=np.float64)
        self.polygons = polygons
        self._first = first
        self._shape = None

    def __len__(self):
        return len(self.index)

    @property
    def first(self):
        """The lowest vertex index in its object that names it across rebuilds: a loose part's
        lowest; a cut piece's lowest of those only it holds."""
        return int(self.index[0]) if self._first is None else self._first

    def split_off(self, mask):
        """(rest, cut) Pieces of one source: `cut` the polygons whose vertices all have `mask`
        set, `rest` the others, each with the vertices its polygons use. The ring of vertices
        where they meet is in both (whichever is written last decides it, so the surface stays
        closed); the rest keeps this piece's name (`first`). None when a side would be empty or
        the cut would hold no vertex of its own."""
        mask = np.asarray(mask, dtype=bool)
        cut_poly = np.array([bool(mask[np.asarray(q)].all()) for q in self.polygons])
        used = [np.zeros(len(self.index), dtype=bool) for _ in range(2)]
        for q, c in zip(self.polygons, cut_poly):
            used[int(c)][q] = True
        own = used[1] & ~used[0]
        if not own.any() or not used[0].any():
            return None
        names = (self.first, int(self.index[own][0]))
        return tuple(self._subset(used[c], [q for q, k in zip(self.polygons, cut_poly) if k == c],
                                  cut=bool(c), first=names[c]) for c in (0, 1))

    def _subset(self, keep, polygons, cut, first):
        remap = np.full(len(self.index), -1, dtype=np.int64)
        remap[keep] = np.arange(int(keep.sum()))
        return Piece(self.source, self.index[keep], self.vertices[keep],
                     [remap[np.asarray(q)].tolist() for q in polygons], cut=cut, first=first)

    @property
    def shape(self):
        if self._shape is None:
            self._shape = _shape(self.vertices, self.polygons)
        return self._shape


def split(source, vertices, polygons):
    """The loose parts of one object's mesh as Pieces, in the order of their lowest vertex."""
    V, polys = mesh.as_arrays(vertices, polygons)
    labels, count = mesh.components(len(V), polys)
    groups = [[] for _ in range(count)]
    for p in polys:
        groups[labels[p[0]]].append(p)
    out = []
    for c in range(count):
        index = np.flatnonzero(labels == c)
        remap = np.full(len(V), -1, dtype=np.int64)
        remap[index] = np.arange(len(index))
        out.append(Piece(source, index, V[index], [remap[np.asarray(p)].tolist() for p in groups[c]]))
    return out


def _shape(V, polys):
    """What the classifier reads: size, closure, centre, principal extents, roundness."""
    tri = mesh.triangulate(polys)[0]
    a, b, c = V[tri[:, 0]], V[tri[:, 1]], V[tri[:, 2]]
    areas = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
    area = float(areas.sum())
    centre = ((a + b + c) / 3 * areas[:, None]).sum(0) / area if area > 0 else V.mean(0)
    _, counts = mesh.undirected_edges(polys)
    X = V - centre
    axes = np.linalg.svd(X, full_matrices=False)[2] if len(V) >= 3 else np.eye(3)
    proj = X @ axes.T
    extents = np.sort(np.ptp(proj, axis=0))[::-1] if len(V) else np.zeros(3)
    r = np.linalg.norm(X, axis=1)
    rmean = float(r.mean()) if len(r) else 0.0
    return {
        "area": area,
        "closed": bool(len(counts)) and not (counts == 1).any(),
        "centre": centre,
        "lo": V.min(0), "hi": V.max(0),
        "extents": extents,  # largest first
        "radius": rmean,
        "roundness": 1.0 - float(r.std()) / rmean if rmean > 0 else 0.0,  # 1 for a sphere
    }
