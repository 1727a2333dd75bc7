"""A Live Link Face / Face Cap recording keyed on the timeline: the 52 weights on the ARKit shape
keys of the face and of its part objects, head rotation on the rig's head FAPs (48-50) and eye
rotation on its eyeball FAPs. With eye rotation keyed, the eyeLook* weights are not, so the eyes
turn once. The capture is read whole first (arkit/capture.py); nothing is written unless all of
it can be."""

import json
import os

import numpy as np

from ..arkit import table, timeline
from ..core import _core
from ..errors import FapmuscleError
from . import bake_fcurves, bake_source, fap_import, rig_store

RECORD = "fapmuscle_capture"  # custom property on the face: what was imported (JSON)
EYE_LOOK = tuple(n for n in table.NAMES if n.startswith("eyeLook"))
_FAP_NAMES = {f["number"]: f["name"] for f in _core.fap_table()}


def _shape_path(name):
    return f'key_blocks["{name}"].value'


_SHAPE_PATHS = frozenset(_shape_path(n) for n in table.NAMES)


def _shape_objects(obj):
    """[(object, [ARKit names it has])]: the face and its rig's parts holding ARKit keys."""
    others = list(rig_store.rig_parts(obj).values()) if rig_store.is_rigged(obj) else []
    out = []
    for ob in [obj] + others:
        keys = ob.data.shape_keys if ob.type == "MESH" else None
        names = [n for n in table.NAMES if keys is not None and n in keys.key_blocks]
        if names:
            out.append((ob, names))
    return out


def _frame_rate(scene, capture, fps_policy):
    if fps_policy == "SET_SCENE":
        return capture.fps, False
    if fps_policy == "RESAMPLE":
        return bake_source.scene_fps(scene), True
    raise FapmuscleError(f"unknown frame-rate policy '{fps_policy}'")


def import_capture(obj, capture, scene, start_frame=1, fps_policy="SET_SCENE", smoothing=0.0,
                   eye_rotation=True, fit_range=True, source=""):
    """Key `capture` on obj (see the module's docstring); returns the summary dict."""
    targets = _shape_objects(obj)
    if not targets:
        raise FapmuscleError(f"'{obj.name}' has no ARKit shape keys: bake the ARKit shapes first")
    fps, resample = _frame_rate(scene, capture, fps_policy)
    keys = timeline.lay_out(capture, fps, start_frame, resample, smoothing)
    rigged = rig_store.is_rigged(obj)
    faps = keys.faps if rigged else {}
    if not eye_rotation:
        faps = {n: v for n, v in faps.items() if n not in timeline.EYE_FAPS}
    skip = set(EYE_LOOK) if timeline.EYE_FAPS & set(faps) else set()
    frames = keys.frames

    actions = []
    try:
        for ob, names in targets:
            key = ob.data.shape_keys
            act = bake_fcurves.new_action(f"{ob.name} ARKit capture", key,
                                          drop=_SHAPE_PATHS.__contains__)
            actions.append((key, act))
            fcurves = bake_fcurves.compat.action_fcurves(act, key)
            for name in names:
                if name not in skip:
                    bake_fcurves.write_curve(fcurves, _shape_path(name), frames,
                                             keys.weights[:, table.NAMES.index(name)],
                                             group="ARKit capture")
        if faps:
            paths = {bake_source.PREFIX + _FAP_NAMES[n]: v for n, v in faps.items()}
            act = bake_fcurves.new_action(f"{obj.name} FAP track", obj, drop=paths.__contains__)
            actions.append((obj, act))
            fcurves = bake_fcurves.compat.action_fcurves(act, obj)
            for path, v in paths.items():
                bake_fcurves.write_curve(fcurves, path, frames, v, group="FAP")
    except BaseException:
        for _, act in actions:
            bake_fcurves.discard_action(act)
        raise
    if fps_policy == "SET_SCENE":
        fap_import.set_scene_rate(scene, fps)
    for id_data, act in actions:
        bake_fcurves.swap_action(id_data, act)
    first, last = int(np.floor(frames[0])), int(np.ceil(frames[-1]))
    if fit_range:
        scene.frame_start, scene.frame_end = first, last
    on_face = set(targets[0][1]) if targets[0][0] == obj else set()
    summary = dict(
        file=os.path.basename(source) if source else "capture", rows=capture.frames,
        keys=len(frames), capture_fps=capture.fps, timecode_fps=capture.timecode_fps,
        fps=fps, start_frame=first, end_frame=last, smoothing=smoothing,
        objects={ob.name: len([n for n in names if n not in skip]) for ob, names in targets},
        faps=sorted(_FAP_NAMES[n] for n in faps),
        missing_shapes=[n for n in table.NAMES if n not in on_face],
        eye_look_from="eyeball FAPs" if skip else "eyeLook* shapes", notes=list(capture.notes))
    if not rigged and capture.rotations:
        summary["notes"].append("head and eye rotation not keyed: the face has no FAP rig")
    obj[RECORD] = json.dumps(summary, sort_keys=True)
    return summary


def summary_lines(s):
    lines = [f"{s['file']}: {s['rows']} rows at {s['capture_fps']:g} fps -> {s['keys']} keys at "
             f"{s['fps']:g} fps, frames {s['start_frame']}..{s['end_frame']}, "
             f"{len(s['faps'])} FAPs, eyeLook from {s['eye_look_from']}"]
    if s["missing_shapes"]:
        lines.append(f"the face has no shape key for {', '.join(s['missing_shapes'])}")
    return lines + s["notes"]
