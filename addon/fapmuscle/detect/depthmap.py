"""The face seen from the front as a depth map: rasterised triangles in the face frame (numpy).

Works in normalised frame coordinates (x = face's left, y = back, z = up, unit = head width),
so one cell size fits every face. Each cell keeps the front-most depth y and its triangle,
which turns "the surface point in front at (x, z)" into a lookup for every later step."""

import numpy as np


class DepthMap:
    def __init__(self, Q, tris, cell=0.004, x_range=(-0.6, 0.6), z_range=(-0.9, 0.9),
                 max_depth=None):
        """Q (N,3) frame coordinates; tris (T,3). Triangles behind max_depth (y) are ignored."""
        self.Q, self.tris, self.cell = Q, tris, cell
        self.x0, self.z0 = x_range[0], z_range[0]
        self.nx = int(np.ceil((x_range[1] - x_range[0]) / cell)) + 1
        self.nz = int(np.ceil((z_range[1] - z_range[0]) / cell)) + 1
        self.depth = np.full((self.nz, self.nx), np.inf)
        self.tri = np.full((self.nz, self.nx), -1, dtype=np.int64)
        if max_depth is not None:
            keep = np.flatnonzero(Q[tris][:, :, 1].min(axis=1) < max_depth)
        else:
            keep = np.arange(len(tris))
        self._raster(keep)

    def _raster(self, ids, chunk=20000):
        Q, c = self.Q, self.cell
        for s in range(0, len(ids), chunk):
            t = ids[s : s + chunk]
            P = Q[self.tris[t]]  # (k,3,3)
            gx = (P[:, :, 0] - self.x0) / c
            gz = (P[:, :, 2] - self.z0) / c
            i0 = np.clip(np.floor(gx.min(1)).astype(np.int64), 0, self.nx - 1)
            i1 = np.clip(np.ceil(gx.max(1)).astype(np.int64), 0, self.nx - 1)
            j0 = np.clip(np.floor(gz.min(1)).astype(np.int64), 0, self.nz - 1)
            j1 = np.clip(np.ceil(gz.max(1)).astype(np.int64), 0, self.nz - 1)
            wi, wj = i1 - i0 + 1, j1 - j0 + 1
            cnt = wi * wj
            big = cnt > 40000  # a triangle spanning the whole map: skip (a back-side cap)
            cnt[big] = 0
            k = np.repeat(np.arange(len(t)), cnt)
            if len(k) == 0:
                continue
            start = np.repeat(np.cumsum(cnt) - cnt, cnt)
            local = np.arange(len(k)) - start
            ci = i0[k] + local % wi[k]
            cj = j0[k] + local // wi[k]
            px, pz = ci.astype(float), cj.astype(float)
            ax, az = gx[k, 0], gz[k, 0]
            bx, bz = gx[k, 1], gz[k, 1]
            qx, qz = gx[k, 2], gz[k, 2]
            den = (bz - qz) * (ax - qx) + (qx - bx) * (az - qz)
            ok = np.abs(den) > 1e-12
            den = np.where(ok, den, 1.0)
            l1 = ((bz - qz) * (px - qx) + (qx - bx) * (pz - qz)) / den
            l2 = ((qz - az) * (px - qx) + (ax - qx) * (pz - qz)) / den
            l3 = 1.0 - l1 - l2
            eps = -1e-9
            inside = ok & (l1 >= eps) & (l2 >= eps) & (l3 >= eps)
            y = l1 * P[k, 0, 1] + l2 * P[k, 1, 1] + l3 * P[k, 2, 1]
            ci, cj, y, k = ci[inside], cj[inside], y[inside], k[inside]
            if not len(k):
                continue
            flat = cj * self.nx + ci
            order = np.lexsort((y, flat))
            flat, y, k = flat[order], y[order], k[order]
            first = np.r_[True, flat[1:] != flat[:-1]]
            flat, y, k = flat[first], y[first], k[first]
            cur = self.depth.ravel()
            better = y < cur[flat]
            cur[flat[better]] = y[better]
            self.tri.ravel()[flat[better]] = t[k[better]]

    def index(self, x, z):
        i = np.clip(np.round((np.asarray(x) - self.x0) / self.cell).astype(np.int64), 0, self.nx - 1)
        j = np.clip(np.round((np.asarray(z) - self.z0) / self.cell).astype(np.int64), 0, self.nz - 1)
        return j, i

    def y(self, x, z):
        """Front-most depth at (x, z) (inf where no surface)."""
        j, i = self.index(x, z)
        return self.depth[j, i]

    def row(self, z):
        """(xs, ys) along the horizontal line at height z."""
        j, _ = self.index(0.0, z)
        return self.x0 + np.arange(self.nx) * self.cell, self.depth[j]

    def column(self, x):
        """(zs, ys) along the vertical line at x."""
        _, i = self.index(x, 0.0)
        return self.z0 + np.arange(self.nz) * self.cell, self.depth[:, i]

    def vertex_at(self, x, z):
        """Nearest mesh vertex to the front surface point at (x, z), or -1 if nothing is there."""
        j, i = self.index(x, z)
        t = self.tri[j, i]
        if t < 0:
            return -1
        p = np.array([x, self.depth[j, i], z])
        c = self.tris[t]
        return int(c[np.argmin(np.linalg.norm(self.Q[c] - p, axis=1))])
