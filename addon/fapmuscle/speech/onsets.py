"""Where the recogniser's boundary meets silence, the phoneme starts where the sound starts.

The recogniser places boundaries on 10 ms frames, and two of its conventions differ from the
synthesiser's (`say`'s timing, the one an aligned track must match):
- **Stops.** espeak-ng emits a stop's closure (the silence of its `prepause`) before the stop's
  phoneme event: the closure belongs to the phoneme before, and the stop begins at its burst. The
  en-us model was trained with the closure inside the stop, so its boundary lies 25-50 ms
  earlier, at the closure's start.
- **After a pause.** The silence model takes in the quiet start of a sound after a pause (the
  murmur of an `m`), up to 100 ms of it.
So a stop that opens with a silent stretch starts at the end of it (its release), and a phoneme
after a pause starts at the end of the last silent stretch before it (the sound's onset). The
silence is judged on 4 ms windows every millisecond, against the level of the recording's own
speech.
"""

import numpy as np

from .aligner import PAUSE

# The recogniser's (ARPAbet) stops. A voiceless closure is silent throughout, so the first silence
# inside the stop is its closure; a voiced one is silent only where espeak-ng opens it with a
# pause (after a consonant), so its silence must open it.
VOICELESS_STOPS = {"P", "T", "K", "CH"}
VOICED_STOPS = {"B", "D", "G", "JH"}
HOP_SECONDS = 0.001
WINDOW_SECONDS = 0.004
SPEECH_PERCENTILE = 90  # the level of speech, from the loud windows
SILENT_BELOW_DB = 35.0  # silence: this far under the level of speech
# How far from the recogniser's start a stop's closure may begin (its boundaries are on frames).
CLOSURE_REACH = 0.015
BACK_REACH = 0.2  # how far before the recogniser's start a sound after a pause may begin
MIN_CLOSURE_SECONDS = 0.01  # shorter silences are gaps in the sound, not a closure
MIN_LEFT_SECONDS = 0.005  # a phoneme keeps at least this much after its new start


def silent_windows(audio16, rate):
    """True per millisecond where the 4 ms window starting there is silent."""
    hop, width = int(HOP_SECONDS * rate), int(WINDOW_SECONDS * rate)
    x = np.pad(audio16.astype(np.float64), (0, width))
    frames = np.lib.stride_tricks.sliding_window_view(x, width)[::hop][:max(len(audio16) // hop, 1)]
    db = 20 * np.log10(np.sqrt(np.mean(frames ** 2, axis=1)) + 1.0)  # +1: digital silence is 0 dB
    return db < np.percentile(db, SPEECH_PERCENTILE) - SILENT_BELOW_DB


def _hop(t, quiet):
    return min(max(int(round(t / HOP_SECONDS)), 0), len(quiet))


def _loud_time(k):
    """The sound starts where the first loud window after silence ends: a sharp onset is loud
    as soon as it enters the window."""
    return k * HOP_SECONDS + WINDOW_SECONDS


def release(quiet, start, end, opening=False):
    """The end of the first silent stretch (at least MIN_CLOSURE_SECONDS: a blip of the sound
    before does not end it) inside a stop [start, end), or None; `opening`: only a stretch that
    begins within CLOSURE_REACH of the start."""
    first = _hop(start - CLOSURE_REACH, quiet)
    last = _hop(end - MIN_LEFT_SECONDS - WINDOW_SECONDS, quiet)
    width = int(round(MIN_CLOSURE_SECONDS / HOP_SECONDS))
    if last - first < width:
        return None
    closed = np.flatnonzero(np.convolve(quiet[first:last], np.ones(width), "valid") == width)
    if len(closed) == 0:
        return None
    k = first + closed[0]
    if opening and k * HOP_SECONDS > start + CLOSURE_REACH:
        return None
    loud = np.flatnonzero(~quiet[k:last])
    return _loud_time(k + loud[0]) if len(loud) else None


def onset(quiet, start, end, earliest):
    """Where the sound of a phoneme [start, end) after a pause begins: the end of the last silent
    stretch at or before its start, no earlier than `earliest`; None with no silence there."""
    first, here = _hop(max(earliest, start - BACK_REACH), quiet), _hop(start, quiet)
    if here < len(quiet) and quiet[here]:  # the start is in silence: the sound comes later
        return release(quiet, start, end, opening=True)
    silent = np.flatnonzero(quiet[first:here])
    return _loud_time(first + silent[-1] + 1) if len(silent) else None


def _out_of_padding(phones, arpabet, quiet):
    """A short first phoneme the recogniser put in the silence padded before the recording
    (`aligner.PAD_SECONDS`) goes where the recording's sound starts, up to the next phone."""
    speech = [i for i, p in enumerate(phones) if arpabet[p.index] != PAUSE]
    if len(speech) < 2 or phones[speech[0]].end > 0:
        return phones
    first, second = phones[speech[0]], phones[speech[1]]
    loud = np.flatnonzero(~quiet)
    at = _loud_time(loud[0]) - WINDOW_SECONDS if len(loud) else None
    if at is not None and at < second.start - MIN_LEFT_SECONDS:
        phones[speech[0]] = first._replace(start=at, end=second.start)
    return phones


def refine(phones, arpabet, audio16, rate, stops_at_release=True):
    """aligner.PhoneTime list -> the same with the starts moved to the sound (see above). A phone
    before a start moved earlier ends there; one just before a stop keeps its closure.
    stops_at_release False keeps a stop's closure in it, as recorded speech is labelled."""
    quiet = silent_windows(audio16, rate)
    out = _out_of_padding(list(phones), arpabet, quiet)
    for i, p in enumerate(out):
        phone = arpabet[p.index]
        if phone == PAUSE:
            continue
        before = out[i - 1] if i else None
        if before is None:
            at, earliest = onset(quiet, p.start, p.end, 0.0), 0.0
        elif arpabet[before.index] == PAUSE or before.end < p.start:
            earliest = before.start if arpabet[before.index] == PAUSE else before.end
            at = onset(quiet, p.start, p.end, earliest)
        elif stops_at_release and phone in VOICELESS_STOPS | VOICED_STOPS:
            at = release(quiet, p.start, p.end, opening=phone in VOICED_STOPS)
            earliest = before.start
        else:
            continue
        if at is None or not earliest + MIN_LEFT_SECONDS <= at < p.end - MIN_LEFT_SECONDS:
            continue
        out[i] = p._replace(start=at)
        if before is not None and (before.end > at or before.end == p.start):
            out[i - 1] = before._replace(end=at)
    return out
