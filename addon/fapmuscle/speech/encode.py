"""Viseme weights -> a FapTrack of FAP 1 every frame: the two strongest visemes and their blend.

No low-level lip FAPs: with the bilabial's dominance (coarticulation.py) its share of a closure
frame is at least 60/63, which already brings the inner lips within 0.007-0.015 MNS0 on the
sample head; a seal on FAPs 4/5 pushed them through each other instead (0.015-0.027 apart).
"""

import numpy as np

from .coarticulation import BILABIAL

BLEND_MAX = 63


def viseme_pairs(weights):
    """(frames, 3) select1, select2, blend: the two largest weights, blend the weight of
    select1 in 0..63 (MPEG-4's convention, as the rig reads it)."""
    order = np.argsort(-weights, axis=1, kind="stable")
    first, second = order[:, 0], order[:, 1]
    rows = np.arange(len(weights))
    w1, w2 = weights[rows, first], weights[rows, second]
    blend = np.rint(BLEND_MAX * w1 / np.maximum(w1 + w2, 1e-12))
    second = np.where(blend >= BLEND_MAX, first, second)  # one viseme alone: (v, v, 63)
    return np.stack([first, second, blend], axis=1).astype(np.float64)


def bilabial_share(pairs):
    """The share of FAP 1 that is the bilabial viseme, per frame, from the encoded pairs."""
    s1, s2, blend = pairs[:, 0], pairs[:, 1], pairs[:, 2] / BLEND_MAX
    return np.where(s1 == BILABIAL, blend, 0.0) + np.where(s2 == BILABIAL, 1.0 - blend, 0.0)


def to_track(core, weights, fps, name):
    frames = len(weights)
    mask = np.zeros((frames, core.NUM_FAPS), dtype=bool)
    mask[:, 0] = True
    return core.FapTrack(fps, np.zeros((frames, core.NUM_FAPS)), mask=mask,
                         viseme=viseme_pairs(weights), name=name)
