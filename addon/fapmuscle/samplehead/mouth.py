"""The mouth cavity: a tube from the slit back into the head, closed at the back.

The lower lip's rolled edge runs straight on into the cavity floor; the cavity roof's front edge
is tucked just behind the upper lip's edge and stays free, so the mouth's boundary loop runs
along the upper lip edge and back along the roof edge (corners shared), and the skin stays one
piece with the cavity."""

import numpy as np

from .interp import pchip, smoothstep

DEPTH = 0.062
TAU = [0.0, 0.06, 0.12, 0.35, 0.8, 1.0]
HALF_HEIGHT = [0.0, 0.009, 0.014, 0.019, 0.018, 0.010]
TAU_W = [0.0, 0.1, 0.4, 0.8, 1.0]
HALF_WIDTH_ADD = [0.0, 0.0025, 0.0065, 0.002, -0.010]
FLOOR_BLEND = 0.12


def ring_taus(spacing):
    """Depths (0..1) of the cavity's rings for a grid spacing; denser behind the lips, where the
    cavity opens up quickly around the teeth."""
    return taus(max(4, int(round(DEPTH * 1.25 / spacing))))


def taus(k):
    return (np.arange(1, k + 1) / k) ** 1.7


def cavity_rings(front, sign, taus, half_width):
    """front: (M, 3) ring 0 (the slit loop, roof edge included); sign: (M,) +1 roof, -1 floor,
    0 corners. Returns (K, M, 3) rings and the cap's centre (3,)."""
    xi = np.clip(front[:, 0] / half_width, -1, 1)
    zm = front[sign == 0, 2].mean()
    y0 = front[:, 1]
    rings = []
    for t in taus:
        w = half_width + pchip(TAU_W, HALF_WIDTH_ADD, t)
        h = pchip(TAU, HALF_HEIGHT, t)
        zc = zm - 0.004 * min(1.0, t / 0.4)
        p = np.empty_like(front)
        p[:, 0] = xi * w
        p[:, 1] = y0 + DEPTH * t
        p[:, 2] = zc + sign * h * np.clip(1 - xi * xi, 0, 1) ** 0.35
        # The floor leaves the lower lip's edge at the lip's own height (not at the corners',
        # which would hang a wall behind a lip that dips in the middle) and reaches the
        # cavity's shape by FLOOR_BLEND.
        b = smoothstep(0.0, FLOOR_BLEND, t)
        p[:, 2] = np.where(sign < 0, (1 - b) * front[:, 2] + b * p[:, 2], p[:, 2])
        rings.append(p)
    rings = np.array(rings)
    centre = np.array([0.0, y0.mean() + DEPTH * 1.03, zm - 0.006])
    return rings, centre


def roof_edge(upper_lip_edge):
    """The roof's free front edge: behind and above the upper lip's edge."""
    return upper_lip_edge + np.array([0.0, 0.0035, 0.0025])
