"""The WAV reader takes the PCM and float WAVs recorders write (16/24/32-bit, the extensible
header, stereo) as the same samples, and names what it cannot read."""
import struct

import numpy as np
import pytest

from fapmuscle.errors import FapmuscleError
from fapmuscle.speech import wav

RATE = 16000
SIGNAL = 0.5 * np.sin(np.linspace(0, 200 * np.pi, RATE))  # 1 s in -0.5..0.5


def riff(path, tag, bits, frames, channels=1, extensible=False):
    """A WAV of `frames` (bytes) with format `tag`; extensible: WAVE_FORMAT_EXTENSIBLE."""
    block = channels * bits // 8
    fmt = struct.pack("<HHIIHH", 0xFFFE if extensible else tag, channels, RATE, RATE * block,
                      block, bits)
    if extensible:  # cbSize, valid bits, channel mask, sub-format GUID (its tag first)
        fmt += struct.pack("<HHI", 22, bits, 0) + struct.pack("<H", tag) + bytes(14)
    body = b"WAVE" + b"fmt " + struct.pack("<I", len(fmt)) + fmt + b"data" + \
        struct.pack("<I", len(frames)) + frames
    path.write_bytes(b"RIFF" + struct.pack("<I", len(body)) + body)
    return path


def ints(x, bits):
    scaled = np.rint(x * (2 ** (bits - 1) - 1)).astype(np.int64)
    if bits == 24:
        return b"".join(int(v).to_bytes(3, "little", signed=True) for v in scaled)
    return scaled.astype(f"<i{bits // 8}").tobytes()


@pytest.mark.parametrize("tag, bits, extensible, frames", [
    (1, 16, False, ints(SIGNAL, 16)),
    (1, 24, True, ints(SIGNAL, 24)),
    (1, 24, False, ints(SIGNAL, 24)),
    (1, 32, True, ints(SIGNAL, 32)),
    (3, 32, False, SIGNAL.astype("<f4").tobytes()),
    (3, 64, True, SIGNAL.astype("<f8").tobytes()),
])
def test_pcm_and_float_read_as_the_same_samples(tmp_path, tag, bits, extensible, frames):
    audio = wav.read(riff(tmp_path / "x.wav", tag, bits, frames, extensible=extensible))
    assert audio.rate == RATE and np.abs(audio.samples - SIGNAL).max() < 1e-4


def test_stereo_is_mixed_to_mono(tmp_path):
    both = np.stack([SIGNAL, -SIGNAL / 2], axis=1).ravel()
    audio = wav.read(riff(tmp_path / "s.wav", 1, 16, ints(both, 16), channels=2))
    assert np.abs(audio.samples - SIGNAL / 4).max() < 1e-4


@pytest.mark.parametrize("make, message", [
    (lambda p: riff(p, 6, 8, bytes(100)), "A-law encoding; write it as PCM"),
    (lambda p: riff(p, 1, 16, b""), "holds no samples"),
    (lambda p: p.write_bytes(b"RIFF\0\0\0\0WAVEjunk"), "no format or data chunk"),
    (lambda p: p.write_text("not audio at all\n"), "not a PCM WAV file"),
    (lambda p: p.mkdir(), "Is a directory"),
])
def test_what_cannot_be_read_is_named(tmp_path, make, message):
    path = tmp_path / "bad.wav"
    make(path)
    with pytest.raises(FapmuscleError, match=message):
        wav.read(path)
