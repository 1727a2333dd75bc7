"""Mesh topology for detection (numpy only): edges, boundary loops, components, areas, normals.

`polygons` everywhere is a list of vertex-index lists (triangles, quads, n-gons mixed)."""

import numpy as np

from ..errors import FapmuscleError


def as_arrays(vertices, polygons):
    """Validate and return (V float64 (N,3), list of int lists); bad input names the element."""
    V = np.asarray(vertices, dtype=np.float64)
    if V.ndim != 2 or V.shape[1] != 3:
        raise FapmuscleError(f"vertices must be (N, 3), got shape {V.shape}")
    if not np.all(np.isfinite(V)):
        bad = int(np.argwhere(~np.isfinite(V))[0][0])
        raise FapmuscleError(f"vertex {bad} has a non-finite coordinate")
    n = len(V)
    polys = []
    for i, p in enumerate(polygons):
        q = [int(x) for x in p]
        if len(q) < 3:
            raise FapmuscleError(f"polygon {i} has {len(q)} vertices (needs at least 3)")
        for x in q:
            if x < 0 or x >= n:
                raise FapmuscleError(f"polygon {i} uses vertex {x}, but the mesh has {n} vertices")
        polys.append(q)
    return V, polys


def half_edges(polys):
    """(H, 2) directed edges (a -> b) in polygon order, and (H,) owning polygon index."""
    src, dst, own = [], [], []
    for i, p in enumerate(polys):
        src.extend(p)
        dst.extend(p[1:] + p[:1])
        own.extend([i] * len(p))
    return np.column_stack([src, dst]).astype(np.int64), np.asarray(own, dtype=np.int64)


def undirected_edges(polys):
    """Unique undirected edges (E, 2) sorted per row, and the number of polygons using each."""
    he, _ = half_edges(polys)
    e = np.sort(he, axis=1)
    e = e[e[:, 0] != e[:, 1]]
    uniq, counts = np.unique(e, axis=0, return_counts=True)
    return uniq, counts


def triangulate(polys):
    """Fan triangulation (T, 3) and the source polygon of each triangle."""
    tris, src = [], []
    for i, p in enumerate(polys):
        for k in range(1, len(p) - 1):
            tris.append((p[0], p[k], p[k + 1]))
            src.append(i)
    return np.asarray(tris, dtype=np.int64).reshape(-1, 3), np.asarray(src, dtype=np.int64)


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
    """Connected components of the vertices used by polygons: (labels (n,) with -1 for unused, count)."""
    parent = np.arange(n)

    def find(a):
        root = a
        while parent[root] != root:
            root = parent[root]
        while parent[a] != root:
            parent[a], a = root, parent[a]
        return root

    used = np.zeros(n, dtype=bool)
    for p in polys:
        used[p] = True
        r0 = find(p[0])
        for x in p[1:]:
            r = find(x)
            if r != r0:
                parent[r] = r0
    labels = np.full(n, -1, dtype=np.int64)
    roots = {}
    for v in np.flatnonzero(used):
        r = find(v)
        labels[v] = roots.setdefault(r, len(roots))
    return labels, len(roots)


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


def nearest(points, queries, chunk=2048):
    """Index of the nearest point for each query (brute force in chunks; fine up to ~1e4 x 1e5)."""
    P = np.asarray(points, dtype=np.float64)
    Q = np.asarray(queries, dtype=np.float64)
    out = np.empty(len(Q), dtype=np.int64)
    dist = np.empty(len(Q))
    pp = np.einsum("ij,ij->i", P, P)
    for s in range(0, len(Q), chunk):
        q = Q[s : s + chunk]
        d = pp[None, :] - 2.0 * q @ P.T + np.einsum("ij,ij->i", q, q)[:, None]
        k = np.argmin(d, axis=1)
        out[s : s + chunk] = k
        dist[s : s + chunk] = np.sqrt(np.maximum(d[np.arange(len(q)), k], 0.0))
    return out, dist


def orient_polygons(polys):
    """Polygons rewound so neighbours agree (breadth-first over shared edges, per component).

    Imported faces (Candide-3 for one) mix windings; normals and boundary directions need one.
    Returns a new list; non-manifold edges (3+ polygons) do not propagate orientation."""
    edge_faces = {}
    for i, p in enumerate(polys):
        for a, b in zip(p, p[1:] + p[:1]):
            edge_faces.setdefault((min(a, b), max(a, b)), []).append(i)
    out = [list(p) for p in polys]
    done = np.zeros(len(polys), dtype=bool)

    def directed(p):
        return set(zip(p, p[1:] + p[:1]))

    for seed in range(len(polys)):
        if done[seed]:
            continue
        done[seed] = True
        stack = [seed]
        while stack:
            f = stack.pop()
            mine = directed(out[f])
            for a, b in mine:
                nb = edge_faces[(min(a, b), max(a, b))]
                if len(nb) != 2:
                    continue
                g = nb[0] if nb[1] == f else nb[1]
                if done[g]:
                    continue
                if (a, b) in directed(out[g]):  # same direction on a shared edge: flip g
                    out[g] = out[g][::-1]
                done[g] = True
                stack.append(g)
    return out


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
