"""Mesh checks shared by the sample-head tests (plain numpy, no project code; no tests here)."""

from collections import defaultdict

import numpy as np


def directed_edges(polys):
    """(E, 2) int64 array of every polygon's directed edges."""
    out = []
    for k in sorted({len(p) for p in polys}):
        a = np.array([p for p in polys if len(p) == k], np.int64)
        out.append(np.stack([a, np.roll(a, -1, axis=1)], -1).reshape(-1, 2))
    return np.concatenate(out)


def edges(polys):
    """dict undirected edge -> face count, dict directed edge -> count (numpy underneath)."""
    d = directed_edges(polys)
    u = np.sort(d, axis=1)
    ue, uc = np.unique(u, axis=0, return_counts=True)
    de, dc = np.unique(d, axis=0, return_counts=True)
    return _Counts(ue, uc), _Counts(de, dc)


class _Counts:
    """A read-only mapping edge -> count over numpy arrays."""

    def __init__(self, keys, counts):
        self.keys_, self.counts = keys, counts

    def values(self):
        return self.counts.tolist()

    def items(self):
        return ((tuple(k), c) for k, c in zip(self.keys_.tolist(), self.counts.tolist()))

    def __iter__(self):
        return (tuple(k) for k in self.keys_.tolist())

    def __len__(self):
        return len(self.counts)


def euler_characteristic(polys):
    """V - E + F over the vertices the polygons use."""
    und, _ = edges(polys)
    n_v = len({v for p in polys for v in p})
    return n_v - len(und) + len(polys)


def boundary_loops(polys):
    """Boundary loops as vertex lists, following the boundary edges."""
    und, _ = edges(polys)
    adj = defaultdict(list)
    for a, b in und.keys_[und.counts == 1].tolist():
        adj[a].append(b)
        adj[b].append(a)
    bad = [v for v, n in adj.items() if len(n) != 2]
    assert not bad, f"boundary vertices with {len(adj[bad[0]])} boundary edges, e.g. {bad[:5]}"
    seen, loops = set(), []
    for start in sorted(adj):
        if start in seen:
            continue
        loop, prev, cur = [start], None, start
        seen.add(start)
        while True:
            nxt = [x for x in adj[cur] if x != prev and x not in seen]
            if not nxt:
                break
            prev, cur = cur, nxt[0]
            seen.add(cur)
            loop.append(cur)
        loops.append(loop)
    return loops


def single_fans(polys, n_verts):
    """Vertices whose faces do not form one fan (a non-manifold vertex)."""
    around = defaultdict(list)
    for fi, p in enumerate(polys):
        for i, v in enumerate(p):
            around[v].append((p[i - 1], p[(i + 1) % len(p)]))
    bad = []
    for v, pairs in around.items():
        # union the neighbour pairs: one fan <=> the ring of neighbours is connected
        parent = {}

        def find(x):
            while parent.setdefault(x, x) != x:
                x = parent[x]
            return x

        for a, b in pairs:
            parent[find(a)] = find(b)
        if len({find(a) for a, _ in pairs}) != 1:
            bad.append(v)
    return bad


def components(polys, n_verts):
    parent = np.arange(n_verts)

    def find(x):
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    for p in polys:
        r = find(p[0])
        for v in p[1:]:
            parent[find(v)] = r
    return len({find(v) for p in polys for v in p})


def point_in_polygon(pt, poly):
    """2-D even-odd test; poly (k, 2)."""
    x, y = pt
    inside = False
    for i in range(len(poly)):
        x1, y1 = poly[i - 1]
        x2, y2 = poly[i]
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            inside = not inside
    return inside


def crossings_along_y(points, verts, polys):
    """How many times a ray from each point toward +Y crosses the surface (quads split in two).
    Even: the point is in open space (outside the head or in the mouth); odd: inside the flesh."""
    tris = []
    for p in polys:
        for k in range(1, len(p) - 1):
            tris.append((p[0], p[k], p[k + 1]))
    t = np.array(tris)
    a, b, c = verts[t[:, 0]], verts[t[:, 1]], verts[t[:, 2]]
    # project onto the x-z plane: a point crosses a triangle if it is inside its projection and
    # the triangle is behind it (larger y) at that spot
    out = np.zeros(len(points), np.int64)
    # nudge off the grid's exact lines (the midline) so no ray runs along an edge
    for i, q in enumerate(np.asarray(points) + [1.37e-6, 0.0, 0.91e-6]):
        d0, d1, d2 = a[:, [0, 2]] - q[[0, 2]], b[:, [0, 2]] - q[[0, 2]], c[:, [0, 2]] - q[[0, 2]]
        w0 = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
        w1 = d2[:, 0] * d0[:, 1] - d2[:, 1] * d0[:, 0]
        w2 = d0[:, 0] * d1[:, 1] - d0[:, 1] * d1[:, 0]
        inside = ((w0 > 0) & (w1 > 0) & (w2 > 0)) | ((w0 < 0) & (w1 < 0) & (w2 < 0))
        s = w0 + w1 + w2
        with np.errstate(divide="ignore", invalid="ignore"):
            y = (w0 * a[:, 1] + w1 * b[:, 1] + w2 * c[:, 1]) / s
        out[i] = int(np.count_nonzero(inside & (y > q[1])))
    return out
