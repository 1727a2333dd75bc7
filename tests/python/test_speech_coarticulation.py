"""Dominance blending: bilabials close, rounding anticipates, nothing jumps, onsets stay in sync."""
import numpy as np

from fapmuscle.speech import coarticulation as co, encode
from fapmuscle.speech.segments import Segment

FPS = 25


def seg(symbol, start, end, viseme, rounded=False):
    return Segment(symbol, start, end, viseme, rounded)


def line(*parts):
    """Back-to-back segments from (symbol, seconds, viseme, rounded) with 0.1 s of pause first."""
    out, t = [seg("", 0.0, 0.1, 0)], 0.1
    for symbol, length, viseme, *rounded in parts:
        out.append(seg(symbol, t, t + length, viseme, bool(rounded and rounded[0])))
        t += length
    out.append(seg("", t, t + 0.2, 0))
    return out


def frames(segments):
    return np.arange(int(segments[-1].end * FPS) + 1) / FPS


def test_short_bilabial_between_open_vowels_has_a_closed_frame():
    for offset in np.linspace(0, 0.04, 9):  # the closure anywhere between two frames
        segs = line(("a", 0.2 + offset, 10), ("p", 0.03, 1), ("a", 0.2, 10))
        pairs = encode.viseme_pairs(co.viseme_weights(segs, frames(segs)))
        assert encode.bilabial_share(pairs).max() >= 60 / 63, offset


def test_rounded_vowel_anticipates_and_unrounded_does_not():
    times = np.arange(0, 1.0, 0.001)
    for viseme, rounded in ((14, True), (12, False)):
        segs = line(("s", 0.2, 7), ("v", 0.2, viseme, rounded))
        onset = segs[2].start
        w = co.viseme_weights(segs, times)[:, viseme]
        early = w[np.searchsorted(times, onset - 0.08)]
        assert (early > 0.25) == rounded, (viseme, early)


def test_weights_are_continuous():
    segs = line(("a", 0.15, 10), ("b", 0.04, 1), ("u", 0.12, 14, True), ("s", 0.1, 7),
                ("i", 0.1, 12))
    times = np.arange(0, segs[-1].end, 1e-4)
    w = co.viseme_weights(segs, times)
    assert np.allclose(w.sum(axis=1), 1)
    # At 0.1 ms steps the largest change stays small: no step anywhere in time.
    assert np.abs(np.diff(w, axis=0)).max() < 0.05


def test_onsets_within_one_frame():
    segs = line(("m", 0.08, 1), ("a", 0.12, 10), ("n", 0.07, 8), ("u", 0.15, 14, True),
                ("p", 0.06, 1), ("i", 0.1, 12), ("z", 0.09, 7), ("", 0.2, 0), ("w", 0.08, 14, True),
                ("a", 0.1, 10))
    t = frames(segs)
    select = encode.viseme_pairs(co.viseme_weights(segs, t))[:, 0]
    for s in segs[1:-1]:
        first = np.argmax((select == s.viseme) & (t >= s.start - 1 / FPS))
        while first > 0 and select[first - 1] == s.viseme:  # a run begun earlier
            first -= 1
        assert abs(t[first] - s.start) <= 1 / FPS + 1e-9, s


def test_a_bilabial_shorter_than_a_frame_closes_and_delays_no_onset():
    # Its closed frame is the one before it: the vowel after it is select1 within a frame (a
    # plateau centred after that frame once held it up to 47 ms).
    for length in np.linspace(0.005, 0.022, 8):
        for offset in np.linspace(0, 0.04, 17):
            segs = line(("s", 0.2 + offset, 7), ("b", length, 1), ("a", 0.2, 10))
            t = frames(segs)
            pairs = encode.viseme_pairs(co.viseme_weights(segs, t))
            assert encode.bilabial_share(pairs).max() >= 60 / 63, (length, offset)
            first = t[np.flatnonzero(pairs[:, 0] == 10)[0]]
            assert first - segs[3].start <= 1 / FPS + 1e-9, (length, offset)
