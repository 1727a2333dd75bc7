"""The fitted constants as one vector: a (region, key) per entry, logarithms of the springs and
gains (a fit moves them by factors) and the rest scale in units of REST_SCALE_UNIT, so that one
unit of every entry is a comparable change and one damping and prior serve them all."""

import numpy as np

from .bounds import BOUNDS, LOG_KEYS

REST_SCALE_UNIT = 0.2  # a rest scale change of this much is one unit of the vector


def _to(key, value):
    return np.log(value) if key in LOG_KEYS else (value - 1.0) / REST_SCALE_UNIT


def _from(key, x):
    return float(np.exp(x)) if key in LOG_KEYS else float(1.0 + x * REST_SCALE_UNIT)


class Parameters:
    """entries: [(region, key)]; base: {region: {key: value}} holding every value not fitted."""

    def __init__(self, entries, base):
        self.entries = list(entries)
        self.base = {r: dict(v) for r, v in base.items()}

    def __len__(self):
        return len(self.entries)

    def vector(self, regions=None):
        regions = regions or self.base
        return np.array([_to(k, regions[r][k]) for r, k in self.entries])

    def regions(self, x):
        """{region: {key: value}}: the base with the entries set from `x`."""
        out = {r: dict(v) for r, v in self.base.items()}
        for (r, k), xi in zip(self.entries, x):
            out[r][k] = _from(k, xi)
        return out

    def bounds(self):
        lo = np.array([_to(k, BOUNDS[k][0]) for _, k in self.entries])
        hi = np.array([_to(k, BOUNDS[k][1]) for _, k in self.entries])
        return lo, hi
