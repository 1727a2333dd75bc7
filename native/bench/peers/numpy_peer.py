"""The frame in pure numpy, as an expert would write it (FrameProblem, then this global step).

numpy has no sparse factorisation, so the global step K y = rhs is solved by conjugate gradients
with a Jacobi preconditioner, the three coordinates together, warm-started from the current
iterate and applying K by one np.bincount scatter per product.
"""

import numpy as np

from .problem import Peer, scatter3

# CG stops when the Jacobi step of its residual is this fraction of the outer tolerance: the
# core's direct solve is exact, so the inner error must stay below what the outer rule sees.
INNER_TOLERANCE = 1e-3
MAX_CG_STEPS = 5000


class NumpyPeer(Peer):
    def _apply_k(self, y):
        p = self.p
        d = p.w[:, None] * (y[p.I] - y[p.J])
        out = scatter3(p.spring_rows3, np.concatenate([d, -d]), p.n)
        out += p.mass[:, None] * y
        out[~p.free] = 0.0
        return out

    def global_step(self, x, g):
        """x + K^-1 g over the free vertices, by preconditioned CG (g is the residual at x)."""
        inv, limit2 = self.p.inv_kdiag, (INNER_TOLERANCE ** 2) * self.p.limit2
        y, res = x.copy(), g.copy()
        z = res * inv
        direction = z.copy()
        rz = (res * z).sum()
        for _ in range(MAX_CG_STEPS):
            if ((res * inv) ** 2).sum(axis=1).max() <= limit2:
                break
            kp = self._apply_k(direction)
            alpha = rz / (direction * kp).sum()
            y += alpha * direction
            res -= alpha * kp
            z = res * inv
            rz, rz_old = (res * z).sum(), rz
            direction = z + (rz / rz_old) * direction
        return y
