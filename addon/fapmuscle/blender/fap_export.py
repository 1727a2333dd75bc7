"""File > Export > MPEG-4 FAP (.fap): the rig's keyed FAP properties as a .fap track at a chosen
frame rate (68-token masks, integer values), readable by the decoder and by other players.
`export_track` is the plain function the operator and the `export` job call."""

import math
import os

import bpy
import numpy as np
from bpy.props import BoolProperty, FloatProperty, StringProperty
from bpy_extras.io_utils import ExportHelper

from ..core import _core
from ..errors import FapmuscleError
from . import bake_source, ops_common, rig_store

REGISTER_ORDER = 65


def export_track(obj, scene, path, fps=None, frame_start=None, frame_end=None):
    """Sample the keyed FAP values over the keyed range (or the one given) at `fps` (default the
    scene's), round them to integers and write `path`. Returns a summary dict."""
    if not rig_store.is_rigged(obj):
        raise FapmuscleError(f"'{obj.name}' has no FAP Muscle rig to export FAPs from")
    start, end = bake_source.bake_range(obj, scene, frame_start, frame_end)
    src_fps = bake_source.scene_fps(scene)
    fps = float(fps or src_fps)
    if not fps > 0:
        raise FapmuscleError(f"the export frame rate must be > 0, not {fps}")
    n = int(math.floor((end - start) / src_fps * fps + 1e-6)) + 1
    frames = start + np.arange(n) * (src_fps / fps)
    s = bake_source.sample_faps(obj, frames)
    track = _core.FapTrack(fps, np.round(s["values"]), mask=s["mask"],
                           viseme=np.round(s["viseme"]), expression=np.round(s["expression"]),
                           name=os.path.basename(path))
    try:
        _core.write_fap(track, str(path))
    except (OSError, ValueError) as exc:
        raise FapmuscleError(f"{path}: {exc}") from exc
    return dict(file=str(path), frames=n, fps=fps, frame_start=start, frame_end=end,
                faps=int(s["mask"][0, 2:].sum()), viseme=bool(s["mask"][:, 0].any()),
                expression=bool(s["mask"][:, 1].any()))


class FAPMUSCLE_OT_export_fap(bpy.types.Operator, ExportHelper):
    """Export the rig's keyed FAP values as an MPEG-4 FAP track"""
    bl_idname = "fapmuscle.export_fap"
    bl_label = "Export FAP Track"

    filename_ext = ".fap"
    filter_glob: StringProperty(default="*.fap", options={"HIDDEN"})
    fps: FloatProperty(name="Frame rate", default=25.0, min=0.1, max=1000.0,
                       description="Frames per second of the written track")
    use_scene_range: BoolProperty(name="Scene range", default=False,
                                  description="Export the scene's frame range instead of the "
                                              "range keyed on the FAPs")

    @classmethod
    def poll(cls, context):
        return ops_common.poll_rig(context)

    def invoke(self, context, event):
        self.fps = bake_source.scene_fps(context.scene)
        return ExportHelper.invoke(self, context, event)

    def execute(self, context):
        obj = ops_common.face_object(context)
        sc = context.scene
        rng = (sc.frame_start, sc.frame_end) if self.use_scene_range else (None, None)
        status, s = ops_common.run(self, export_track, obj, sc, self.filepath, self.fps, *rng)
        if s is not None:
            self.report({"INFO"}, f"wrote {s['frames']} frames at {s['fps']:g} fps, "
                                  f"{s['faps']} FAPs to {s['file']}")
        return status


def _menu(self, context):
    self.layout.operator(FAPMUSCLE_OT_export_fap.bl_idname, text="MPEG-4 FAP (.fap)")


CLASSES = (FAPMUSCLE_OT_export_fap,)


def register_extra():
    bpy.types.TOPBAR_MT_file_export.append(_menu)


def unregister_extra():
    bpy.types.TOPBAR_MT_file_export.remove(_menu)
