"""align's refusal follows the rate of speech: fast speech of the transcript is aligned, fast
speech of other words or another language, and half the transcript said fast, are refused."""
import json

import numpy as np
import pytest

from fapmuscle.speech import verify
from fapmuscle.speech.aligner import PhoneTime, RATE
from speech_support import SENTENCES, run, say

FAST = "300"
LINE = "We were away a year ago."  # short glides and vowels: a third of its phones squeezed
MEDIAN_ERROR = 0.01
WORST_ERROR = 0.08


@pytest.fixture(scope="module")
def tmp(tmp_path_factory):
    return tmp_path_factory.mktemp("refusal")


def aligned(tmp, wav, transcript, *options):
    out = tmp / f"{wav.stem}-aligned"
    r = run("align", wav, transcript, "--out", f"{out}.fap", "--json", f"{out}.json", *options)
    return r, out


@pytest.mark.parametrize("voice", ["en", "en-us"])
def test_fast_speech_of_the_transcript_is_aligned(tmp, voice):
    _, wav, said = say(str(tmp), LINE, "--voice", voice, "--rate", FAST)
    r, out = aligned(tmp, wav, LINE, "--voice", voice)
    assert r.returncode == 0, r.stderr
    report = json.loads(out.with_suffix(".json").read_text())
    assert report["alignment"]["tempo"] < verify.FAST_TEMPO
    spoken = [p for p in said["phonemes"] if p["viseme"]]
    found = [p for p in report["phonemes"] if p["viseme"]]
    err = np.abs([a["start"] - b["start"] for a, b in zip(found, spoken)])
    assert len(found) == len(spoken) and np.median(err) <= MEDIAN_ERROR and err.max() <= WORST_ERROR


@pytest.mark.parametrize("voice, text", [
    ("fr", "Le petit chat dort tranquillement sur le canapé pendant que nous regardons la télé."),
    ("de", "Der kleine Hund schläft ruhig auf dem Sofa, während wir fernsehen und Tee trinken."),
    ("en", SENTENCES[1]),  # other English words
    ("en", " ".join(SENTENCES[0].split()[:6])),  # half of the transcript
])
def test_fast_speech_without_the_transcript_is_refused(tmp, voice, text):
    _, wav, _ = say(str(tmp), text, "--voice", voice, "--rate", FAST)
    r, out = aligned(tmp, wav, SENTENCES[0])
    assert r.returncode == 2 and "does not match the transcript" in r.stderr, r.stderr
    assert not out.with_suffix(".fap").exists()


def test_the_limits_widen_with_the_tempo_and_not_for_slow_speech():
    assert verify.squeezed_limit(1.2) == verify.squeezed_limit(verify.FAST_TEMPO) == \
        verify.REFUSE_SQUEEZED
    assert verify.median_limit(1.2) == verify.median_limit(verify.FAST_TEMPO) == \
        verify.REFUSE_MEDIAN_DEFICIT
    assert verify.squeezed_limit(0.6) > verify.squeezed_limit(0.7) > verify.REFUSE_SQUEEZED
    assert verify.median_limit(verify.MIN_TEMPO) == verify.REFUSE_MEDIAN_FASTEST
    assert verify.REFUSE_MEDIAN_FASTEST < verify.median_limit(0.6) < verify.REFUSE_MEDIAN_DEFICIT


def test_a_perfect_fit_faster_than_the_recogniser_can_follow_is_refused():
    phones = [PhoneTime(i, 0.1 * i, 0.1 * (i + 1), -10.0) for i in range(20)]
    free = [(p.start, p.end, -10.0 * 10) for p in phones]
    assert not verify.verify(phones, ["AA"] * 20, free, 1.0).refused
    assert verify.verify(phones, ["AA"] * 20, free, verify.MIN_TEMPO - 0.01).refused


def test_speaking_time_leaves_out_pauses_not_closures():
    rng = np.random.default_rng(0)
    sound = lambda s: rng.normal(0, 3000, int(s * RATE))  # noqa: E731
    quiet = lambda s: np.zeros(int(s * RATE))  # noqa: E731
    audio = np.concatenate([quiet(0.2), sound(0.5), quiet(0.05), sound(0.3), quiet(0.4),
                            sound(0.2), quiet(0.3)]).astype(np.int16)
    assert verify.speaking_time(audio) == pytest.approx(0.5 + 0.05 + 0.3 + 0.2, abs=0.01)
