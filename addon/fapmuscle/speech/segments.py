"""Phoneme segments (symbol, start, end, viseme) from timed phoneme starts, with the table's
classes and a record of every symbol that fell back to a nearest class."""

from typing import List, NamedTuple

from . import phonemes


class Segment(NamedTuple):
    symbol: str
    start: float  # seconds
    end: float
    viseme: int
    rounded: bool
    # Phonemes espeak-ng gave no time of their own (an event at the next one's sample, as the
    # `l` of "shells" at its `z`): spoken inside this segment, so the aligner asks for them too.
    merged: tuple = ()


class Segments(NamedTuple):
    items: List[Segment]
    unknown: dict  # symbol -> viseme it fell back to


def from_starts(starts, duration):
    """`starts` [(symbol, start seconds)] in time order; each phoneme lasts until the next one
    starts, the last until `duration`. A zero-length phoneme is merged into the segment before
    it (the one after it, after a pause); zero-length pauses (espeak's clause ends) vanish, and
    consecutive pauses merge into one."""
    items, unknown, pending = [], {}, []
    for i, (symbol, start) in enumerate(starts):
        end = starts[i + 1][1] if i + 1 < len(starts) else duration
        entry, exact = phonemes.lookup(symbol)
        if not exact:
            unknown[symbol] = entry.viseme
        if end <= start:
            if entry.viseme and items and items[-1].viseme:
                items[-1] = items[-1]._replace(merged=items[-1].merged + (symbol,))
            elif entry.viseme:
                pending.append(symbol)
            continue
        if items and entry.viseme == 0 and items[-1].viseme == 0:
            items[-1] = items[-1]._replace(end=end)
            continue
        merged = ()
        if entry.viseme:
            merged, pending = tuple(pending), []
        items.append(Segment(symbol, start, end, entry.viseme, entry.rounded, merged))
    spoken = [i for i, s in enumerate(items) if s.viseme]
    if pending and spoken:  # none came after the pause: the last phoneme before it takes them
        items[spoken[-1]] = items[spoken[-1]]._replace(merged=items[spoken[-1]].merged +
                                                       tuple(pending))
    return Segments(items, unknown)


def as_report(segments):
    """The JSON report's `phonemes`: symbol, start, end (seconds), viseme."""
    return [{"symbol": s.symbol, "start": round(s.start, 4), "end": round(s.end, 4),
             "viseme": s.viseme} for s in segments.items]
