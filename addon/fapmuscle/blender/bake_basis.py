"""Bake mode "FAP basis": one shape per FAP used (and per viseme / expression used), each the
core's solve for that FAP alone at its largest value in the track, keyed with value/largest so the
linear mix reproduces the track; then the mix is measured against the exact per-frame solve."""

import numpy as np

from ..core import _core
from ..fap_names import FIRST_LOW_LEVEL, NUM_FAPS, zeros

VISEME_NAMES = list(_core.VISEMES)
EXPRESSION_NAMES = list(_core.EXPRESSIONS)
MOVE_EPS = 1e-9  # relative to the head diagonal: a shape that moves nothing is not kept
_FAP_NAMES = {f["number"]: f["name"] for f in _core.fap_table()}


class KeySet:
    """Shapes to write as shape keys: names (K,), displacements (K, N, 3) in face axes and the
    keyed weights (frames, K)."""

    def __init__(self, names, shapes, weights):
        self.names = list(names)
        self.shapes = np.asarray(shapes, dtype=np.float64)
        self.weights = np.asarray(weights, dtype=np.float64)


def _viseme_weights(viseme):
    """(frames, 15) weight of each viseme: select1 gets blend/63, select2 1 - blend/63 (the
    core's convention, native/rig/high_level.h: a single Greta viseme is select1 == select2)."""
    n = len(viseme)
    w = np.zeros((n, len(VISEME_NAMES)))
    b = np.clip(viseme[:, 2] / 63.0, 0.0, 1.0)
    rows = np.arange(n)
    s1 = np.clip(viseme[:, 0].astype(int), 0, len(VISEME_NAMES) - 1)
    s2 = np.clip(viseme[:, 1].astype(int), 0, len(VISEME_NAMES) - 1)
    np.add.at(w, (rows, s1), b)
    np.add.at(w, (rows, s2), 1.0 - b)
    return w


def _expression_weights(expression):
    """(frames, 7) weight of each expression: intensity / 63 of select1 and of select2."""
    n = len(expression)
    w = np.zeros((n, len(EXPRESSION_NAMES)))
    rows = np.arange(n)
    for sel, inten in ((0, 1), (2, 3)):
        s = np.clip(expression[:, sel].astype(int), 0, len(EXPRESSION_NAMES) - 1)
        np.add.at(w, (rows, s), np.clip(expression[:, inten] / 63.0, 0.0, 1.0))
    return w


def plan(rig, values, mask, viseme, expression):
    """What the basis holds: [(key name, faps (NUM_FAPS,), viseme (3,), expression (4,), weights (F,))]
    one entry per FAP / viseme / expression the track uses. Each FAP's shape is solved alone, so
    it is weighted by the value its muscles get in the frame: the jaw's carry taken off."""
    n = len(values)
    values = rig.jaw_relative(values)
    zero_v, zero_e = np.zeros(3), np.zeros(4)
    out = []
    for i in range(FIRST_LOW_LEVEL - 1, NUM_FAPS):
        col = values[:, i]
        if not np.any(col != 0):
            continue
        peak = col[np.argmax(np.abs(col))]
        faps = zeros()
        faps[i] = peak
        out.append((f"fap:{_FAP_NAMES[i + 1]}", faps, zero_v, zero_e, col / peak))
    if mask[:, 0].any():
        w = _viseme_weights(viseme)
        for v in range(1, len(VISEME_NAMES)):  # viseme 0 is "none": the neutral face
            if np.any(w[:, v] > 0):
                out.append((f"fap:viseme:{VISEME_NAMES[v]}", zeros(),
                            np.array([v, v, 0.0]), zero_e, w[:, v]))
    if mask[:, 1].any():
        w = _expression_weights(expression)
        for e in range(1, len(EXPRESSION_NAMES)):  # expression 0 is neutral
            if np.any(w[:, e] > 0):
                out.append((f"fap:expression:{EXPRESSION_NAMES[e]}", zeros(), zero_v,
                            np.array([e, 63.0, 0, 0]), w[:, e]))
    assert all(len(p[4]) == n for p in out)
    return out


def shapes(rig, neutral, plan_rows, diag, n_frames):
    """Evaluate each planned shape alone on the skin: a KeySet (parts are baked from the exact
    per-frame solve, see bake_parts)."""
    names, disp, weights = [], [], []
    zero = zeros()
    for name, faps, vis, expr, w in plan_rows:
        rig.evaluate(zero)  # each shape solved from the neutral face, not from the previous one
        pos = rig.evaluate(faps, vis, expr)
        d = np.array(pos["skin"], dtype=np.float64) - neutral
        if np.abs(d).max(initial=0.0) <= MOVE_EPS * diag:
            continue  # this rig cannot show it (reported by unsupported_faps)
        names.append(name)
        disp.append(d)
        weights.append(w)
    return KeySet(names, np.array(disp).reshape(len(names), *neutral.shape),
                  np.array(weights).T.reshape(n_frames, len(names)))


def mix_error(exact_chunk, neutral, keyset, rows):
    """The core's vertex error of the linear mix against exact positions (chunk, N, 3) for the
    frames `rows` (a slice)."""
    return _core.mix_error(exact_chunk, neutral, keyset.shapes, keyset.weights[rows])
