"""A recording and its transcript -> phoneme segments on the recording's time base.

The transcript's phonemes are those espeak-ng speaks for it (the same phonemes `say` uses), the
times come from pocketsphinx's forced alignment, and `verify` decides whether to believe them:
a recording that does not hold the transcript is refused, and stretches that fail inside one
that does are reported and left silent in the track (no plausible, out-of-sync motion there).
"""

from typing import NamedTuple

import numpy as np

from ..errors import FapmuscleError
from . import aligner, onsets, phonemes, say, segments as segs, verify, wav

MIN_SECONDS = 0.2
SILENT_PEAK = 10 ** (-40 / 20)  # -40 dBFS: nothing louder means no speech to align
FULL_SCALE = 32768.0  # int16 samples to -1..1
# Where a stop starts: at its release, as espeak-ng times it (and `say`'s track shows it), or at
# its closure, as recorded speech is labelled (the lips and tongue close there).
STOPS = ("release", "closure")


class Aligned(NamedTuple):
    segments: segs.Segments
    duration: float
    verdict: verify.Verdict


def _check_audio(audio, path):
    if audio.duration < MIN_SECONDS:
        raise FapmuscleError(f"{path}: {audio.duration:.2f} s of audio is too short to align")
    if np.max(np.abs(audio.samples)) < SILENT_PEAK:
        raise FapmuscleError(f"{path}: the recording is silent (peak below -40 dBFS)")


def _pronunciation(segment):
    """The recogniser's phones for a segment: its own, then those merged into it."""
    return " ".join(phonemes.lookup(s)[0].arpabet for s in (segment.symbol,) + segment.merged)


def _timed_starts(spoken, phones, failed):
    """(symbol, start) for the aligned phones; gaps and failed stretches become pauses."""
    items = spoken.segments.items
    starts, last_end = [], 0.0
    for p in phones:
        symbol = items[p.index].symbol
        if any(s.start < p.end and p.start < s.end for s in failed):
            symbol = phonemes.SILENCE
        if p.start > last_end + aligner.FRAME_SECONDS:
            starts.append((phonemes.SILENCE, last_end))
        starts.append((symbol, max(p.start, last_end)))
        last_end = p.end
    starts.append((phonemes.SILENCE, last_end))
    return starts


def _no_step(fraction):
    pass


def align(path, transcript, voice="en", step=_no_step, stops=STOPS[0]):
    """`step(fraction)` is told how far the work got (each pass of the recogniser is a step);
    `stops`: one of STOPS."""
    if stops not in STOPS:
        raise FapmuscleError(f"stops '{stops}': give one of {', '.join(STOPS)}")
    say.check_text(transcript, "transcript")
    audio = wav.read(path)
    _check_audio(audio, path)
    spoken = say.speak(transcript, voice)
    arpabet = [_pronunciation(s) for s in spoken.segments.items]
    audio16 = aligner.resample(audio.samples, audio.rate)
    step(0.05)
    phones = aligner.align_phones(audio16, arpabet)
    if not phones:
        raise FapmuscleError(f"{path}: the recording does not match the transcript: no "
                             "alignment reaches its end (silence, noise or other words?)")
    step(0.2)
    reading = aligner.resample(spoken.utterance.samples / FULL_SCALE, spoken.utterance.rate)
    tempo = verify.speaking_time(audio16) / max(verify.speaking_time(reading), MIN_SECONDS)
    verdict = verify.verify(phones, arpabet, aligner.free_phones(audio16), tempo)
    if verdict.refused:
        raise FapmuscleError(f"{path}: the recording does not match the transcript as English "
                             f"speech ({verify.reason(verdict)})")
    step(0.4)
    # Verified on the first pass (its thresholds were measured on it), timed by all.
    phones = aligner.averaged(audio16, arpabet, phones, lambda f: step(0.4 + 0.55 * f))
    phones = onsets.refine(phones, arpabet, audio16, aligner.RATE, stops == "release")
    starts = _timed_starts(spoken, phones, verdict.failed)
    segments = segs.from_starts(starts, audio.duration)
    return Aligned(segs.Segments(segments.items, spoken.segments.unknown), audio.duration,
                   verdict)


def verdict_report(verdict):
    return {
        "median_deficit": round(verdict.median_deficit, 1),
        "squeezed": round(verdict.squeezed, 3),
        "tempo": round(verdict.tempo, 3),
        "failed": [{"start": round(s.start, 3), "end": round(s.end, 3),
                    "deficit": round(s.deficit, 1)} for s in verdict.failed],
    }
