"""Small numpy helpers: monotone cubic interpolation (PCHIP) for the profile tables, smoothstep."""

import numpy as np


def pchip(xk, yk, x):
    """Monotone piecewise-cubic interpolation (Fritsch-Carlson) of the table (xk, yk) at x.
    Monotone data stays monotone, so a profile never overshoots between its key points."""
    xk = np.asarray(xk, float)
    yk = np.asarray(yk, float)
    x = np.asarray(x, float)
    h = np.diff(xk)
    delta = np.diff(yk) / h
    d = np.zeros_like(yk)
    # interior slopes: weighted harmonic mean where the neighbouring secants agree in sign
    w1 = 2 * h[1:] + h[:-1]
    w2 = h[1:] + 2 * h[:-1]
    same = delta[:-1] * delta[1:] > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        hm = (w1 + w2) / (w1 / delta[:-1] + w2 / delta[1:])
    d[1:-1] = np.where(same, hm, 0.0)
    d[0] = delta[0]
    d[-1] = delta[-1]
    xc = np.clip(x, xk[0], xk[-1])
    i = np.clip(np.searchsorted(xk, xc) - 1, 0, len(h) - 1)
    t = (xc - xk[i]) / h[i]
    t2, t3 = t * t, t * t * t
    return ((2 * t3 - 3 * t2 + 1) * yk[i] + (t3 - 2 * t2 + t) * h[i] * d[i]
            + (-2 * t3 + 3 * t2) * yk[i + 1] + (t3 - t2) * h[i] * d[i + 1])


def smoothstep(e0, e1, x):
    t = np.clip((np.asarray(x, float) - e0) / (e1 - e0), 0.0, 1.0)
    return t * t * (3 - 2 * t)


def bump(u, v, su, sv, p=2.0):
    """A smooth bump of 1 at (0, 0) with half-widths su, sv; p > 2 gives a flatter top."""
    return np.exp(-(np.abs(u / su) ** p + np.abs(v / sv) ** p))
