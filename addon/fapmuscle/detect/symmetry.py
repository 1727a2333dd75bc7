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


def refine_plane(P, T, Tn, n, d, iters=30, tol=1e-6):
    """Point-to-plane reflection ICP. Each query point P is mirrored, paired with the nearest
    target vertex T, and the plane (n, d) is updated by the linearised least-squares step that
    moves the mirror images onto the targets' tangent planes (normals Tn). Point-to-point
    pairing would not do: a roughly round head mirrored about a slightly turned plane still
    lies on itself, so only the tangent-plane residuals of the face's features steer it.
    Returns (n, d, residual): the median point-to-plane distance after the last step."""
    c = P.mean(0)
    X, Y = P - c, T - c
    n = n / np.linalg.norm(n)
    d = d - n @ c
    scale = np.ptp(X @ n) + 1e-300
    for _ in range(iters):
        R = reflect(X, n, d)
        idx, dist = nearest(Y, R)
        q, m = Y[idx], Tn[idx]
        r = np.einsum("ij,ij->i", R - q, m)
        s = X @ n - d
        e1 = np.cross(n, [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0])
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(n, e1)
        mn = m @ n
        J = np.column_stack([-2 * mn * (X @ e1) - 2 * s * (m @ e1),
                             -2 * mn * (X @ e2) - 2 * s * (m @ e2), 2 * mn / scale])
        sig = 0.05 * scale  # down-weight pairs that are far apart (open borders, asymmetry)
        wt = 1.0 / (1.0 + (dist / sig) ** 2)
        A = J * wt[:, None]
        x, *_ = np.linalg.lstsq(A.T @ J + 1e-9 * np.eye(3), -(A.T @ r), rcond=None)
        n = n + x[0] * e1 + x[1] * e2
        n /= np.linalg.norm(n)
        d = d + x[2] / scale
        if np.abs(x).max() < tol:
            break
    R = reflect(X, n, d)
    idx, _ = nearest(Y, R)
    resid = np.abs(np.einsum("ij,ij->i", R - Y[idx], Tn[idx]))
    return n, float(d + n @ c), float(np.median(resid))


def symmetry_plane(V, weights, normals, count=500, targets=3000):
    """Best mirror plane of the vertices: (normal, offset, relative error, PCA axes).

    Tries each PCA axis as the plane normal (the symmetry normal of a face is one of them,
    roughly), refines each by reflection ICP and keeps the one with the smallest error
    relative to the extent across the plane."""
    ti = sample(V, weights, targets, seed=2)
    T, Tn = V[ti], normals[ti]
    P = V[sample(V, weights, count, seed=1)]
    w = np.asarray(weights)[ti] + 1e-300
    c = (T * w[:, None]).sum(0) / w.sum()
    C = ((T - c) * w[:, None]).T @ (T - c) / w.sum()
    _, axes = np.linalg.eigh(C)
    best = None
    for k in range(3):
        n0 = axes[:, k]
        n, d, r = refine_plane(P, T, Tn, n0, float(n0 @ c), iters=12, tol=1e-5)
        err = r / (np.ptp(T @ n) + 1e-300)
        if best is None or err < best[2]:
            best = (n, d, err)
    n, d, r = refine_plane(P, T, Tn, best[0], best[1], iters=20)  # finish the winner
    return n, d, r / (np.ptp(T @ n) + 1e-300), axes
