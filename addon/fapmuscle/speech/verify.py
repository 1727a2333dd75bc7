"""Is a forced alignment real? Measured against a free phone loop on the same audio:
- the score deficit: the forced phones' acoustic score per frame minus the free loop's over the
  same frames (0 when the transcript explains the audio as well as any phone sequence, more
  negative the worse);
- squeezed phones: the share held at the model's minimum length (3 frames), where the search
  rushed through phones the audio does not contain.

Thresholds from espeak-ng speech (docs/speech.md): matching speech, voices en, en-us and
en-gb-x-rp at 150-300 words per minute, has 0.6 s windows no worse than -63, medians -28..-48,
and at most 24% squeezed phones (300 wpm; 2-4% at 175); French, German and a wrong English
transcript have medians -46..-72 and 32-60% squeezed phones.
"""

from typing import List, NamedTuple

import numpy as np

from .aligner import FRAME_SECONDS, PAUSE

MIN_PHONE_SECONDS = 3 * FRAME_SECONDS
WINDOW_SECONDS = 0.6
WINDOW_HOP = 0.3
STRETCH_DEFICIT = -75.0  # a window this far below the free loop failed
REFUSE_MEDIAN_DEFICIT = -55.0
REFUSE_SQUEEZED = 0.30


class Stretch(NamedTuple):
    start: float
    end: float
    deficit: float


class Verdict(NamedTuple):
    median_deficit: float
    squeezed: float  # share of phones at the minimum length
    failed: List[Stretch]
    refused: bool


def _per_frame(spans, count):
    """Score per 10 ms frame from (start, end, score per frame) spans; NaN where none."""
    out = np.full(count, np.nan)
    for start, end, score in spans:
        out[max(int(round(start / FRAME_SECONDS)), 0):int(round(end / FRAME_SECONDS))] = score
    return out


def verify(phones, arpabet, free):
    """phones: aligner.PhoneTime list; arpabet: the phones asked for; free: free_phones()."""
    speech = [p for p in phones if arpabet[p.index] != PAUSE]
    if not speech:
        return Verdict(float("-inf"), 1.0, [], True)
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
    refused = median < REFUSE_MEDIAN_DEFICIT or squeezed > REFUSE_SQUEEZED
    return Verdict(median, squeezed, failed, refused)
