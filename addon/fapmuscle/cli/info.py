"""Summarise a FAP track: version, fps, frames, FAPs used with their ranges, visemes, expressions.

bin/fapmuscle info TRACK.fap [--json] [--no-fill-pairs]

A FAP counts as used when at least one frame transmits it; its range is the min/max of the
values the file transmits (values held or filled between transmissions add nothing new).
A malformed file exits with status 2 and `FILE:LINE: reason` on stderr.
"""

import json

from ..errors import FapmuscleError


def add_arguments(p):
    p.add_argument("track", help="an ASCII .fap file")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--no-fill-pairs", action="store_true",
                   help="do not copy inner/outer lip FAPs a frame gives only one side of")


def _number(v):
    v = float(v)
    return int(v) if v.is_integer() else v


def _usage(selects, mask, names):
    """In how many of the frames that transmit the high-level FAP each value is selected."""
    counts = {}
    for row in selects[mask]:
        for s in {int(v) for v in row}:
            counts[s] = counts.get(s, 0) + 1
    return {
        "frames": int(mask.sum()),
        "used": {str(k): {"name": names[k], "count": counts[k]} for k in sorted(counts)},
    }


def summarize(track, core):
    """The summary as a plain dict (what --json prints)."""
    values, mask = track.values, track.mask
    used = [i + 1 for i in range(2, core.NUM_FAPS) if mask[:, i].any()]
    ranges = {}
    for fap in used:
        sent = values[mask[:, fap - 1], fap - 1]
        ranges[str(fap)] = [_number(sent.min()), _number(sent.max())]
    visemes = _usage(track.viseme[:, :2], mask[:, 0], core.VISEMES)
    expressions = _usage(track.expression[:, [0, 2]], mask[:, 1], core.EXPRESSIONS)
    return {
        "version": track.version,
        "name": track.name,
        "fps": _number(track.fps),
        "frames": track.frames,
        "duration": (track.frames - 1) / track.fps if track.frames else 0.0,
        "faps_used": used,
        "ranges": ranges,
        "viseme": visemes,
        "expression": expressions,
    }


def _text(path, s, table):
    lines = [
        f"{path}",
        f"  version {s['version']}, name '{s['name']}', {s['fps']} fps, {s['frames']} frames "
        f"({s['duration']:.2f} s)",
        f"  low-level FAPs used: {len(s['faps_used'])}",
    ]
    for fap in s["faps_used"]:
        lo, hi = s["ranges"][str(fap)]
        row = table[fap - 1]
        lines.append(f"    {fap:2d} {row['name']:<22} {row['unit']:<5} min {lo:>8} max {hi:>8}")
    for key, label in (("viseme", "visemes"), ("expression", "expressions")):
        u = s[key]
        if not u["frames"]:
            lines.append(f"  {label}: none")
            continue
        used = ", ".join(f"{k} {v['name']} x{v['count']}" for k, v in u["used"].items())
        lines.append(f"  {label}: in {u['frames']} frames: {used}")
    return "\n".join(lines)


def run(args):
    from ..core import _core

    try:
        track = _core.decode_fap(args.track, fill_pairs=not args.no_fill_pairs)
    except _core.FapFormatError as exc:
        raise FapmuscleError(str(exc)) from exc
    except OSError as exc:
        raise FapmuscleError(f"{args.track}: {exc.strerror or exc}") from exc
    summary = summarize(track, _core)
    if args.json:
        print(json.dumps(summary))
    else:
        print(_text(args.track, summary, _core.fap_table()))
    return 0
