"""Onsets refined to the sound (a stop at its release, a sound after a pause at its onset), and
zero-length espeak phonemes merged into the segment before them."""
import numpy as np
import pytest

from fapmuscle.speech import onsets, segments
from fapmuscle.speech.aligner import PhoneTime, RATE
from speech_strip import pick


def signal(*parts):
    """(seconds, amplitude) parts of seeded noise: amplitude 0 is digital silence."""
    rng = np.random.default_rng(1)
    return np.concatenate([rng.normal(0, a, int(s * RATE)) if a else np.zeros(int(s * RATE))
                           for s, a in parts]).astype(np.int16)


def test_a_voiceless_stop_starts_at_its_release():
    audio = signal((0.2, 3000), (0.045, 0), (0.1, 2000))  # vowel, closure, burst
    # The recogniser's stop opens at the closure, 45 ms before the burst.
    phones = [PhoneTime(0, 0.0, 0.2, 0.0), PhoneTime(1, 0.2, 0.345, 0.0)]
    out = onsets.refine(phones, ["AA", "P"], audio, RATE)
    assert out[1].start == pytest.approx(0.245, abs=0.002) and out[0].end == out[1].start


def test_a_voiced_stop_moves_only_where_silence_opens_it():
    audio = signal((0.2, 3000), (0.05, 300), (0.02, 0), (0.1, 2000))  # voice bar, then a gap
    phones = [PhoneTime(0, 0.0, 0.2, 0.0), PhoneTime(1, 0.2, 0.37, 0.0)]
    assert onsets.refine(phones, ["AA", "B"], audio, RATE)[1].start == 0.2


def test_a_sound_after_a_pause_starts_at_its_onset():
    audio = signal((0.3, 0), (0.2, 2000))
    # The silence model took the first 80 ms of the sound.
    phones = [PhoneTime(0, 0.0, 0.38, 0.0), PhoneTime(1, 0.38, 0.5, 0.0)]
    out = onsets.refine(phones, ["SIL", "M"], audio, RATE)
    assert out[1].start == pytest.approx(0.3, abs=0.002) and out[0].end == out[1].start


def test_zero_length_phonemes_are_merged_not_dropped():
    segs = segments.from_starts([("ɛ", 0.0), ("l", 0.1), ("z", 0.1), ("", 0.2), ("", 0.2)], 0.3)
    assert [(s.symbol, s.merged) for s in segs.items] == [("ɛ", ("l",)), ("z", ()), ("", ())]


def test_the_strip_picks_one_frame_per_viseme_change():
    ph = [{"symbol": s, "start": a, "end": b, "viseme": v} for s, a, b, v in
          [("", 0, 0.1, 0), ("m", 0.1, 0.2, 1), ("b", 0.2, 0.3, 1), ("a", 0.3, 0.5, 10)]]
    assert pick(ph, 25, 12) == [(4, "m"), (10, "a")]


def test_a_stop_keeps_its_closure_when_asked():
    audio = signal((0.2, 3000), (0.045, 0), (0.1, 2000))
    phones = [PhoneTime(0, 0.0, 0.2, 0.0), PhoneTime(1, 0.2, 0.345, 0.0)]
    out = onsets.refine(phones, ["AA", "P"], audio, RATE, stops_at_release=False)
    assert out == phones
