"""The one place the bake and the FAP import write animation: new actions built aside and swapped
in at the end, F-curves written in bulk (keyframe_points.add + foreach_set), never key by key."""

import bpy
import numpy as np

from . import compat

TAG = "fapmuscle"  # custom property on the actions this add-on made
_INTERPOLATION = {"CONSTANT": 0, "LINEAR": 1, "BEZIER": 2}


def new_action(name, id_data, drop=None):
    """A new action for `id_data` holding the F-curves of its current action except those whose
    data path `drop(path)` accepts (what this write replaces). Nothing is assigned yet."""
    ad = id_data.animation_data
    old = ad.action if ad is not None else None
    if old is not None:
        act = old.copy()
        fcurves = compat.action_fcurves(act, id_data)
        for fc in [fc for fc in fcurves if drop is not None and drop(fc.data_path)]:
            fcurves.remove(fc)
    else:
        act = bpy.data.actions.new(name)
    # Renaming onto a taken name would rename the other action (Blender 3.4): take a free one
    # now, the wanted one when the old action is gone (swap_action).
    act.name = _free_name(name)
    act[TAG] = name
    act.use_fake_user = False
    return act


def _free_name(name):
    if name not in bpy.data.actions:
        return name
    i = 1
    while f"{name}.{i:03d}" in bpy.data.actions:
        i += 1
    return f"{name}.{i:03d}"


def write_curve(fcurves, data_path, frames, values, index=0, group="",
                interpolation="LINEAR"):
    """One F-curve with a key at each (frame, value); returns it."""
    frames = np.asarray(frames, dtype=np.float32)
    values = np.asarray(values, dtype=np.float32)
    try:
        fc = fcurves.new(data_path, index=index, action_group=group)
    except TypeError:  # a 4.4+ channelbag's fcurves.new() takes no group
        fc = fcurves.new(data_path, index=index)
    n = len(frames)
    kp = fc.keyframe_points
    kp.add(n)
    co = np.empty(2 * n, dtype=np.float32)
    co[0::2], co[1::2] = frames, values
    kp.foreach_set("co", co)
    # handles on the keys themselves: a Bezier edit starts from straight segments
    kp.foreach_set("handle_left", co)
    kp.foreach_set("handle_right", co)
    kp.foreach_set("interpolation", np.full(n, _INTERPOLATION[interpolation], dtype=np.int32))
    fc.update()
    return fc


def swap_action(id_data, action):
    """Assign `action` to `id_data`; the action it replaces is removed when this add-on made it
    and nothing else uses it."""
    ad = id_data.animation_data or id_data.animation_data_create()
    old = ad.action
    compat.assign_action(id_data, action)
    if old is not None and old != action and old.get(TAG) and old.users == 0:
        bpy.data.actions.remove(old)
    wanted = action.get(TAG)
    if isinstance(wanted, str) and action.name != wanted and wanted not in bpy.data.actions:
        action.name = wanted


def discard_action(action):
    if action is not None and action.users == 0:
        bpy.data.actions.remove(action)


def curves_of(id_data, prefix):
    """{data_path: [F-curves by index]} of id_data's action whose path starts with prefix."""
    ad = id_data.animation_data
    if ad is None or ad.action is None:
        return {}
    out = {}
    for fc in compat.action_fcurves(ad.action, id_data):
        if fc.data_path.startswith(prefix):
            out.setdefault(fc.data_path, []).append(fc)
    return out


def sample(fcurve, frames):
    """fcurve values at (possibly fractional) frames: one evaluate() per frame, no per-key work."""
    ev = fcurve.evaluate
    return np.fromiter((ev(float(f)) for f in frames), dtype=np.float64, count=len(frames))
