"""Phoneme segments -> a FAP track on the audio's time base (frame k at k/fps seconds), and the
JSON report both verbs write."""

import math

import numpy as np

from . import coarticulation, encode, segments as segs


def frame_times(duration, fps):
    """Every frame whose time lies within the audio: 0, 1/fps, ... <= duration."""
    return np.arange(math.floor(duration * fps + 1e-9) + 1) / fps


def track_from_segments(core, segments, duration, fps, name):
    weights = coarticulation.viseme_weights(segments.items, frame_times(duration, fps))
    return encode.to_track(core, weights, fps, name)


def report(segments, track, duration, wav):
    return {
        "phonemes": segs.as_report(segments),
        "frames": track.frames,
        "fps": track.fps,
        "duration": round(duration, 4),
        "wav": str(wav) if wav else None,
        "unknown_phonemes": [{"symbol": s, "viseme": v} for s, v in segments.unknown.items()],
    }
