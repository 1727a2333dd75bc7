"""Viseme weights -> a FapTrack: FAP 1 (the two strongest visemes and their blend) every frame,
plus a lip seal on the inner and outer mid-lip FAPs while a bilabial closes.

The seal: FAP 1 can hold only two visemes, and a bilabial's share is rarely the full 63/63, so the
other viseme keeps the jaw a little open. The seal lowers the upper and raises the lower mid-lip
in proportion to that missing share, only near closure (a smoothstep on the bilabial's share).
"""

import numpy as np

from .coarticulation import BILABIAL

BLEND_MAX = 63
# MNS units per lip, per unit of share the bilabial misses; from the sample head, where a 'p'
# at 60/63 beside 'a' leaves the inner lips 0.036 MNS0 apart.
SEAL_PER_MISSING_SHARE = 380.0
SEAL_GATE = (0.75, 1.0)  # the bilabial's share over which the seal fades in
SEAL_FAPS = (4, 5, 51, 52)  # lower_t_midlip, raise_b_midlip and their outer-lip counterparts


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


def _smoothstep(x, lo, hi):
    t = np.clip((x - lo) / (hi - lo), 0.0, 1.0)
    return t * t * (3 - 2 * t)


def lip_seal(pairs):
    """(frames,) MNS units for each lip toward the other."""
    share = bilabial_share(pairs)
    return SEAL_PER_MISSING_SHARE * (1.0 - share) * _smoothstep(share, *SEAL_GATE)


def to_track(core, weights, fps, name):
    pairs = viseme_pairs(weights)
    frames = len(weights)
    values = np.zeros((frames, core.NUM_FAPS))
    mask = np.zeros((frames, core.NUM_FAPS), dtype=bool)
    mask[:, 0] = True
    seal = lip_seal(pairs)
    for fap in SEAL_FAPS:
        values[:, fap - 1] = np.round(seal, 1)
        mask[:, fap - 1] = True
    return core.FapTrack(fps, values, mask=mask, viseme=pairs, name=name)
