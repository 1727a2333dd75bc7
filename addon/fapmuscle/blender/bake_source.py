"""The FAP values a bake or an export reads: the rig's animatable properties obj.fapmuscle.faps,
sampled from their F-curves (what the import keyed, or what an animator edited or keyed by hand)
at the frames asked for. A property without a curve holds its current value."""

import zlib

import numpy as np

from ..errors import FapmuscleError
from ..fap_names import zeros
from . import bake_fcurves
from .properties import LOW_LEVEL_FAPS

PREFIX = "fapmuscle.faps."
VISEME_FIELDS = ("viseme_select1", "viseme_select2", "viseme_blend")
EXPRESSION_FIELDS = ("expression_select1", "expression_intensity1", "expression_select2",
                     "expression_intensity2")
SELECT_FIELDS = {"viseme_select1", "viseme_select2", "expression_select1", "expression_select2"}
LOW = [(f["number"] - 1, f["name"]) for f in LOW_LEVEL_FAPS]


def scene_fps(scene):
    return scene.render.fps / scene.render.fps_base


def keyed_range(obj):
    """(first, last) frame keyed on any FAP property, or None when none is keyed."""
    lo, hi = None, None
    for fcs in bake_fcurves.curves_of(obj, PREFIX).values():
        for fc in fcs:
            if len(fc.keyframe_points):
                a, b = fc.range()
                lo = a if lo is None else min(lo, a)
                hi = b if hi is None else max(hi, b)
    return None if lo is None else (int(round(lo)), int(round(hi)))


def keys_stamp(obj):
    """A checksum of every key on the FAP properties: a bake's report is stale once it changes
    (a new import, or curves edited since)."""
    crc = 0
    for path, fcs in sorted(bake_fcurves.curves_of(obj, PREFIX).items()):
        for fc in fcs:
            co = np.empty(2 * len(fc.keyframe_points), dtype=np.float32)
            fc.keyframe_points.foreach_get("co", co)
            crc = zlib.crc32(co.tobytes(), zlib.crc32(path.encode(), crc))
    return crc


def nothing_to_bake(obj):
    """True when no FAP property is keyed and every one is at 0 (the neutral face)."""
    if keyed_range(obj) is not None:
        return False
    props = obj.fapmuscle.faps
    names = [name for _, name in LOW] + list(VISEME_FIELDS) + list(EXPRESSION_FIELDS)
    return all(float(getattr(props, name)) == 0.0 for name in names)


def bake_range(obj, scene, frame_start=None, frame_end=None):
    """The frames to bake: the given range, else the keyed FAP range, else the scene's."""
    keyed = keyed_range(obj)
    start = frame_start if frame_start is not None else (keyed or (scene.frame_start,))[0]
    end = frame_end if frame_end is not None else (keyed[1] if keyed else scene.frame_end)
    if end < start:
        raise FapmuscleError(f"the frame range {start}..{end} is empty")
    return int(start), int(end)


def _field(curves, props, name, frames):
    fcs = curves.get(PREFIX + name)
    if fcs:
        v = bake_fcurves.sample(fcs[0], frames)
        return (np.round(v) if name in SELECT_FIELDS else v), True
    value = float(getattr(props, name))
    return np.full(len(frames), value), value != 0.0


def sample_faps(obj, frames):
    """The FAP values at `frames` (scene frames, fractional allowed) as a dict of arrays:
    values (F, NUM_FAPS) (column i = FAP i+1), mask (F, NUM_FAPS) bool (keyed or non-zero), viseme (F, 3),
    expression (F, 4)."""
    frames = np.asarray(frames, dtype=np.float64)
    n = len(frames)
    curves = bake_fcurves.curves_of(obj, PREFIX)
    props = obj.fapmuscle.faps
    values = zeros(n)
    mask = np.zeros(values.shape, dtype=bool)
    for i, name in LOW:
        values[:, i], mask[:, i] = _field(curves, props, name, frames)
    viseme = np.zeros((n, 3))
    expression = np.zeros((n, 4))
    for j, name in enumerate(VISEME_FIELDS):
        viseme[:, j], used = _field(curves, props, name, frames)
        mask[:, 0] |= used
    for j, name in enumerate(EXPRESSION_FIELDS):
        expression[:, j], used = _field(curves, props, name, frames)
        mask[:, 1] |= used
    return dict(values=values, mask=mask, viseme=viseme, expression=expression)
