"""The physical bounds of the per-region constants a fit may choose: the one table of them.

The springs are dimensionless (k / L^2, docs/model.md "The energy") and are weighed against the
muscles' data term, so a tenth to ten times the core's defaults spans a skin from slack to
nearly rigid. In vivo skin is stretched over the face (pre-strain up to about 20%), never
compressed at rest, hence a rest scale in [0.8, 1]. A muscle gain of 0 freezes its region (the
core's own switch, not a strength), so gains stay between a quarter and two and a half."""

import numpy as np

from ..errors import FapmuscleError

BOUNDS = {  # key -> (lowest, highest)
    "k_s": (0.1, 10.0),
    "k_d": (0.05, 5.0),
    "k_b": (0.02, 2.0),
    "rest_scale": (0.8, 1.0),
    "muscle_gain": (0.25, 2.5),
}
KEYS = tuple(BOUNDS)
LOG_KEYS = ("k_s", "k_d", "k_b", "muscle_gain")  # fitted as logarithms: factors, not offsets


def clip(key, value):
    lo, hi = BOUNDS[key]
    return float(np.clip(value, lo, hi))


def check(regions):
    """Raise FapmuscleError naming the first region value outside its bounds."""
    for region, values in regions.items():
        for key, value in values.items():
            lo, hi = BOUNDS[key]
            if not lo <= value <= hi:
                raise FapmuscleError(f"region {region}: {key} = {value:g} is outside its "
                                     f"physical bounds [{lo:g}, {hi:g}]")
