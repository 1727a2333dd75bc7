"""A generated take of any length, for long-take benchmarks and tests: every low-level FAP
moves gently and continuously, tens of units as captured dialogue does, so that no two frames
are alike and the bake's basis has to cover a rich motion space."""

import numpy as np

from ..core import _core
from ..fap_names import FIRST_LOW_LEVEL, NUM_FAPS, zeros

AMPLITUDE = (10.0, 50.0)  # units (FAPU multiples), drawn per FAP
FREQUENCY = (0.1, 1.2)  # Hz, drawn per wave: from slow drifts to syllable rate
WAVES = 2  # sines summed per FAP


def take_values(frames, fps=25.0, seed=0):
    """(frames, NUM_FAPS) FAP values (column i = FAP i+1), deterministic for a seed. One-sided FAPs
    (range starting at 0) move within [0, amplitude]; the others about 0."""
    rng = np.random.default_rng(seed)
    t = np.arange(frames)[:, None] / fps
    values = zeros(frames)
    table = {f["number"]: f for f in _core.fap_table()}
    for number in range(FIRST_LOW_LEVEL, NUM_FAPS + 1):  # the high-level viseme, expression: off
        amp = rng.uniform(*AMPLITUDE)
        freq = rng.uniform(*FREQUENCY, size=WAVES)
        phase = rng.uniform(0.0, 2.0 * np.pi, size=WAVES)
        wave = np.sin(2.0 * np.pi * freq * t + phase).mean(axis=1)
        one_sided = table[number]["range"][0] >= 0
        values[:, number - 1] = np.round(amp * (0.5 * (1.0 + wave) if one_sided else wave))
    return values


def take_track(frames, fps=25.0, seed=0, name="take.fap"):
    """The generated take as a _core.FapTrack."""
    return _core.FapTrack(fps, take_values(frames, fps, seed), name=name)
