"""16-bit PCM WAV files: write the synthesiser's samples, read a recording as mono floats."""

import wave
from typing import NamedTuple

import numpy as np

from ..errors import FapmuscleError

_SAMPLE_WIDTHS = {1: np.uint8, 2: np.int16, 4: np.int32}


class Audio(NamedTuple):
    samples: np.ndarray  # float64 mono in -1..1
    rate: int

    @property
    def duration(self):
        return len(self.samples) / self.rate


def write(path, samples, rate):
    try:
        # Open the file first: wave.open(name) that fails leaves a half-made writer behind.
        with open(path, "wb") as f, wave.open(f, "wb") as w:
            w.setnchannels(1)
            w.setsampwidth(2)
            w.setframerate(rate)
            w.writeframes(np.asarray(samples, dtype="<i2").tobytes())
    except OSError as exc:
        raise FapmuscleError(f"{path}: {exc.strerror or exc}") from exc


def read(path):
    try:
        with wave.open(str(path), "rb") as w:
            width, channels, rate = w.getsampwidth(), w.getnchannels(), w.getframerate()
            raw = w.readframes(w.getnframes())
    except FileNotFoundError as exc:
        raise FapmuscleError(f"{path}: no such file") from exc
    except (wave.Error, EOFError) as exc:
        reason = f" ({exc})" if str(exc) else ""
        raise FapmuscleError(f"{path}: not a PCM WAV file{reason}") from exc
    if width not in _SAMPLE_WIDTHS:
        raise FapmuscleError(f"{path}: {8 * width}-bit samples; write it as 16-bit PCM")
    data = np.frombuffer(raw, dtype=_SAMPLE_WIDTHS[width]).astype(np.float64)
    if width == 1:
        data -= 128.0
    data /= float(2 ** (8 * width - 1))
    if channels > 1:
        data = data[: len(data) // channels * channels].reshape(-1, channels).mean(axis=1)
    if len(data) == 0:
        raise FapmuscleError(f"{path}: the WAV holds no samples")
    return Audio(data, rate)
