"""Is a forced alignment real? Measured against a free phone loop on the same audio:
- the score deficit: the forced phones' acoustic score per frame minus the free loop's over the
  same frames (0 when the transcript explains the audio as well as any phone sequence, more
  negative the worse);
- squeezed phones: the share held at the model's minimum length (3 frames), where the search
  rushed through phones the audio does not contain.

Both grow with the rate of speech: at 300 words a minute a third of the phones are shorter than
the minimum and are rightly held there, and the scores of the frames they overrun fall. So the
limits follow the tempo: the recording's speaking time (pauses left out) over that of espeak-ng's
reading of the transcript at its default 175 words a minute.

Thresholds from espeak-ng speech (docs/speech.md: 168 recordings of 8 lines, voices en, en-us
and en-gb-x-rp at 150-450 words a minute, against 112 of other English lines, half lines, French,
German and noise): from 240 words a minute on (tempo 0.8 and under), matching speech has medians
down to -60 and up to 40% squeezed phones, where the flat limits of slower speech (-55, 30%)
refused it; refusing below a tempo of 0.5 keeps 300 words a minute (tempo 0.55 and over) and
refuses half a transcript said at 300 (0.34-0.36).
"""

from typing import List, NamedTuple

import numpy as np

from . import aligner, onsets
from .aligner import FRAME_SECONDS, PAUSE

MIN_PHONE_SECONDS = 3 * FRAME_SECONDS
WINDOW_SECONDS = 0.6
WINDOW_HOP = 0.3
STRETCH_DEFICIT = -75.0  # a window this far below the free loop failed
PAUSE_SECONDS = 0.15  # silences this long are pauses, not part of the speaking time
REFUSE_MEDIAN_DEFICIT = -55.0  # at tempo FAST_TEMPO and slower
REFUSE_MEDIAN_FASTEST = -65.0  # at tempo MIN_TEMPO; linear in between
REFUSE_SQUEEZED = 0.30  # at tempo FAST_TEMPO and slower
SQUEEZED_PER_TEMPO = 0.6  # the share allowed grows by this per unit of tempo below it
FAST_TEMPO = 0.8  # about 220 words a minute: the limits widen from here
MIN_TEMPO = 0.5  # about 350 words a minute: faster than the recogniser's phones can follow


class Stretch(NamedTuple):
    start: float
    end: float
    deficit: float


class Verdict(NamedTuple):
    median_deficit: float
    squeezed: float  # share of phones at the minimum length
    tempo: float  # the recording's speaking time over espeak-ng's at 175 words a minute
    failed: List[Stretch]
    refused: bool


def speaking_time(audio16):
    """Seconds from the first sound to the last, less the pauses (PAUSE_SECONDS or longer)."""
    quiet = onsets.silent_windows(audio16, aligner.RATE)
    loud = np.flatnonzero(~quiet)
    if len(loud) == 0:
        return 0.0
    inside = np.concatenate([[False], quiet[loud[0]:loud[-1] + 1], [False]])
    edges = np.flatnonzero(np.diff(inside.astype(np.int8)))
    runs = edges[1::2] - edges[::2]
    pauses = runs[runs * onsets.HOP_SECONDS >= PAUSE_SECONDS].sum()
    return float(loud[-1] - loud[0] + 1 - pauses) * onsets.HOP_SECONDS


def median_limit(tempo):
    share = min(max((FAST_TEMPO - tempo) / (FAST_TEMPO - MIN_TEMPO), 0.0), 1.0)
    return REFUSE_MEDIAN_DEFICIT + share * (REFUSE_MEDIAN_FASTEST - REFUSE_MEDIAN_DEFICIT)


def squeezed_limit(tempo):
    return REFUSE_SQUEEZED + SQUEEZED_PER_TEMPO * max(0.0, FAST_TEMPO - tempo)


def reason(v):
    """Why a verdict refused, in words."""
    if v.tempo < MIN_TEMPO:
        return (f"its speech lasts {v.tempo:.0%} as long as the transcript read at 175 words a "
                f"minute, under {MIN_TEMPO:.0%}: faster than about 350 words a minute, or part "
                "of the transcript is not in it")
    return (f"score {v.median_deficit:.0f} against a free phone loop, refused below "
            f"{median_limit(v.tempo):.0f}; {v.squeezed:.0%} of phones squeezed to the minimum "
            f"length, refused above {squeezed_limit(v.tempo):.0%} at this tempo, {v.tempo:.2f}")


def _per_frame(spans, count):
    """Score per 10 ms frame from (start, end, score per frame) spans; NaN where none."""
    out = np.full(count, np.nan)
    for start, end, score in spans:
        out[max(int(round(start / FRAME_SECONDS)), 0):int(round(end / FRAME_SECONDS))] = score
    return out


def verify(phones, arpabet, free, tempo):
    """phones: aligner.PhoneTime list; arpabet: the phones asked for; free: free_phones();
    tempo: speaking_time of the recording over that of the transcript's reading."""
    speech = [p for p in phones if arpabet[p.index] != PAUSE]
    if not speech:
        return Verdict(float("-inf"), 1.0, tempo, [], True)
    end = max(p.end for p in phones)
    count = int(np.ceil(end / FRAME_SECONDS)) + 1
    forced = _per_frame([(p.start, p.end, p.score) for p in speech], count)
    loop = _per_frame([(s, e, score / max((e - s) / FRAME_SECONDS, 1)) for s, e, score in free],
                      count)
    deficit = forced - np.nan_to_num(loop, nan=0.0)
    width, hop = int(WINDOW_SECONDS / FRAME_SECONDS), int(WINDOW_HOP / FRAME_SECONDS)
    windows, failed = [], []
    for first in range(0, max(count - hop, 1), hop):
        part = deficit[first:first + width]
        part = part[~np.isnan(part)]
        if len(part) < width // 3:  # mostly pause: nothing to judge
            continue
        value = float(part.mean())
        windows.append(value)
        if value < STRETCH_DEFICIT:
            start = first * FRAME_SECONDS
            if failed and failed[-1].end >= start:  # overlapping windows: one stretch
                last = failed[-1]
                failed[-1] = Stretch(last.start, start + WINDOW_SECONDS, min(last.deficit, value))
            else:
                failed.append(Stretch(start, start + WINDOW_SECONDS, value))
    lengths = np.array([p.end - p.start for p in speech])
    squeezed = float(np.mean(lengths <= MIN_PHONE_SECONDS + 1e-9))
    median = float(np.median(windows)) if windows else float("-inf")
    refused = bool(tempo < MIN_TEMPO or median < median_limit(tempo)
                   or squeezed > squeezed_limit(tempo))
    return Verdict(median, squeezed, tempo, failed, refused)
