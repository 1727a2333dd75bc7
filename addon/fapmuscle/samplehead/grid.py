"""The (alpha, beta) grid of the skin: where its columns and rows go, and its faces.

Breakpoints (the eye-hole edges, the mouth slit, the midline...) are always grid lines, so the
openings and the feature points on them are the same at every density; between breakpoints the
lines are spaced evenly by arc length on the surface."""

import numpy as np


def axis_samples(breaks, fine_x, fine_len, spacing):
    """Samples of one axis. breaks: increasing breakpoints (first and last included); fine_x,
    fine_len: an increasing fine sampling of the axis and the arc length up to each sample.
    Returns (samples, index of each breakpoint in samples)."""
    breaks = np.asarray(breaks, float)
    L = np.interp(breaks, fine_x, fine_len)
    out, idx = [breaks[:1]], [0]
    for k in range(len(breaks) - 1):
        n = max(1, int(round((L[k + 1] - L[k]) / spacing)))
        s = np.linspace(L[k], L[k + 1], n + 1)[1:]
        x = np.interp(s, fine_len, fine_x)
        x[-1] = breaks[k + 1]
        out.append(x)
        idx.append(idx[-1] + n)
    return np.concatenate(out), np.array(idx)


def axis_count(breaks, fine_x, fine_len, spacing):
    L = np.interp(np.asarray(breaks, float), fine_x, fine_len)
    return 1 + int(sum(max(1, int(round(d / spacing))) for d in np.diff(L)))


def arc_length(points):
    """points (k, n, 3) sampled along axis 1: the mean cumulative arc length (n,)."""
    seg = np.linalg.norm(np.diff(points, axis=1), axis=2)
    return np.concatenate([[0.0], np.cumsum(seg.mean(axis=0))])
