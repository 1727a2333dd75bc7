"""Left/right feature points as mirror images where the face itself is symmetric.

Each side is detected on its own, and a coarse or noisy mesh can put the two a vertex or more
apart in mirror image; muscles placed from such points then move the two sides differently on a
symmetric face. Where the surface is symmetric about the detected plane at a pair's place, both
points move to the mean of one and the other's mirror image (snapped to vertices); elsewhere
(a face that is not symmetric there) they stay as detected."""

import numpy as np

MIRROR = np.array([-1.0, 1.0, 1.0])  # the face frame's x is across the symmetry plane


def fdp_pairs():
    """(left, right) FDP pairs, from the FAP table's mirror column (the one source of truth)."""
    from ..core import _core

    table = _core.fap_table()
    pairs = set()
    for f in table:
        if f["mirror"] and f["fdp"]:
            other = table[f["mirror"] - 1]["fdp"]
            if other and other != f["fdp"]:
                pairs.add(tuple(sorted((f["fdp"], other), key=lambda s: tuple(map(int, s.split("."))))))
    return sorted(pairs)


def symmetrize(view, pts, tolerance=0.01, reach=0.05):
    """pts: fdp -> (frame point, vertex or None, confidence), changed in place. tolerance: how
    far (head widths) the mirror image of a surface point may be from the surface for the face
    to count as symmetric there; reach: how far a point may move."""
    for a, b in fdp_pairs():
        if a not in pts or b not in pts:
            continue
        (qa, va, ca), (qb, vb, cb) = pts[a], pts[b]
        if va is None or vb is None or va < 0 or vb < 0:
            continue
        target = (np.asarray(qa) + MIRROR * np.asarray(qb)) / 2
        if np.linalg.norm(target - qa) < 1e-9:
            continue
        na, da = _nearest(view.Q, target)
        nb, db = _nearest(view.Q, MIRROR * view.Q[na])
        if da < reach and db < tolerance:
            pts[a] = (view.Q[na].copy(), na, ca)
            pts[b] = (view.Q[nb].copy(), nb, cb)


def _nearest(Q, q):
    d = np.einsum("ij,ij->i", Q - q, Q - q)
    i = int(np.argmin(d))
    return i, float(np.sqrt(d[i]))
