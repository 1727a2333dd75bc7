"""FaceView: a face mesh in its normalised frame, with the probes every detector uses.

Normalised frame: origin at the nose tip, x = the face's left, y = back (the face looks along
-y), z = up, one unit = the head's width. A detected point is (frame point, vertex, confidence)
until points.py turns it back into the input's coordinates."""

import numpy as np

from . import mesh
from .depthmap import DepthMap


class FaceView:
    def __init__(self, surf, frame, tip):
        self.surf, self.frame = surf, frame
        self.R, self.w, self.tip = frame["R"], frame["scale"], np.asarray(tip, dtype=np.float64)
        self.Q = (surf.V - self.tip) @ self.R.T / self.w
        tris, _ = mesh.triangulate(surf.polys)
        nq = surf.normals @ self.R.T
        facing = nq[tris].sum(axis=1)[:, 1] < 0.2  # seen from the front (normals toward -y)
        self.tris = tris
        self.D = DepthMap(self.Q, tris[facing], x_range=(-0.7, 0.7), z_range=(-1.3, 1.3))
        self.front = surf.used & (nq[:, 1] < 0.2)

    def to_input(self, q):
        """Frame point (3,) -> input coordinates."""
        return self.tip + self.w * (self.R.T @ np.asarray(q, dtype=np.float64))

    def surface(self, x, z):
        """(frame point, vertex) of the front surface at (x, z); falls back to the nearest
        front-facing vertex in (x, z) where the depth map has a hole (an opening)."""
        y = float(self.D.y(x, z))
        if np.isfinite(y):
            return np.array([x, y, z]), self.D.vertex_at(x, z)
        idx = np.flatnonzero(self.front)
        d = (self.Q[idx, 0] - x) ** 2 + (self.Q[idx, 2] - z) ** 2
        v = int(idx[np.argmin(d)])
        return self.Q[v].copy(), v

    def vertex(self, v):
        return self.Q[v].copy(), int(v)

    def column(self, x, z_lo, z_hi, half=1):
        """Front depth along the vertical line at x: (zs, ys) over [z_lo, z_hi], finite only;
        the min over +-half cells in x keeps thin meshes from slipping between cells."""
        zs, _ = self.D.column(x)
        cols = [self.D.column(x + k * self.D.cell)[1] for k in range(-half, half + 1)]
        ys = np.min(cols, axis=0)
        m = (zs >= z_lo) & (zs <= z_hi) & np.isfinite(ys)
        return zs[m], ys[m]

    def row(self, z, x_lo, x_hi, half=1):
        xs, _ = self.D.row(z)
        rows = [self.D.row(z + k * self.D.cell)[1] for k in range(-half, half + 1)]
        ys = np.min(rows, axis=0)
        m = (xs >= x_lo) & (xs <= x_hi) & np.isfinite(ys)
        return xs[m], ys[m]


def smooth1d(y, cells):
    """Gaussian smoothing of a 1-D profile (edges handled by renormalising the kernel)."""
    if cells <= 0 or len(y) < 3:
        return np.asarray(y, dtype=np.float64)
    r = int(np.ceil(3 * cells))
    k = np.exp(-0.5 * (np.arange(-r, r + 1) / cells) ** 2)
    num = np.convolve(y, k, "same")
    den = np.convolve(np.ones_like(y), k, "same")
    return num / den


def local_extrema(y, kind):
    """Indices of strict-ish local minima ('min') or maxima ('max') of a 1-D array."""
    y = np.asarray(y)
    if len(y) < 3:
        return np.array([], dtype=np.int64)
    s = y if kind == "min" else -y
    i = np.flatnonzero((s[1:-1] <= s[:-2]) & (s[1:-1] < s[2:])) + 1
    return i
