"""FAPs by name, from the core's one table (`_core.fap_table()`), so code says
`NUMBER["open_jaw"]`, never 3, and `zeros()`, never np.zeros(68)."""

import numpy as np

from .core import _core

TABLE = _core.fap_table()
NUM_FAPS = _core.NUM_FAPS
NUMBER = {f["name"]: f["number"] for f in TABLE}
NAME = {f["number"]: f["name"] for f in TABLE}
# FAPs 1 and 2 are the high-level viseme and expression; the low-level ones follow.
FIRST_LOW_LEVEL = min(f["number"] for f in TABLE if f["kind"] != "high_level")


def index(name):
    """The column of FAP `name` in an array of NUM_FAPS values (index i holds FAP i+1)."""
    return NUMBER[name] - 1


def zeros(*leading):
    """float64 zeros of shape (*leading, NUM_FAPS): FAP values, all neutral."""
    return np.zeros((*leading, NUM_FAPS))
