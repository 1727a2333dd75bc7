"""Text -> speech (espeak-ng) -> a viseme track on the speech's time base."""

from typing import NamedTuple

from ..errors import FapmuscleError
from . import espeak, segments as segs, timeline


class Spoken(NamedTuple):
    utterance: espeak.Utterance
    segments: segs.Segments
    duration: float


def check_text(text, what="text"):
    if not any(ch.isalnum() for ch in text):
        raise FapmuscleError(f"the {what} has nothing to say (no letters or digits)")


def speak(text, voice="en", rate=espeak.RATE_DEFAULT):
    """Synthesise `text`; the segments come from the synthesiser's own phoneme events."""
    check_text(text)
    utt = espeak.synthesize(text, voice, rate)
    duration = len(utt.samples) / utt.rate
    starts = [(e.symbol, e.sample / utt.rate) for e in utt.events]
    segments = segs.from_starts(starts, duration)
    if not any(s.viseme for s in segments.items):
        raise FapmuscleError(f"espeak-ng voice '{voice}' produced no phonemes for the text")
    return Spoken(utt, segments, duration)


def track(core, spoken, fps, name="speech"):
    return timeline.track_from_segments(core, spoken.segments, spoken.duration, fps, name)
