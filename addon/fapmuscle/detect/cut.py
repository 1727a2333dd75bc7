"""cut_mouth: open joined lips by splitting the mesh along the lip line (numpy + heapq).

The cut runs along mesh edges between the inner lip corners (2.4, 2.5), the cheapest edge
path that stays near the detected inner lip points. Its inner vertices are duplicated: the
upper lip's polygons keep the originals, the lower lip's get the copies, so the mouth becomes
an open boundary loop and the lips can part."""

import heapq

import numpy as np

from ..errors import FapmuscleError
from . import mesh

# Lips are apart when the upper lip's middle is farther than this fraction of the mouth's width
# from the lower lip's along the skin.
APART_FRACTION = 0.5
LIP_POINTS = ("2.2", "2.3", "2.4", "2.5")


def _co(points, fdp):
    p = points.get(fdp)
    if p is None:
        return None
    return np.asarray(p["co"] if isinstance(p, dict) else p, dtype=np.float64)


def _vertex(points, fdp):
    p = points.get(fdp)
    if isinstance(p, dict):
        return int(p.get("vertex", -1))
    return int(p) if isinstance(p, (int, np.integer)) else -1


def _guide(points):
    """The lip line as a polyline of input points, right corner to left corner."""
    names = [("2.5",), ("2.7", "2.9"), ("2.2", "2.3"), ("2.6", "2.8"), ("2.4",)]
    line = []
    for group in names:
        cos = [_co(points, f) for f in group if _co(points, f) is not None]
        if cos:
            line.append(np.mean(cos, axis=0))
    return np.array(line)


def _dist_to_polyline(P, line):
    best = np.full(len(P), np.inf)
    for a, b in zip(line[:-1], line[1:]):
        ab = b - a
        t = np.clip(((P - a) @ ab) / max(ab @ ab, 1e-300), 0.0, 1.0)
        best = np.minimum(best, np.linalg.norm(P - (a + t[:, None] * ab), axis=1))
    return best


def _path(V, polys, src, dst, line, scale):
    """Dijkstra over edges; cost = length * (1 + (distance to the guide / (2% of scale))^2)."""
    indptr, nbr = mesh.adjacency(len(V), polys)
    dist = {src: 0.0}
    prev = {}
    heap = [(0.0, src)]
    tol = 0.02 * scale
    while heap:
        d, u = heapq.heappop(heap)
        if u == dst:
            break
        if d > dist.get(u, np.inf):
            continue
        vs = nbr[indptr[u] : indptr[u + 1]]
        mids = 0.5 * (V[vs] + V[u])
        off = _dist_to_polyline(mids, line) / tol
        cost = np.linalg.norm(V[vs] - V[u], axis=1) * (1.0 + off * off)
        for v, c in zip(vs.tolist(), cost.tolist()):
            nd = d + c
            if nd < dist.get(v, np.inf):
                dist[v] = nd
                prev[v] = u
                heapq.heappush(heap, (nd, v))
    if dst not in dist:
        raise FapmuscleError("the lip corners are not connected by mesh edges; cannot cut")
    path = [dst]
    while path[-1] != src:
        path.append(prev[path[-1]])
    return path[::-1]


def _fan_sides(polys, v, a, b):
    """The polygons around v split in two by the path edges (a, v) and (v, b)."""
    fan = [i for i, p in enumerate(polys) if v in p]
    cut = {a, b}
    parent = {i: i for i in fan}

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    by_edge = {}
    for i in fan:
        p = polys[i]
        k = p.index(v)
        for u in (p[k - 1], p[(k + 1) % len(p)]):
            if u not in cut:
                by_edge.setdefault(u, []).append(i)
    for group in by_edge.values():
        for j in group[1:]:
            parent[find(j)] = find(group[0])
    groups = {}
    for i in fan:
        groups.setdefault(find(i), []).append(i)
    return list(groups.values())


def _corners_on_one_loop(polys, left, right):
    return any(left in set(loop) and right in set(loop) for loop in mesh.boundary_loops(polys))


def lips_apart(V, polys, points):
    """Lips that touch but are separate surfaces (they run on into a mouth socket, as on
    ICT-FaceKit's head): the way along the skin from the upper lip's middle (2.2) to the lower
    lip's (2.3) goes round a mouth corner, farther than APART_FRACTION of the mouth's width
    (2.4 to 2.5); joined lips are a lip's thickness apart. points: fdp -> {"vertex"} or index."""
    V = np.asarray(V, dtype=np.float64)
    top, bottom, left, right = (_vertex(points, k) for k in LIP_POINTS)
    if min(top, bottom, left, right) < 0 or top == bottom:
        return False
    reach = APART_FRACTION * float(np.linalg.norm(V[left] - V[right]))
    indptr, nbr = mesh.adjacency(len(V), polys)
    dist = {top: 0.0}
    heap = [(0.0, top)]
    while heap:
        d, v = heapq.heappop(heap)
        if v == bottom:
            return False
        if d > dist.get(v, np.inf):
            continue
        for w in nbr[indptr[v]:indptr[v + 1]]:
            nd = d + float(np.linalg.norm(V[w] - V[v]))
            if nd <= reach and nd < dist.get(w, np.inf):
                dist[w] = nd
                heapq.heappush(heap, (nd, w))
    return True


def cut_mouth(vertices, polygons, points):
    """Split joined lips along the lip line between the inner lip corners.

    points: detect_feature_points' "points" (or its whole result), needing 2.4 and 2.5 on
    skin vertices, and 9.3 (or 8.1) to tell the upper lip. Returns (new_vertices (N+k, 3),
    new_polygons, info) with info {"line": path vertices corner to corner, "copies": {original
    vertex: its copy}, "lower_polygons": polygon indices now using the copies,
    "already_open": bool}."""
    if isinstance(points, dict) and "points" in points:
        points = points["points"]
    V, polys = mesh.as_arrays(vertices, polygons)
    left, right = _vertex(points, "2.4"), _vertex(points, "2.5")
    if left < 0 or right < 0:
        raise FapmuscleError("cut_mouth needs the inner lip corners 2.4 and 2.5 on skin vertices")
    up_ref = _co(points, "9.3")
    if up_ref is None:
        up_ref = _co(points, "8.1")
    if up_ref is None:
        raise FapmuscleError("cut_mouth needs the nose tip 9.3 (or 8.1) to tell the upper lip")
    if _corners_on_one_loop(polys, left, right) or lips_apart(V, polys, points):
        return V.copy(), [list(p) for p in polys], {"line": [], "copies": {},
                                                     "lower_polygons": [], "already_open": True}
    scale = float(np.ptp(V, axis=0).max())
    line = _guide(points)
    path = _path(V, polys, right, left, line, scale)
    if len(path) < 3:
        raise FapmuscleError("the lip corners are neighbours: no lip line to cut")
    mid = 0.5 * (V[left] + V[right])
    up = up_ref - mid
    up -= (up @ (V[left] - V[right])) / max(np.sum((V[left] - V[right]) ** 2), 1e-300) * (V[left] - V[right])
    up /= max(np.linalg.norm(up), 1e-300)
    new_polys = [list(p) for p in polys]
    copies = {}
    lower = set()
    extra = []
    for k in range(1, len(path) - 1):
        v = path[k]
        groups = _fan_sides(polys, v, path[k - 1], path[k + 1])
        if len(groups) != 2:
            raise FapmuscleError(f"the lip line passes vertex {v}, where the mesh does not split "
                                 "in two (a boundary or non-manifold vertex)")
        cen = [np.mean([V[polys[i]].mean(0) for i in g], axis=0) @ up for g in groups]
        low = groups[int(np.argmin(cen))]
        copies[v] = len(V) + len(extra)
        extra.append(V[v])
        for i in low:
            new_polys[i] = [copies[v] if x == v else x for x in new_polys[i]]
            lower.add(i)
    newV = np.vstack([V, np.array(extra)]) if extra else V.copy()
    return newV, new_polys, {"line": [int(v) for v in path], "copies": copies,
                             "lower_polygons": sorted(lower), "already_open": False}
