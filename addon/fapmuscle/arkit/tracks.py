"""A Live Link Face capture as a FAP track and back (no bpy): `capture_to_track` (the 52 weights
through the table, head rotation to FAPs 48-50, eye rotation to the eyeball FAPs) and
`track_to_csv` (the weights fitted to each frame's FAPs, written in the Live Link Face layout).
Eye rotation columns, when the capture has them, give the eyeball FAPs instead of the eyeLook*
weights, as the Blender import does, so the eyes are not turned twice."""

import contextlib
import os

import numpy as np

from ..core import _core
from ..errors import FapmuscleError
from . import capture, convert, timeline
from .table import NAMES

CSV_ROTATIONS = capture.ROTATIONS  # the columns after the shapes, in Live Link Face's order
CSV_COUNT = len(NAMES) + len(CSV_ROTATIONS)  # Live Link Face's BlendShapeCount: 61
FALLBACK_TIMECODE_RATE = 60  # timecodes of a track at another rate count frames at this rate
MILLI = 1000  # the timecode's fraction of a frame has three digits
_FAP_OF_COLUMN = timeline.ROTATION_FAPS


def capture_to_track(cap, fps=None, name="track"):
    """A FapTrack (integer FAPU values, every used FAP sent every frame) of the Capture `cap`,
    resampled to `fps` (default: the capture's rate)."""
    fps = float(fps or cap.fps)
    keys = timeline.lay_out(cap, fps, start_frame=0, resample=True)
    values = convert.weights_to_faps(keys.weights)
    # Measured rotations replace what eyeLook* gave the eyeballs. They are kept as the Blender
    # import keys them, unclamped: the head FAPs' table range (1860 AU) is about a degree.
    for number, v in keys.faps.items():
        values[:, number - 1] = v
    sent = sorted({*convert.SHAPE_FAPS, *keys.faps})
    mask = np.zeros(values.shape, dtype=bool)
    mask[:, [n - 1 for n in sent]] = True
    return _core.FapTrack(fps, np.round(values), mask=mask, name=name)


def _timecode(seconds, rate):
    """HH:MM:SS:FF.mmm of `seconds` with `rate` frames a second."""
    milliframes = int(round(seconds * rate * MILLI))
    whole, rest = divmod(milliframes, rate * MILLI)
    frame, fraction = divmod(rest, MILLI)
    h, m = divmod(whole // 60, 60)
    return f"{h:02d}:{m:02d}:{whole % 60:02d}:{frame:02d}.{fraction:03d}"


def track_to_csv(track):
    """(CSV text, notes): the track's frames as a Live Link Face recording from 00:00:00:00."""
    values = np.asarray(track.values, dtype=np.float64)
    weights, residual = convert.faps_to_weights(values)
    fps = float(track.fps)
    rate = int(fps) if fps in capture.TIMECODE_RATES else FALLBACK_TIMECODE_RATE
    rotation = {c: values[:, n - 1] * timeline.AU for c, n in _FAP_OF_COLUMN.items()}
    header = [capture.TIMECODE, capture.COUNT, *(capture.COLUMN_OF_SHAPE[n] for n in NAMES),
              *CSV_ROTATIONS]
    lines = [",".join(header)]
    for i in range(track.frames):
        cells = [_timecode(i / fps, rate), str(CSV_COUNT), *(f"{w:.6f}" for w in weights[i]),
                 *(f"{rotation[c][i]:.6f}" if c in rotation else "0" for c in CSV_ROTATIONS)]
        lines.append(",".join(cells))
    return "\n".join(lines) + "\n", _notes(track, values, residual)


def _notes(track, values, residual):
    notes = []
    covered = {*convert.SHAPE_FAPS, *_FAP_OF_COLUMN.values()}
    dropped = [n for n in range(3, _core.NUM_FAPS + 1)
               if n not in covered and np.any(values[:, n - 1])]
    if dropped:
        notes.append(f"FAP{'s' * (len(dropped) > 1)} {', '.join(map(str, dropped))} not "
                     "written: no ARKit shape moves them")
    mask = np.asarray(track.mask)
    if mask[:, :2].any():
        notes.append("visemes and expressions (FAPs 1, 2) not written: ARKit has no such shapes")
    if len(residual):
        worst = int(np.argmax(residual))
        notes.append(f"fit residual: mean {residual.mean():.3f}, largest {residual[worst]:.3f} "
                     f"(frame {worst}), in units of a whole shape")
    return notes


def read_track(path):
    """Decode a .fap file; format errors name the file and line."""
    try:
        return _core.decode_fap(str(path))
    except ValueError as exc:  # FapFormatError is a ValueError carrying "file:line: reason"
        raise FapmuscleError(str(exc)) from None
    except OSError as exc:
        raise FapmuscleError(f"{path}: {exc.strerror or exc}") from None


def write_atomic(path, text):
    """Write `text` to `path` through a temporary file beside it, renamed over it when whole:
    never a half-written file."""
    path = os.fspath(path)
    tmp = f"{path}.{os.getpid()}.tmp"
    try:
        with open(tmp, "x", encoding="utf-8", newline="\n") as f:
            f.write(text)
        os.replace(tmp, path)
    except OSError as exc:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise FapmuscleError(f"{path}: cannot be written ({exc.strerror or exc})") from None
