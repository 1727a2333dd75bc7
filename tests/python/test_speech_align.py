"""`align` on `say`'s own WAV recovers say's timings; audio without the transcript is refused."""
import subprocess
import wave

import numpy as np
import pytest

from speech_support import SENTENCES, run, say

# Measured on these sentences (espeak-ng's voice against pocketsphinx's en-us model, four passes
# a quarter frame apart, onsets refined to the sound): median 5-6 ms, 98-100% within 40 ms (one
# start at 63 ms), worst 63 ms (docs/speech.md: eight sentences, more voices and rates).
MEDIAN_ERROR = 0.01
WITHIN_40MS = 0.96
WORST_ERROR = 0.08
SAME_VISEME_FRAMES = 0.8
CLOSURE_EARLIER = 0.015
CLOSURE_LONGEST = 0.06


@pytest.fixture(scope="module")
def tmp(tmp_path_factory):
    return tmp_path_factory.mktemp("align")


def aligned(tmp, wav, transcript):
    out = tmp / f"{wav.stem}-aligned"
    r = run("align", wav, transcript, "--out", f"{out}.fap", "--json", f"{out}.json")
    return r, out


@pytest.mark.parametrize("sentence", SENTENCES)
def test_align_recovers_says_timings(core, tmp, sentence):
    import json

    fap, wav, said = say(str(tmp), sentence)
    r, out = aligned(tmp, wav, sentence)
    assert r.returncode == 0, r.stderr
    report = json.loads(out.with_suffix(".json").read_text())
    assert report["alignment"]["failed"] == [] and report["frames"] == said["frames"]
    spoken = [p for p in said["phonemes"] if p["viseme"]]
    found = [p for p in report["phonemes"] if p["viseme"]]
    assert [p["symbol"] for p in found] == [p["symbol"] for p in spoken]
    err = np.abs([a["start"] - b["start"] for a, b in zip(found, spoken)])
    assert np.median(err) <= MEDIAN_ERROR and err.max() <= WORST_ERROR
    assert np.mean(err <= 0.04) >= WITHIN_40MS
    # Frame by frame, the aligned track shows what say's shows in that frame or one beside it.
    a = core.decode_fap(str(fap)).viseme[:, 0]
    b = core.decode_fap(f"{out}.fap").viseme[:, 0]
    near = (b == a) | (b == np.roll(a, 1)) | (b == np.roll(a, -1))
    assert np.mean(near) >= SAME_VISEME_FRAMES, np.mean(near)


def test_stops_at_their_closure_start_before_says_release(tmp):
    import json

    _, wav, said = say(str(tmp), SENTENCES[0])
    out = tmp / "closure"
    r = run("align", wav, SENTENCES[0], "--stops", "closure", "--out", f"{out}.fap", "--json",
            f"{out}.json")
    assert r.returncode == 0, r.stderr
    report = json.loads(out.with_suffix(".json").read_text())
    assert report["alignment"]["stops"] == "closure"
    pairs = [(a, b) for a, b in zip([p for p in report["phonemes"] if p["viseme"]],
                                    [p for p in said["phonemes"] if p["viseme"]])]
    stops = [a["start"] - b["start"] for a, b in pairs if b["symbol"] in ("p", "t", "k")]
    # espeak-ng times a stop from its burst; its closure (25-50 ms of silence) comes before.
    assert len(stops) >= 10 and -CLOSURE_LONGEST < np.median(stops) < -CLOSURE_EARLIER, stops


def write_wav(path, samples, rate=16000):
    with wave.open(str(path), "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(rate)
        w.writeframes(np.asarray(samples, dtype="<i2").tobytes())
    return path


def test_silence_noise_and_not_audio_are_refused(tmp):
    rng = np.random.default_rng(3)
    cases = {
        write_wav(tmp / "silence.wav", np.zeros(48000)): "silent",
        write_wav(tmp / "noise.wav", rng.normal(0, 8000, 48000).clip(-32768, 32767)):
            "does not match the transcript",
        write_wav(tmp / "short.wav", np.zeros(800)): "too short",
    }
    (tmp / "text.wav").write_text("not audio at all\n")
    cases[tmp / "text.wav"] = "not a PCM WAV file"
    cases[tmp / "missing.wav"] = "No such file"
    (tmp / "folder.wav").mkdir()
    cases[tmp / "folder.wav"] = "Is a directory"
    for path, message in cases.items():
        r, out = aligned(tmp, path, SENTENCES[0])
        assert r.returncode == 2 and message in r.stderr, (path, r.stderr)
        assert "Traceback" not in r.stderr and not out.with_suffix(".fap").exists()


def test_a_transcript_with_nothing_to_say_is_named(tmp):
    _, wav, _ = say(str(tmp), SENTENCES[0])
    r, out = aligned(tmp, wav, "?! ...")
    assert r.returncode == 2 and "the transcript has nothing to say" in r.stderr, r.stderr


@pytest.mark.parametrize("voice, text", [
    ("fr", "Le petit chat dort tranquillement sur le canapé pendant que nous regardons la télé."),
    ("de", "Der kleine Hund schläft ruhig auf dem Sofa, während wir fernsehen und Tee trinken."),
    ("en", SENTENCES[1]),  # English, but other words
])
def test_speech_without_the_transcript_is_refused(tmp, voice, text):
    wav = tmp / f"other-{voice}.wav"
    subprocess.run(["espeak-ng", "-v", voice, "-w", str(wav), text], check=True)
    r, out = aligned(tmp, wav, SENTENCES[0])
    assert r.returncode == 2 and "does not match the transcript" in r.stderr, r.stderr


def test_a_noise_burst_is_a_failed_stretch_and_silent(core, tmp):
    import json

    from fapmuscle.speech import wav

    _, clean, _ = say(str(tmp), SENTENCES[0])
    audio = wav.read(clean)
    samples = np.rint(audio.samples * 32767)
    burst = slice(int(1.0 * audio.rate), int(1.6 * audio.rate))
    samples[burst] = np.random.default_rng(0).normal(0, 6000, burst.stop - burst.start)
    path = write_wav(tmp / "burst.wav", samples.clip(-32768, 32767), audio.rate)
    r, out = aligned(tmp, path, SENTENCES[0])
    assert r.returncode == 0 and "failed to align" in r.stderr, r.stderr
    failed = json.loads(out.with_suffix(".json").read_text())["alignment"]["failed"]
    assert len(failed) == 1 and failed[0]["start"] < 1.6 and failed[0]["end"] > 1.0, failed
    track = core.decode_fap(f"{out}.fap")
    t = np.arange(track.frames) / track.fps
    inside = (t > failed[0]["start"] + 0.1) & (t < failed[0]["end"] - 0.1)
    assert (track.viseme[inside, 0] == 0).all()
