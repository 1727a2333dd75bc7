"""`bin/fapmuscle export` inside Blender: open RIG.blend, write its keyed FAPs as a .fap track."""

from pathlib import Path

import bpy

from ...errors import FapmuscleError
from .. import fap_export, rig_store


def main(rig, out, fps=None, object_name=None):
    try:
        bpy.ops.wm.open_mainfile(filepath=str(rig))
    except RuntimeError as exc:
        raise FapmuscleError(f"{rig}: cannot be opened ({exc})") from exc
    rigged = [o for o in bpy.context.scene.objects if rig_store.is_rigged(o)]
    if object_name:
        rigged = [o for o in rigged if o.name == object_name]
    if not rigged:
        raise FapmuscleError(f"{rig}: no rigged face" +
                             (f" named '{object_name}'" if object_name else "") + " in the scene")
    if len(rigged) > 1:
        raise FapmuscleError(f"{rig}: {len(rigged)} rigged faces "
                             f"({', '.join(o.name for o in rigged)}); choose one with --object")
    s = fap_export.export_track(rigged[0], bpy.context.scene, Path(out), fps=fps)
    print(f"FAPMUSCLE-OUT: wrote {s['frames']} frames at {s['fps']:g} fps "
          f"(scene frames {s['frame_start']}..{s['frame_end']}, {s['faps']} FAPs) -> {out}")
