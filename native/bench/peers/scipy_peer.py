"""The frame with scipy.sparse: FrameProblem, with K over the free vertices factored once
(SuperLU in its symmetric mode, minimum-degree ordering of K) and direct solves, the three
coordinates in one call, per global step."""

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.linalg import splu

from .problem import Peer


class ScipyPeer(Peer):
    def __init__(self, problem):
        super().__init__(problem)
        p = problem
        free = np.flatnonzero(p.free)
        index = np.full(p.n, -1)
        index[free] = np.arange(len(free))
        i, j = index[p.I], index[p.J]
        # K = sum w (e_i - e_j)(e_i - e_j)^T + M, kept where both ends are free.
        both = (i >= 0) & (j >= 0)
        rows = np.concatenate([i[i >= 0], j[j >= 0], i[both], j[both], np.arange(len(free))])
        cols = np.concatenate([i[i >= 0], j[j >= 0], j[both], i[both], np.arange(len(free))])
        vals = np.concatenate([p.w[i >= 0], p.w[j >= 0], -p.w[both], -p.w[both], p.mass[free]])
        k = coo_matrix((vals, (rows, cols)), shape=(len(free),) * 2).tocsc()
        self.lu = splu(k, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                       options={"SymmetricMode": True})
        self.free_rows = free

    def global_step(self, x, g):
        """x + K^-1 g over the free vertices (g is the residual at x)."""
        y = x.copy()
        y[self.free_rows] += self.lu.solve(g[self.free_rows])
        return y
