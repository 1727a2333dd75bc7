"""Bake mode "exact" (and every separate part in both modes): the per-frame solved shapes stored
as a small shape-key basis. The core builds it while the frames are solved (StreamingBasis), each
frame measured against the stated per-vertex error bound when it is added, so no frame is kept:
memory stays flat however long the take."""

import numpy as np

from ..core import _core
from .bake_basis import KeySet

# Frames the core analyses together: more frames give fewer shapes (each direction serves more of
# the take) but cost 12 bytes per vertex per frame, so dense heads get fewer.
CHUNK_BYTES = 256 << 20
CHUNK_FRAMES = (64, 512)


def chunk_frames(vertices):
    """Frames per analysed chunk for a mesh of `vertices`, within CHUNK_BYTES."""
    return int(np.clip(CHUNK_BYTES // (12 * max(vertices, 1)), *CHUNK_FRAMES))


class ExactShapes:
    """The exact basis of one mesh, fed frame by frame in take order."""

    def __init__(self, neutral, bound, max_shapes):
        self.neutral = np.asarray(neutral, dtype=np.float64)
        self.bound = float(bound)
        self.max_shapes = int(max_shapes)
        self._builder = _core.StreamingBasis(len(self.neutral), self.bound, self.max_shapes,
                                             chunk_frames(len(self.neutral)))

    def put(self, positions):
        """The next frames' solved positions (k, N, 3)."""
        self._builder.add((np.asarray(positions) - self.neutral).astype(np.float32))

    @property
    def frames(self):
        return self._builder.frames

    def keys(self, prefix="fap:svd"):
        """(KeySet, stats): every frame within the bound (mesh units), at most max_shapes shapes
        (stats say bound_met = False when it stopped short, and capped = True when max_shapes is
        what stopped it)."""
        res = self._builder.finish()
        k = int(res["rank"])
        names = [f"{prefix}:{i:03d}" for i in range(k)]
        stats = dict(max_error=float(res["max_error"]), mean_error=float(res["mean_error"]),
                     bound=self.bound, guaranteed_bound=float(res["guaranteed_bound"]),
                     bound_met=bool(res["bound_met"]), rank=k, capped=bool(res["capped"]),
                     max_shapes=self.max_shapes)
        coeffs = np.asarray(res["coeffs"]).reshape(self.frames, k)
        return KeySet(names, res["basis"], coeffs), stats
