"""Cohen-Massaro coarticulation: every phoneme segment has a dominance over time, full (its
magnitude) inside the segment and falling off exponentially before and after it; a viseme's weight
at time t is its strongest segment's dominance over the sum of every viseme's.

- Bilabials are strong and fall off fast: they win their own interval against any neighbour (the
  lips close) without taking over the neighbours' intervals (their onset stays in sync).
- Rounded phonemes fall off slowly before their onset: the lips start rounding early, as the
  second viseme of FAP 1; equal magnitudes keep them from taking over before their onset.
- Dominances are continuous in time, so weights never jump between frames.
"""

import math

import numpy as np

NUM_VISEMES = 15
BILABIAL = 1
SILENCE = 0

# Dominance magnitude (inside the segment) and fall-off times in seconds.
MAGNITUDE = 1.0
MAGNITUDE_BILABIAL = 40.0
FALLOFF = 0.035  # before and after an ordinary phoneme
FALLOFF_BILABIAL = 0.003
FALLOFF_ROUNDED_BEFORE = 0.120  # anticipatory rounding


def _dominance(segment, times):
    start, end = segment.start, segment.end
    before = after = FALLOFF
    magnitude = MAGNITUDE
    if segment.viseme == BILABIAL:
        magnitude, before, after = MAGNITUDE_BILABIAL, FALLOFF_BILABIAL, FALLOFF_BILABIAL
        # Shrink the plateau so that the bilabial's fall-off meets an ordinary neighbour's
        # plateau at the segment's edges (the neighbours' onsets stay in sync), but keep one
        # frame inside it (every closure is seen): the one nearest its centre that does not
        # come after its end, so that a closure shorter than a frame delays no onset. A
        # segment shorter than two overlaps keeps just that frame, and never its centre:
        # the fall-off from a centre after the frame would outlast the segment's end.
        overlap = FALLOFF_BILABIAL * math.log(MAGNITUDE_BILABIAL / MAGNITUDE)
        mid = (start + end) / 2
        candidates = times[times <= end] if times[0] <= end else times[:1]
        nearest = candidates[np.argmin(np.abs(candidates - mid))]
        start, end = min(start + overlap, nearest), max(end - overlap, nearest)
    if segment.rounded:
        before = FALLOFF_ROUNDED_BEFORE
    outside = np.where(times < start, (start - times) / before,
                       np.where(times > end, (times - end) / after, 0.0))
    return magnitude * np.exp(-outside)


def viseme_weights(segments, times):
    """(frames, 15) weights summing to 1 per frame; frames with no phoneme near are silence."""
    dominance = np.zeros((len(times), NUM_VISEMES))
    for segment in segments:
        # The strongest segment of each viseme, not their sum: two schwas around a 'th' do not
        # outvote it.
        np.maximum(dominance[:, segment.viseme], _dominance(segment, times),
                   out=dominance[:, segment.viseme])
    total = dominance.sum(axis=1, keepdims=True)
    weights = np.divide(dominance, total, out=np.zeros_like(dominance), where=total > 0)
    weights[total[:, 0] == 0, SILENCE] = 1.0
    return weights
