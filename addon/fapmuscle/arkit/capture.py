"""Reads a Live Link Face / Face Cap CSV recording: a header row naming the columns
(`Timecode,BlendShapeCount,EyeBlinkLeft,...,TongueOut,HeadYaw,...,RightEyeRoll`), then one row
per captured frame with its timecode `HH:MM:SS:FF.mmm` (FF the frame within the second, .mmm a
fraction of a frame). Columns are matched by name (any case, any order); the 52 shapes and
Timecode are required, BlendShapeCount and the head and eye rotations optional. A BOM, CRLF
line endings and, in a file separated by ';', comma decimals are read as meant. Anything else
wrong raises CaptureError naming the line and column: the whole file is read before anything is
used, so a bad file is never half imported."""

import re

import numpy as np

from ..errors import FapmuscleError
from .table import NAMES

TIMECODE = "Timecode"
COUNT = "BlendShapeCount"
HEAD = ("HeadYaw", "HeadPitch", "HeadRoll")
LEFT_EYE = ("LeftEyeYaw", "LeftEyePitch", "LeftEyeRoll")
RIGHT_EYE = ("RightEyeYaw", "RightEyePitch", "RightEyeRoll")
ROTATIONS = HEAD + LEFT_EYE + RIGHT_EYE  # radians, ARKit's face axes
COLUMN_OF_SHAPE = {n: n[0].upper() + n[1:] for n in NAMES}  # eyeBlinkLeft -> EyeBlinkLeft
TIMECODE_RATES = (24, 25, 30, 48, 50, 60)  # the rates a timecode's frame field can count to
RATE_SNAP = 0.02  # a measured capture rate within 2% of a timecode rate is taken as that rate
WEIGHT_RANGE = (0.0, 1.0)
_TIMECODE_RE = re.compile(r"^(\d+):(\d\d):(\d\d)[:;](\d+)([.,]\d+)?$")


class CaptureError(FapmuscleError):
    pass


class Capture:
    """times (F,) seconds from the first row; weights (F, 52) in NAMES order, clamped to 0..1;
    rotations {column: (F,) radians} for the rotation columns present; fps the capture rate;
    timecode_fps the rate the timecodes count frames in; notes: what was repaired."""

    def __init__(self, times, weights, rotations, fps, timecode_fps, notes):
        self.times, self.weights, self.rotations = times, weights, rotations
        self.fps, self.timecode_fps, self.notes = fps, timecode_fps, notes

    @property
    def frames(self):
        return len(self.times)


def _where(line, col=None, name=None):
    at = f"line {line}"
    if col is not None:
        at += f", column {col + 1}" + (f" ({name})" if name else "")
    return at


def _columns(header, line):
    """{canonical column name: index} from the header cells."""
    known = {c.lower(): c for c in (TIMECODE, COUNT, *COLUMN_OF_SHAPE.values(), *ROTATIONS)}
    index = {}
    for i, cell in enumerate(header):
        name = known.get(cell.strip().lower())
        if name is None:
            raise CaptureError(f"{_where(line, i)}: unknown column '{cell.strip()}' (expected "
                               f"{TIMECODE}, {COUNT}, the 52 ARKit shapes and the head and eye "
                               f"rotations)")
        if name in index:
            raise CaptureError(f"{_where(line, i)}: column {name} is also column "
                               f"{index[name] + 1}")
        index[name] = i
    missing = [c for c in (TIMECODE, *COLUMN_OF_SHAPE.values()) if c not in index]
    if missing:
        raise CaptureError(f"{_where(line)}: missing column{'s' * (len(missing) > 1)} "
                           f"{', '.join(missing)}")
    return index


def _timecode(text, where):
    m = _TIMECODE_RE.match(text.strip())
    if m is None:
        raise CaptureError(f"{where}: timecode '{text.strip()}' is not HH:MM:SS:FF.mmm")
    h, mi, s, ff = (int(g) for g in m.groups()[:4])
    if mi > 59 or s > 59:
        raise CaptureError(f"{where}: timecode '{text.strip()}' has minutes or seconds past 59")
    return h * 3600 + mi * 60 + s, ff + float((m.group(5) or "0").replace(",", "."))


def _number(text, where, decimal_comma):
    cell = text.strip()
    if not cell:
        raise CaptureError(f"{where}: the cell is empty")
    try:
        v = float(cell.replace(",", ".") if decimal_comma else cell)
    except ValueError:
        raise CaptureError(f"{where}: '{cell}' is not a number") from None
    if not np.isfinite(v):
        raise CaptureError(f"{where}: '{cell}' is not a finite number")
    return v


def _timecode_rate(frame_fields, given):
    top = max(frame_fields)
    if given:
        if top >= given:
            raise CaptureError(f"a timecode counts frame {top:g}, past the given rate {given:g}")
        return float(given)
    for rate in TIMECODE_RATES:
        if top < rate:
            return float(rate)
    raise CaptureError(f"a timecode counts frame {top:g}: no timecode rate goes that high")


def _capture_rate(times, timecode_fps):
    if len(times) < 2:
        return timecode_fps
    measured = 1.0 / float(np.median(np.diff(times)))
    for rate in (*TIMECODE_RATES, 2 * timecode_fps):
        if abs(measured - rate) <= RATE_SNAP * rate:
            return float(rate)
    return measured


def parse(text, timecode_fps=None, source="<capture>"):
    """A Capture from the CSV text (a leading BOM is dropped); timecode_fps: the timecodes'
    frame rate, else the lowest usual rate their frame fields fit."""
    lines = [(i + 1, ln) for i, ln in enumerate(text.lstrip("\ufeff").splitlines()) if ln.strip()]
    if not lines:
        raise CaptureError(f"{source}: the file is empty")
    head_line, header = lines[0]
    sep = ";" if ";" in header and "," not in header else ","
    try:
        cols = _columns(header.split(sep), head_line)
        rows = lines[1:]
        if not rows:
            raise CaptureError(f"{_where(head_line)}: a header and no frames")
        seconds, frame_fields = [], []
        values = np.empty((len(rows), len(cols)))
        order = sorted(cols, key=cols.get)
        for r, (line, raw) in enumerate(rows):
            cells = raw.split(sep)
            if len(cells) != len(cols):
                hint = " (comma decimals? separate the columns with ';')" \
                    if sep == "," and len(cells) > len(cols) else ""
                raise CaptureError(f"{_where(line)}: {len(cells)} cells, the header has "
                                   f"{len(cols)} columns{hint}")
            for name in order:
                i = cols[name]
                where = _where(line, i, name)
                if name == TIMECODE:
                    whole, ff = _timecode(cells[i], where)
                    seconds.append(whole)
                    frame_fields.append(ff)
                else:
                    values[r, i] = _number(cells[i], where, sep == ";")
        tc_fps = _timecode_rate(frame_fields, timecode_fps)
        times = np.array(seconds, dtype=np.float64) + np.array(frame_fields) / tc_fps
        for r in range(1, len(times)):
            if times[r] <= times[r - 1]:
                what = "goes backwards" if times[r] < times[r - 1] else "repeats"
                raise CaptureError(f"{_where(rows[r][0], cols[TIMECODE], TIMECODE)}: the "
                                   f"timecode {what} (line {rows[r - 1][0]})")
    except CaptureError as exc:
        raise CaptureError(f"{source}: {exc}") from None
    return _capture(values, cols, times, tc_fps, [ln for ln, _ in rows], timecode_fps is None)


def _capture(values, cols, times, tc_fps, line_numbers, rate_guessed):
    weights = values[:, [cols[COLUMN_OF_SHAPE[n]] for n in NAMES]]
    notes = []
    lo, hi = WEIGHT_RANGE
    for j in np.flatnonzero(((weights < lo) | (weights > hi)).any(axis=0)):
        bad = np.flatnonzero((weights[:, j] < lo) | (weights[:, j] > hi))
        notes.append(f"{COLUMN_OF_SHAPE[NAMES[j]]}: {len(bad)} value{'s' * (len(bad) > 1)} "
                     f"outside {lo:g}..{hi:g} clamped (first on line {line_numbers[bad[0]]})")
    rotations = {c: values[:, cols[c]] for c in ROTATIONS if c in cols}
    if rate_guessed and times[-1] - times[0] < 1.0:
        notes.append(f"the recording is shorter than a second: its timecode rate "
                     f"{tc_fps:g} is a guess (give the rate)")
    return Capture(times - times[0], np.clip(weights, lo, hi), rotations,
                   _capture_rate(times, tc_fps), tc_fps, notes)


def read(path, timecode_fps=None):
    try:
        with open(path, "rb") as f:
            raw = f.read()
    except OSError as exc:
        raise CaptureError(f"{path}: {exc.strerror or exc}") from exc
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise CaptureError(f"{path}: not UTF-8 text (byte {exc.start})") from None
    return parse(text, timecode_fps, source=str(path))
