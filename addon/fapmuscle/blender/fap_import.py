"""File > Import > MPEG-4 FAP (.fap): decode a track, key its values on the rig's FAP properties
(obj.fapmuscle.faps, one F-curve per FAP used, editable in the Graph Editor) from a start frame,
with the frame-rate policy the user chose; then, optionally, bake. `import_track` is the plain
function the operator, the panel and the `bake` job call."""

import json
import os

import bpy
from bpy.props import BoolProperty, EnumProperty, IntProperty, StringProperty
from bpy_extras.io_utils import ImportHelper

from .. import fap_names
from ..core import _core
from ..errors import FapmuscleError
from . import bake_fcurves, bake_source, compat, ops_common, ops_bake, rig_store

REGISTER_ORDER = 65
TRACK_RECORD = "fapmuscle_track"  # custom property on the rig: what was imported (JSON)
FOLDER_PROP = "fapmuscle_fap_folder"  # on the scene: where the file browser opens next time
FPS_ITEMS = [
    ("RESAMPLE", "Resample to scene", "Resample the track to the scene's frame rate"),
    ("SET_SCENE", "Set scene rate", "Set the scene's frame rate and range to the track's"),
]
SELECTS = bake_source.SELECT_FIELDS


def read_track(path):
    """Decode a .fap file; format errors name the file and line."""
    try:
        return _core.decode_fap(str(path))
    except ValueError as exc:  # FapFormatError is a ValueError carrying "file:line: reason"
        raise FapmuscleError(str(exc)) from exc
    except OSError as exc:
        raise FapmuscleError(f"{path}: {exc.strerror or exc}") from exc


def set_scene_rate(scene, fps):
    """scene fps = fps, as an integer rate and a base (29.97 -> 30 / 1.001)."""
    whole = max(1, int(round(fps)))
    scene.render.fps = whole
    scene.render.fps_base = whole / fps


def used_columns(track):
    """Low-level FAP columns the track transmits or sets."""
    mask, values = track.mask, track.values
    return [i for i in range(fap_names.FIRST_LOW_LEVEL - 1, fap_names.NUM_FAPS) if mask[:, i].any() or (values[:, i] != 0).any()]


def import_track(obj, track, scene, start_frame=1, fps_policy="SET_SCENE", fit_range=True,
                 source=""):
    """Key `track` on obj.fapmuscle.faps from start_frame; returns the summary dict."""
    if not rig_store.is_rigged(obj):
        raise FapmuscleError(f"'{obj.name}' has no FAP Muscle rig: build one first")
    if track.frames < 1:
        raise FapmuscleError(f"{source or track.name}: the track has no frames")
    source_fps = float(track.fps)
    if fps_policy == "SET_SCENE":
        set_scene_rate(scene, source_fps)
    elif fps_policy == "RESAMPLE":
        fps = bake_source.scene_fps(scene)
        if abs(fps - source_fps) > 1e-9:
            track = track.resample(fps)
    else:
        raise FapmuscleError(f"unknown frame-rate policy '{fps_policy}'")
    n = track.frames
    frames = [start_frame + i for i in range(n)]
    values, mask = track.values, track.mask
    cols = used_columns(track)
    names = {n - 1: name for n, name in fap_names.NAME.items()}

    act = bake_fcurves.new_action(f"{obj.name} FAP track", obj,
                                  drop=lambda p: p.startswith(bake_source.PREFIX))
    try:
        fcurves = bake_fcurves.compat.action_fcurves(act, obj)
        for i in cols:
            bake_fcurves.write_curve(fcurves, bake_source.PREFIX + names[i], frames, values[:, i],
                                     group="FAP")
        high = []
        if mask[:, 0].any():
            high += [(f, track.viseme[:, j]) for j, f in enumerate(bake_source.VISEME_FIELDS)]
        if mask[:, 1].any():
            high += [(f, track.expression[:, j])
                     for j, f in enumerate(bake_source.EXPRESSION_FIELDS)]
        for field, col in high:
            bake_fcurves.write_curve(fcurves, bake_source.PREFIX + field, frames, col,
                                     group="FAP high-level",
                                     interpolation="CONSTANT" if field in SELECTS else "LINEAR")
    except BaseException:
        bake_fcurves.discard_action(act)
        raise
    # the track replaces every FAP value: the ones it does not key go back to 0 (with the live
    # preview paused, or each of the 73 properties would re-evaluate the rig)
    preview = obj.fapmuscle.preview
    if preview:
        obj.fapmuscle.preview = False
    rig_store.clear_faps(obj)
    bake_fcurves.swap_action(obj, act)
    if preview:
        obj.fapmuscle.preview = True
    if fps_policy == "SET_SCENE" or fit_range:
        scene.frame_start, scene.frame_end = frames[0], frames[-1]

    unsupported = {}
    try:
        table = rig_store.face_rig(obj).unsupported_faps or {}
        used = {i + 1 for i in cols} | ({1} if mask[:, 0].any() else set()) | \
            ({2} if mask[:, 1].any() else set())
        unsupported = {int(k): str(v) for k, v in table.items() if int(k) in used}
    except FapmuscleError as exc:
        unsupported = {0: f"the rig could not be built: {exc}"}
    summary = dict(
        file=os.path.basename(source) if source else track.name, frames=n,
        fps=bake_source.scene_fps(scene), source_fps=source_fps, start_frame=frames[0],
        end_frame=frames[-1], fps_policy=fps_policy,
        faps_used=[names[i] for i in cols] + (["viseme"] if mask[:, 0].any() else []) +
        (["expression"] if mask[:, 1].any() else []),
        unsupported_faps={str(k): f"{names.get(k - 1, 'FAP')}: {v}" if k else v
                          for k, v in sorted(unsupported.items())},
        fcurves=len(cols) + len(high))
    obj[TRACK_RECORD] = json.dumps(summary, sort_keys=True)
    return summary


def summary_lines(s):
    lines = [f"{s['file']}: {s['frames']} frames at {s['fps']:g} fps "
             f"(track {s['source_fps']:g} fps), frames {s['start_frame']}..{s['end_frame']}, "
             f"{len(s['faps_used'])} FAPs used"]
    for k, why in s["unsupported_faps"].items():
        lines.append(f"FAP {k} cannot be shown on this rig: {why}")
    return lines


_ITEMS = []  # Blender keeps no reference to dynamic enum items: this module must


def _rig_items(self, context):
    _ITEMS[:] = [(o.name, o.name, "") for o in context.scene.objects if rig_store.is_rigged(o)]
    if not _ITEMS:
        _ITEMS.append(("", "(no rigged face)", ""))
    return _ITEMS


class FAPMUSCLE_OT_import_fap(bpy.types.Operator, ImportHelper):
    """Import an MPEG-4 FAP track onto a rigged face: key the FAP values (then bake)"""
    bl_idname = "fapmuscle.import_fap"
    bl_label = "Import FAP Track"
    bl_options = ops_common.OPTIONS

    filename_ext = ".fap"
    filter_glob: StringProperty(default="*.fap", options={"HIDDEN"})
    rig: EnumProperty(name="Rigged face", items=_rig_items,
                      description="The face the track animates")
    start_frame: IntProperty(name="Start frame", default=1,
                             description="Scene frame of the track's first frame")
    fps_policy: EnumProperty(name="Frame rate", items=FPS_ITEMS, default="SET_SCENE")
    fit_range: BoolProperty(name="Fit scene range", default=True,
                            description="Set the scene's frame range to the imported frames")
    bake: EnumProperty(name="Then bake", default="NONE", items=[
        ("NONE", "Don't bake", "Only key the FAP properties (bake later from the panel)")]
        + ops_bake.MODE_ITEMS)

    @classmethod
    def poll(cls, context):
        if context.mode == "OBJECT":
            return True
        cls.poll_message_set("Switch to Object Mode to import a FAP track")
        return False

    def invoke(self, context, event):
        obj = ops_common.face_object(context)
        if obj is not None and rig_store.is_rigged(obj):
            self.rig = obj.name
        self.start_frame = context.scene.frame_start
        folder = getattr(context.scene, FOLDER_PROP)
        if folder and os.path.isdir(bpy.path.abspath(folder)):
            self.filepath = os.path.join(bpy.path.abspath(folder), "")
        return ImportHelper.invoke(self, context, event)

    def execute(self, context):
        obj = context.scene.objects.get(self.rig)
        if obj is None or not rig_store.is_rigged(obj):
            self.report({"ERROR"}, "choose a rigged face to import the track onto")
            return {"CANCELLED"}

        def go():
            track = read_track(self.filepath)
            return import_track(obj, track, context.scene, self.start_frame, self.fps_policy,
                                self.fit_range, source=self.filepath)

        status, summary = ops_common.run(self, go)
        if summary is None:
            return status
        setattr(context.scene, FOLDER_PROP, os.path.dirname(self.filepath))
        for line in summary_lines(summary):
            self.report({"INFO"}, line)
        if self.bake != "NONE":
            with compat.temp_override(context, object=obj, active_object=obj):
                bpy.ops.fapmuscle.bake("INVOKE_DEFAULT", mode=self.bake)
        return {"FINISHED"}


def _menu(self, context):
    self.layout.operator(FAPMUSCLE_OT_import_fap.bl_idname, text="MPEG-4 FAP (.fap)")


CLASSES = (FAPMUSCLE_OT_import_fap,)


def register_extra():
    setattr(bpy.types.Scene, FOLDER_PROP, StringProperty(
        name="FAP track folder", subtype="DIR_PATH",
        description="The folder the last .fap track was imported from"))
    bpy.types.TOPBAR_MT_file_import.append(_menu)


def unregister_extra():
    bpy.types.TOPBAR_MT_file_import.remove(_menu)
    delattr(bpy.types.Scene, FOLDER_PROP)
