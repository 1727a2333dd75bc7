"""Surface probes: plane slices (the midline profile) and ball-centroid convexity (numpy)."""

import numpy as np

from .mesh import undirected_edges


def slice_plane(V, polys, n, d, normals=None):
    """Points where mesh edges cross the plane n.x = d: (points (K,3), edge (K,2), t (K,),
    normals (K,3) or None). A point is V[e0] + t (V[e1] - V[e0])."""
    e, _ = undirected_edges(polys)
    s = V @ n - d
    s0, s1 = s[e[:, 0]], s[e[:, 1]]
    cross = (s0 * s1 < 0) | (s0 == 0)
    e = e[cross]
    s0, s1 = s0[cross], s1[cross]
    den = np.where(s0 == s1, 1.0, s0 - s1)
    t = np.clip(s0 / den, 0.0, 1.0)
    pts = V[e[:, 0]] + t[:, None] * (V[e[:, 1]] - V[e[:, 0]])
    nrm = None
    if normals is not None:
        nrm = normals[e[:, 0]] + t[:, None] * (normals[e[:, 1]] - normals[e[:, 0]])
        ln = np.linalg.norm(nrm, axis=1)
        nrm = nrm / np.where(ln > 0, ln, 1.0)[:, None]
    return pts, e, t, nrm


def convexity(points, point_normals, V, weights, radius, chunk=64):
    """How far each point sticks out of the surface around it, in units of `radius`:
    (p - area-weighted centroid of the vertices within radius) . normal(p) / radius.

    Positive on bumps (nose tip, chin, lips), negative in pits (eye sockets, lip line);
    a plane gives 0 at any sampling density."""
    P = np.asarray(points)
    out = np.zeros(len(P))
    if len(V) > 20000:  # a regular subset keeps the area-weighted centroid, at a fraction of the cost
        step = int(np.ceil(len(V) / 20000))
        V, weights = V[::step], weights[::step]
    r2 = radius * radius
    vv = np.einsum("ij,ij->i", V, V)
    for s in range(0, len(P), chunk):
        q = P[s : s + chunk]
        d2 = vv[None, :] - 2.0 * q @ V.T + np.einsum("ij,ij->i", q, q)[:, None]
        m = (d2 <= r2) * weights[None, :]
        tot = m.sum(1)
        cen = (m @ V) / np.where(tot > 0, tot, 1.0)[:, None]
        out[s : s + chunk] = np.einsum("ij,ij->i", q - cen, point_normals[s : s + chunk]) / radius
    return out
