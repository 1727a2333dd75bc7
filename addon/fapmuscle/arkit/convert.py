"""ARKit weights <-> FAP values through the one table (no bpy).

Forward: each FAP moves its own feature point along its own axis, so the FAP frame that best
reproduces (least squares) a blend of shapes is the weighted sum of their FAP values, and with the
FAP ranges as bounds, that sum clamped: where shapes overlap on a FAP, their motions add up to the
range's end and no further.

Backward: per frame, the 52 weights in 0..1 that best reproduce the frame's FAPs, a bounded least
squares (scipy's nnls, or lsq_linear where a weight would pass 1). Each FAP's row is scaled by
the largest value a shape gives it, so eyeball angles in AU weigh no more than lip heights in
MNS. The 52 shapes span fewer FAP dimensions than 52 (mouthLeft is minus mouthRight, eyeLookUp
minus eyeLookDown, ...), so a small ridge picks, among the weights that fit equally, the
smallest: the antagonist that is not moving stays at 0, as in a capture."""

import numpy as np
from scipy.optimize import lsq_linear, nnls

from ..core import _core
from . import table

RIDGE = 1e-3  # weight of ||w||^2 against the scaled FAP residual: only breaks ties
WEIGHT_BOUNDS = (0.0, 1.0)
_INFO = _core.fap_table()  # FAP i+1 at index i
RANGE_LO = np.array([f["range"][0] if f["kind"] != "high_level" else 0 for f in _INFO], float)
RANGE_HI = np.array([f["range"][1] if f["kind"] != "high_level" else 0 for f in _INFO], float)
BASIS = np.stack([table.fap_vector(n) for n in table.NAMES], axis=1)  # (68, 52)
_SCALE = np.abs(BASIS).max(axis=1)
SHAPE_FAPS = np.flatnonzero(_SCALE > 0) + 1  # the FAP numbers some shape moves
_ROWS = SHAPE_FAPS - 1
_SYSTEM = np.vstack([BASIS[_ROWS] / _SCALE[_ROWS, None], RIDGE * np.eye(len(table.NAMES))])


def weights_to_faps(weights):
    """(F, 68) FAP values in FAPU from (F, 52) weights in table.NAMES order, within the ranges."""
    w = np.atleast_2d(np.asarray(weights, dtype=np.float64))
    return np.clip(w @ BASIS.T, RANGE_LO, RANGE_HI)


def faps_to_weights(faps):
    """(F, 52) weights in 0..1 fitted to (F, 68) FAP values, and (F,) each frame's RMS residual
    over the shapes' FAPs in the scaled units (1 = a whole shape's largest FAP value)."""
    f = np.atleast_2d(np.asarray(faps, dtype=np.float64))
    weights = np.empty((len(f), len(table.NAMES)))
    residual = np.empty(len(f))
    zeros = np.zeros(len(table.NAMES))
    for i, frame in enumerate(f):
        b = np.concatenate([frame[_ROWS] / _SCALE[_ROWS], zeros])
        w = nnls(_SYSTEM, b)[0]  # the active-set solver is fast; the upper bound rarely binds
        weights[i] = w if w.max(initial=0) <= WEIGHT_BOUNDS[1] else \
            lsq_linear(_SYSTEM, b, bounds=WEIGHT_BOUNDS).x
        fit = BASIS[_ROWS] @ weights[i] / _SCALE[_ROWS]
        residual[i] = float(np.sqrt(np.mean((fit - b[:len(_ROWS)]) ** 2)))
    return weights, residual
