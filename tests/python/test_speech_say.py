"""`say` end to end: the track's timing is the WAV's, lips close on p b m, the jaw opens for 'a',
onsets follow the synthesiser's phonemes, and bad input exits 2."""
import wave

import numpy as np
import pytest

from speech_support import SENTENCES, lip_gap_and_jaw, run, say

CLOSED = 0.05  # MNS0: the inner lips meet
REPORT_KEYS = {"phonemes", "frames", "fps", "duration", "wav", "unknown_phonemes"}


@pytest.fixture(scope="module")
def tmp(tmp_path_factory):
    return str(tmp_path_factory.mktemp("say"))


@pytest.mark.parametrize("options", [(), ("--voice", "en-us", "--rate", "240")])
def test_track_is_on_the_wavs_time_base(core, tmp, options):
    fap, wav_path, report = say(tmp, SENTENCES[0], *options)
    assert REPORT_KEYS <= set(report)
    with wave.open(str(wav_path)) as w:
        duration = w.getnframes() / w.getframerate()
    track = core.decode_fap(str(fap))
    assert report["duration"] == pytest.approx(duration, abs=1e-4)
    assert track.fps == 25 and report["frames"] == track.frames
    assert (track.frames - 1) / 25 <= duration < track.frames / 25
    ph = report["phonemes"]
    assert ph[-1]["end"] == pytest.approx(duration, abs=1e-4)
    assert all(a["end"] == b["start"] for a, b in zip(ph, ph[1:]))


@pytest.mark.parametrize("sentence", SENTENCES)
def test_lips_close_on_every_bilabial(core, tmp, sentence):
    fap, _, report = say(tmp, sentence)
    track, gap, _ = lip_gap_and_jaw(core, fap)
    t = np.arange(track.frames) / track.fps
    bilabials = [p for p in report["phonemes"] if p["viseme"] == 1]
    assert len(bilabials) >= 3
    for p in bilabials:
        near = (t >= p["start"] - 0.5 / track.fps) & (t <= p["end"] + 0.5 / track.fps)
        assert gap[near].min() < CLOSED, p
    assert gap.max() > 3 * CLOSED  # and they open between


def test_jaw_opens_more_for_a_than_i(core, tmp):
    _, jaw_a = lip_gap_and_jaw(core, say(tmp, "Ah.")[0])[1:]
    _, jaw_i = lip_gap_and_jaw(core, say(tmp, "Ee.")[0])[1:]
    assert jaw_a.max() > 1.5 * jaw_i.max() > 0


@pytest.mark.parametrize("sentence, options", [(s, ()) for s in SENTENCES] + [
    # "by": a 17 ms b between two frames, the vowel after it once held 42 ms
    ("She sells sea shells by the sea shore, and the shells she sells are surely seashells.",
     ("--voice", "en-us", "--rate", "240"))])
def test_viseme_onsets_within_one_frame(core, tmp, sentence, options):
    fap, _, report = say(tmp, sentence, *options)
    track = core.decode_fap(str(fap))
    t = np.arange(track.frames) / track.fps
    select, frame = track.viseme[:, 0], 1 / track.fps
    previous = 0
    for p in report["phonemes"]:
        v, new = p["viseme"], p["viseme"] != previous
        previous = v
        if not new or v == 0 or p["end"] - p["start"] < frame:
            continue  # the same mouth as before, or shorter than a frame
        hits = np.flatnonzero((select == v) & (t >= p["start"] - frame - 1e-9))
        assert len(hits), p
        first = hits[0]
        while first > 0 and select[first - 1] == v:  # a run begun earlier: anticipated
            first -= 1
        assert abs(t[first] - p["start"]) <= frame + 1e-9, p


def test_unknown_phonemes_are_reported(tmp):
    _, _, report = say(tmp, "Le cœur peut être heureux.", "--voice", "fr")
    unknown = {u["symbol"]: u["viseme"] for u in report["unknown_phonemes"]}
    assert unknown.get("ø") == 13 and unknown.get("œ") == 13  # front rounded: the lips round
    symbols = {p["symbol"] for p in report["phonemes"]}
    assert {"ø", "œ"} <= symbols  # kept in the track with their fallback


def test_a_page_of_text(core, tmp):
    page = " ".join([SENTENCES[1]] * 25)
    fap, _, report = say(tmp, page, "--rate", "300")
    assert report["duration"] > 60 and core.decode_fap(str(fap)).frames == report["frames"]


@pytest.mark.parametrize("args, message", [
    (("",), "nothing to say"),
    (("?! ... ,",), "nothing to say"),
    (("hello", "--voice", "xx-none"), "no voice 'xx-none'"),
    (("hello", "--rate", "10"), "outside espeak-ng's 80..450"),
    (("hello", "--fps", "-5"), "--fps -5"),
    (("hello", "--wav", "/nonexistent/x.wav"), "/nonexistent/x.wav: No such file"),
    (("hello", "--json", "/nonexistent/x.json"), "/nonexistent/x.json: No such file"),
])
def test_bad_input_exits_2_and_writes_nothing(tmp_path, args, message):
    wav = ("--wav", tmp_path / "x.wav") if "--wav" not in args else ()
    r = run("say", *args, "--out", tmp_path / "x.fap", *wav)
    assert r.returncode == 2 and message in r.stderr and "Traceback" not in r.stderr, r.stderr
    assert list(tmp_path.iterdir()) == []
