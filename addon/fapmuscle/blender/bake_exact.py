"""Bake mode "exact" (and every separate part in both modes): the per-frame solved shapes stored
as a small shape-key basis, the truncated SVD of the per-frame displacements computed in the core
to a stated per-vertex error bound, with the coefficients keyed per frame."""

import numpy as np

from ..core import _core
from .bake_basis import KeySet


class Displacements:
    """Per-frame displacements of one mesh (frames, N, 3), float32 (the SVD's input)."""

    def __init__(self, frames, neutral):
        self.neutral = neutral
        self.data = np.empty((frames,) + neutral.shape, dtype=np.float32)

    def put(self, frame, positions):
        self.data[frame] = positions - self.neutral


def svd_keys(disp, bound, max_shapes, prefix="fap:svd"):
    """(KeySet, stats) from Displacements: the smallest basis keeping every vertex of every frame
    within `bound` (mesh units) of the solve, at most max_shapes shapes."""
    res = _core.svd_basis(disp.data, float(bound), int(max_shapes))
    k = int(res["rank"])
    names = [f"{prefix}:{i:03d}" for i in range(k)]
    stats = dict(max_error=float(res["max_error"]), mean_error=float(res["mean_error"]),
                 bound=float(bound), guaranteed_bound=float(res["guaranteed_bound"]),
                 bound_met=bool(res["bound_met"]), rank=k)
    return KeySet(names, res["basis"], np.asarray(res["coeffs"]).reshape(len(disp.data), k)), stats
