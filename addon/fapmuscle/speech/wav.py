"""WAV files: write the synthesiser's samples (16-bit PCM), read a recording as mono floats.

Reading parses the RIFF chunks itself rather than through `wave`, which refuses the
WAVE_FORMAT_EXTENSIBLE header that 24-bit and multichannel recordings carry, and float samples.
"""

import struct
import wave
from typing import NamedTuple

import numpy as np

from ..errors import FapmuscleError

_PCM, _FLOAT, _EXTENSIBLE = 1, 3, 0xFFFE
_ENCODINGS = {2: "ADPCM", 6: "A-law", 7: "mu-law", 0x11: "IMA ADPCM", 0x55: "MP3"}
_FMT_SIZE = 16  # format tag, channels, rate, byte rate, block align, bits per sample
_EXTENSIBLE_SUBFORMAT = 24  # offset of the sub-format GUID, whose first two bytes are the tag
_INT_TYPES = {1: "u1", 2: "<i2", 4: "<i4"}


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


def _chunks(data):
    """{chunk id: bytes} of a RIFF WAVE file; a chunk cut short by the file's end keeps what is
    there (a recorder that stopped before writing the sizes)."""
    chunks, at = {}, 12
    while at + 8 <= len(data):
        cid, size = struct.unpack_from("<4sI", data, at)
        chunks.setdefault(cid, data[at + 8:at + 8 + size])
        at += 8 + size + (size & 1)
    return chunks


def _decode(path, fmt, raw):
    tag, channels, rate, _, block, bits = struct.unpack_from("<HHIIHH", fmt)
    if tag == _EXTENSIBLE and len(fmt) >= _EXTENSIBLE_SUBFORMAT + 2:
        tag = struct.unpack_from("<H", fmt, _EXTENSIBLE_SUBFORMAT)[0]
    if tag not in (_PCM, _FLOAT):
        name = _ENCODINGS.get(tag, f"format {tag}")
        raise FapmuscleError(f"{path}: {name} encoding; write it as PCM")
    width = (bits + 7) // 8
    if channels == 0 or rate == 0 or block != channels * width:
        raise FapmuscleError(f"{path}: a broken WAV header ({channels} channels, {rate} Hz, "
                             f"{bits}-bit)")
    raw = raw[:len(raw) // block * block]
    if tag == _FLOAT:
        if width not in (4, 8):
            raise FapmuscleError(f"{path}: {bits}-bit float samples; write 32-bit float or PCM")
        data = np.nan_to_num(np.frombuffer(raw, dtype=f"<f{width}").astype(np.float64))
        data = np.clip(data, -1.0, 1.0)
    elif width == 3:  # 24-bit: widen each sample to 32 bits, the low byte zero
        b = np.frombuffer(raw, dtype=np.uint8).reshape(-1, 3)
        data = np.pad(b, ((0, 0), (1, 0))).view("<i4")[:, 0] / 2.0 ** 31
    elif width in _INT_TYPES:
        data = np.frombuffer(raw, dtype=_INT_TYPES[width]).astype(np.float64)
        data = (data - 128.0) / 128.0 if width == 1 else data / 2.0 ** (8 * width - 1)
    else:
        raise FapmuscleError(f"{path}: {bits}-bit samples; write it as 16-bit PCM")
    return data.reshape(-1, channels).mean(axis=1), rate


def read(path):
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as exc:
        raise FapmuscleError(f"{path}: {exc.strerror or exc}") from exc
    if len(data) < 12 or data[:4] != b"RIFF" or data[8:12] != b"WAVE":
        raise FapmuscleError(f"{path}: not a PCM WAV file (no RIFF WAVE header)")
    chunks = _chunks(data)
    fmt = chunks.get(b"fmt ")
    if fmt is None or len(fmt) < _FMT_SIZE or b"data" not in chunks:
        raise FapmuscleError(f"{path}: not a PCM WAV file (no format or data chunk)")
    samples, rate = _decode(path, fmt, chunks[b"data"])
    if len(samples) == 0:
        raise FapmuscleError(f"{path}: the WAV holds no samples")
    return Audio(samples, rate)
