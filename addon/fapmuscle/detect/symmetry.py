"""Bilateral symmetry plane of a face mesh: PCA guesses refined by reflection ICP (numpy)."""

import numpy as np

from .mesh import nearest


def sample(V, weights, count, seed=0):
    """Up to `count` vertex indices, drawn with probability ~ weight (area), deterministic."""
    n = len(V)
    if n <= count:
        return np.arange(n)
    w = np.asarray(weights, dtype=np.float64)
    w = np.where(w > 0, w, 0.0)
    if np.count_nonzero(w) < count:
        w = w + w.mean() + 1e-12
    rng = np.random.default_rng(seed)
    return np.sort(rng.choice(n, size=count, replace=False, p=w / w.sum()))


def reflect(P, n, d):
    return P - 2.0 * (P @ n - d)[:, None] * n


def refine_plane(P, n, d, iters=30):
    """Reflection ICP: pair each point with the nearest point to its mirror image, then refit
    the plane (normal = main direction of the pair differences, offset = their midpoints).
    Returns (n, d, residual): residual is the median pair distance, the symmetry error."""
    n = n / np.linalg.norm(n)
    resid = np.inf
    for _ in range(iters):
        idx, dist = nearest(P, reflect(P, n, d))
        keep = dist <= np.percentile(dist, 80)  # trim: asymmetric detail, open borders
        Q = P[idx[keep]]
        D = P[keep] - Q
        w, U = np.linalg.eigh(D.T @ D)
        n_new = U[:, 2] * (1.0 if U[:, 2] @ n >= 0 else -1.0)
        d_new = float(np.median(((P[keep] + Q) * 0.5) @ n_new))
        moved = np.linalg.norm(n_new - n) + abs(d_new - d) / (np.ptp(P @ n_new) + 1e-300)
        n, d = n_new, d_new
        resid = float(np.median(dist))
        if moved < 1e-6:
            break
    idx, dist = nearest(P, reflect(P, n, d))
    return n, d, float(np.median(dist))


def symmetry_plane(V, weights, count=2500):
    """Best mirror plane of the vertices: (normal, offset, relative error, PCA axes).

    Tries each PCA axis as the plane normal (the symmetry normal of a face is one of them,
    roughly), refines each by reflection ICP, and keeps the one with the smallest error
    relative to the extent across the plane."""
    idx = sample(V, weights, count)
    P = V[idx]
    w = np.asarray(weights)[idx] + 1e-300
    c = (P * w[:, None]).sum(0) / w.sum()
    C = ((P - c) * w[:, None]).T @ (P - c) / w.sum()
    _, axes = np.linalg.eigh(C)
    best = None
    for k in range(3):
        n0 = axes[:, k]
        n, d, r = refine_plane(P, n0, float(n0 @ c))
        width = np.ptp(P @ n)
        err = r / (width + 1e-300)
        if best is None or err < best[2]:
            best = (n, d, err)
    return best[0], best[1], best[2], axes
