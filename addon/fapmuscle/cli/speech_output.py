"""What say and align share: the --fps/--json options, and writing the track and report."""

import json
import os

from ..errors import FapmuscleError

FPS_MAX = 1000.0


def add_common(p):
    p.add_argument("--fps", type=float, default=25.0, help="frames per second (default 25)")
    p.add_argument("--json", help="write the report (JSON) to this file")


def check_fps(fps):
    if not 0 < fps <= FPS_MAX:
        raise FapmuscleError(f"--fps {fps}: give a rate above 0 and at most {FPS_MAX:g}")


def unknown_text(segments):
    return ", ".join(f"'{s}' -> viseme {v}" for s, v in segments.unknown.items())


def _write_report(report, path):
    try:
        with open(path, "w", encoding="utf-8") as f:
            json.dump(report, f, indent=1, ensure_ascii=False)
    except OSError as exc:
        raise FapmuscleError(f"{path}: {exc.strerror or exc}") from exc


def write(core, track, segments, duration, args, extra=None, audio=None):
    """Write the track, the report (--json) and `audio` (samples, rate) to --wav; when one of
    them cannot be written, none is left behind."""
    from ..speech import timeline, wav

    written = []
    try:
        if audio is not None:
            wav.write(args.wav, *audio)
            written.append(args.wav)
        try:
            core.write_fap(track, args.out)
        except OSError as exc:
            raise FapmuscleError(f"{args.out}: {exc.strerror or exc}") from exc
        written.append(args.out)
        report = timeline.report(segments, track, duration, getattr(args, "wav", None))
        report.update(extra or {})
        if args.json:
            _write_report(report, args.json)
    except FapmuscleError:
        for path in written:
            os.remove(path)
        raise
    return report
