"""Mesh topology for detection (numpy, and the core's polygon check): edges, boundary loops, components, areas, normals.

`polygons` everywhere is a list of vertex-index lists (triangles, quads, n-gons mixed)."""

import itertools

import numpy as np

from ..core import _core
from ..errors import FapmuscleError


def as_arrays(vertices, polygons):
    """Validate and return (V float64 (N,3), list of int lists); bad input names the element."""
    V = np.asarray(vertices, dtype=np.float64)
    if V.ndim != 2 or V.shape[1] != 3:
        raise FapmuscleError(f"vertices must be (N, 3), got shape {V.shape}")
    if not np.all(np.isfinite(V)):
        bad = int(np.argwhere(~np.isfinite(V))[0][0])
        raise FapmuscleError(f"vertex {bad} has a non-finite coordinate")
    polys = [[int(x) for x in p] for p in polygons]
    try:  # a repeated vertex is allowed: Check Face Mesh reports degenerate polygons itself
        polys = _core.check_polygons(polys, len(V), repeats=True)
    except ValueError as exc:
        raise FapmuscleError(str(exc)) from None
    return V, polys


def half_edges(polys):
    """(H, 2) directed edges (a -> b) in polygon order, and (H,) owning polygon index."""
    src, lens, start = _flat(polys)
    nxt = np.arange(len(src)) + 1
    nxt[start + lens - 1] = start  # each polygon's last corner closes back to its first
    own = np.repeat(np.arange(len(polys), dtype=np.int64), lens)
    return np.column_stack([src, src[nxt]]).reshape(-1, 2), own


def _edge_keys(e):
    """One int64 per sorted (a, b) row, ordered as the rows sort lexicographically."""
    n = int(e.max()) + 1 if len(e) else 1
    return e[:, 0] * n + e[:, 1], n


def part_vertices(part):
    """A part's vertices, given as (vertices, polygons) or as vertices alone."""
    return part[0] if isinstance(part, (tuple, list)) else part


def undirected_edges(polys):
    """Unique undirected edges (E, 2) sorted per row, and the number of polygons using each."""
    he, _ = half_edges(polys)
    e = np.sort(he, axis=1)
    e = e[e[:, 0] != e[:, 1]]
    key, n = _edge_keys(e)
    uniq, counts = np.unique(key, return_counts=True)
    return np.column_stack([uniq // n, uniq % n]).reshape(-1, 2), counts


def _flat(polys):
    """All corners in polygon order (H,), each polygon's corner count and first corner."""
    lens = np.fromiter(map(len, polys), np.int64, len(polys))
    flat = np.fromiter(itertools.chain.from_iterable(polys), np.int64, int(lens.sum()))
    return flat, lens, np.cumsum(lens) - lens


def triangulate(polys):
    """Fan triangulation (T, 3) and the source polygon of each triangle."""
    flat, lens, start = _flat(polys)
    own = np.repeat(np.arange(len(polys), dtype=np.int64), lens)
    local = np.arange(len(flat)) - start[own]
    j = np.flatnonzero((local >= 1) & (local <= lens[own] - 2))  # corner k of fan (0, k, k+1)
    src = own[j]
    tris = np.column_stack([flat[start[src]], flat[j], flat[j + 1]]).reshape(-1, 3)
    return tris, src


def polygon_areas(V, polys):
    """(F,) area of each polygon (sum of its fan triangles; planar or not)."""
    T, src = triangulate(polys)
    a = 0.5 * np.linalg.norm(np.cross(V[T[:, 1]] - V[T[:, 0]], V[T[:, 2]] - V[T[:, 0]]), axis=1)
    out = np.zeros(len(polys))
    np.add.at(out, src, a)
    return out


def vertex_areas(V, polys):
    """Per-vertex area (a third of each adjacent triangle): density-independent sample weights."""
    T, _ = triangulate(polys)
    a = 0.5 * np.linalg.norm(np.cross(V[T[:, 1]] - V[T[:, 0]], V[T[:, 2]] - V[T[:, 0]]), axis=1)
    w = np.zeros(len(V))
    for k in range(3):
        np.add.at(w, T[:, k], a / 3.0)
    return w


def vertex_normals(V, polys):
    """Area-weighted vertex normals (unit; zero where undefined). Orientation as the polygons wind."""
    T, _ = triangulate(polys)
    fn = np.cross(V[T[:, 1]] - V[T[:, 0]], V[T[:, 2]] - V[T[:, 0]])
    n = np.zeros_like(V)
    for k in range(3):
        np.add.at(n, T[:, k], fn)
    ln = np.linalg.norm(n, axis=1)
    ok = ln > 0
    n[ok] /= ln[ok, None]
    return n


def components(n, polys):
    """Connected components of the vertices used by polygons: (labels (n,) with -1 for unused, count).

    Labels count up from the component of the lowest used vertex. Vectorised union-find: each
    round hooks every edge's larger root under its smaller one, then jumps pointers to the
    roots (a root ends as its component's lowest vertex)."""
    he, _ = half_edges(polys)
    a, b = he[:, 0], he[:, 1]
    parent = np.arange(n)
    while True:
        pa, pb = parent[a], parent[b]
        diff = pa != pb
        if not diff.any():
            break
        np.minimum.at(parent, np.maximum(pa, pb)[diff], np.minimum(pa, pb)[diff])
        while True:
            pp = parent[parent]
            if np.array_equal(pp, parent):
                break
            parent = pp
    used = np.zeros(n, dtype=bool)
    used[a] = True
    labels = np.full(n, -1, dtype=np.int64)
    roots, labels[used] = np.unique(parent[used], return_inverse=True)
    return labels, len(roots)


def largest_part(n, polys):
    """(n,) bool: the vertices of the largest connected part of `polys` (a face's skin, not the
    lashes, shells or eyeballs beside it)."""
    labels, count = components(n, polys)
    if count <= 1:
        return labels >= 0
    return labels == int(np.argmax(np.bincount(labels[labels >= 0])))


def boundary_loops(polys):
    """Closed loops of boundary edges (used by exactly one polygon), each a vertex list in order.

    Walks the undirected boundary graph (windings may be inconsistent); where a vertex joins
    several loops (bow-tie) the walk takes the next unused edge, so every edge is used once."""
    e, counts = undirected_edges(polys)
    nb = {}
    for a, b in e[counts == 1].tolist():
        nb.setdefault(a, []).append(b)
        nb.setdefault(b, []).append(a)
    used = set()
    loops = []
    for start in list(nb):
        for first in nb[start]:
            if (min(start, first), max(start, first)) in used:
                continue
            loop, cur = [start], first
            used.add((min(start, first), max(start, first)))
            while cur != start:
                loop.append(cur)
                step = [x for x in nb[cur] if (min(cur, x), max(cur, x)) not in used]
                if not step:
                    break
                # at a bow-tie prefer closing the loop, else any unused edge
                nxt = start if start in step else step[0]
                used.add((min(cur, nxt), max(cur, nxt)))
                cur = nxt
            if len(loop) >= 3:
                loops.append(loop)
    return loops


def adjacency(n, polys):
    """CSR vertex adjacency (indptr, indices) from the polygon edges."""
    e, _ = undirected_edges(polys)
    a = np.concatenate([e[:, 0], e[:, 1]])
    b = np.concatenate([e[:, 1], e[:, 0]])
    order = np.argsort(a, kind="stable")
    a, b = a[order], b[order]
    indptr = np.zeros(n + 1, dtype=np.int64)
    np.add.at(indptr, a + 1, 1)
    return np.cumsum(indptr), b


def nearest(points, queries):
    """Index of the nearest point for each query, and its distance (the core's grid search)."""
    from ..core import _core

    index, dist = _core.nearest_vertices(np.asarray(points, dtype=np.float64),
                                         np.asarray(queries, dtype=np.float64))
    return index.astype(np.int64), dist


def winding_flips(polys):
    """Which polygons to reverse so neighbours agree: bool (P,). Breadth-first over edges
    shared by exactly two polygons, from the lowest-index polygon of each connected patch
    (which keeps its winding); non-manifold edges (3+ polygons) do not propagate."""
    n = len(polys)
    flip = np.zeros(n, dtype=bool)
    if not n:
        return flip
    he, own = half_edges(polys)
    fwd = he[:, 0] < he[:, 1]
    key, _ = _edge_keys(np.sort(he, axis=1))
    order = np.argsort(key, kind="stable")
    ks = key[order]
    first = np.flatnonzero(np.r_[True, ks[1:] != ks[:-1]])
    count = np.diff(np.r_[first, len(ks)])
    pair = first[count == 2]
    h0, h1 = order[pair], order[pair + 1]
    keep = own[h0] != own[h1]
    f0, f1 = own[h0][keep], own[h1][keep]
    same = fwd[h0][keep] == fwd[h1][keep]  # same direction on the shared edge: opposite windings
    # adjacency in CSR form, both directions
    src, dst, rel = np.r_[f0, f1], np.r_[f1, f0], np.r_[same, same]
    o = np.argsort(src, kind="stable")
    dst, rel = dst[o], rel[o]
    ptr = np.r_[0, np.cumsum(np.bincount(src, minlength=n))]
    done = np.zeros(n, dtype=bool)
    seed = 0
    while True:
        while seed < n and done[seed]:
            seed += 1
        if seed == n:
            return flip
        done[seed] = True
        front = np.array([seed])
        while len(front):
            lo, cnt = ptr[front], ptr[front + 1] - ptr[front]
            tot = int(cnt.sum())
            if not tot:
                break
            idx = np.repeat(lo - (np.cumsum(cnt) - cnt), cnt) + np.arange(tot)
            g, r, f = dst[idx], rel[idx], np.repeat(front, cnt)
            new = ~done[g]
            g, r, f = g[new], r[new], f[new]
            g, k = np.unique(g, return_index=True)  # reached from several: the first decides
            flip[g] = flip[f[k]] ^ r[k]
            done[g] = True
            front = g


def orient_polygons(polys):
    """Polygons rewound so neighbours agree (see winding_flips), as a new list.

    Imported faces (Candide-3 for one) mix windings; normals and boundary directions need one."""
    flip = winding_flips(polys)
    return [list(p[::-1]) if f else list(p) for p, f in zip(polys, flip)]


def outward_normals(V, polys, oriented=False):
    """Vertex normals after orienting the winding (skipped if `oriented`), signed to point away
    from each loose part's centroid on the whole (true for closed heads and for face masks,
    whose centroid lies behind the skin)."""
    if not oriented:
        polys = orient_polygons(polys)
    n = vertex_normals(V, polys)
    w = vertex_areas(V, polys)
    labels, count = components(len(V), polys)
    for k in range(count):  # each loose part on its own (an eyeball inside the skin, say)
        m = labels == k
        c = (V[m] * w[m, None]).sum(0) / max(w[m].sum(), 1e-300)
        if np.sum(w[m] * np.einsum("ij,ij->i", n[m], V[m] - c)) < 0:
            n[m] = -n[m]
    return n


def subdivide(V, tris):
    """One midpoint split of every triangle into four: (vertices, triangles); the new vertices
    follow the old ones, one per edge."""
    V = np.asarray(V, dtype=np.float64)
    tris = np.asarray(tris, dtype=np.int64)
    e = np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]])
    keys = np.sort(e, axis=1)
    uniq, inv = np.unique(keys, axis=0, return_inverse=True)
    mid = len(V) + inv.reshape(3, -1).T  # (T, 3): the midpoints of edges 01, 12, 20
    out_v = np.vstack([V, 0.5 * (V[uniq[:, 0]] + V[uniq[:, 1]])])
    a, b, c = tris.T
    m01, m12, m20 = mid.T
    out_t = np.concatenate([np.column_stack([a, m01, m20]), np.column_stack([m01, b, m12]),
                            np.column_stack([m20, m12, c]), np.column_stack([m01, m12, m20])])
    return out_v, out_t
