"""Tongue feature points (6.1 tip, 6.2 body, 6.3 left, 6.4 right) from a tongue part."""

import numpy as np


def tongue_points(view, verts):
    """{fdp: (frame point, part vertex)}: the tip is the most forward vertex; the body, left
    and right points are the highest, leftmost and rightmost vertices of the middle third of
    the tongue's length; the body point stays on the midline (in the groove of a grooved
    tongue, not on one of its two ridges)."""
    P = (np.asarray(verts, dtype=np.float64) - view.tip) @ view.R.T / view.w
    if len(P) < 4:
        return {}
    y0, y1 = P[:, 1].min(), P[:, 1].max()
    mid = np.abs(P[:, 1] - 0.5 * (y0 + y1)) <= (y1 - y0) / 6.0
    idx = np.flatnonzero(mid) if mid.any() else np.arange(len(P))
    out = {"6.1": int(np.argmin(P[:, 1])),
           "6.2": int(idx[np.argmax(P[idx, 2] - 10.0 * np.abs(P[idx, 0]))]),
           "6.3": int(idx[np.argmax(P[idx, 0])]), "6.4": int(idx[np.argmin(P[idx, 0])])}
    return {k: (P[v], v) for k, v in out.items()}
