"""The main job's scene: the sample head rigged with detected points, a sample track baked over
the track's frame range, and a rendered contact sheet of the right size."""

import struct
import tempfile
from pathlib import Path

import bpy
import numpy as np
from support import ROOT

TRACK = ROOT / "sample_scenes" / "tracks" / "expressions.fap"


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG"
    return struct.unpack(">II", head[16:24])


def evaluated(obj, scene, frame):
    scene.frame_set(frame)
    ev = obj.evaluated_get(bpy.context.evaluated_depsgraph_get())
    mesh = ev.to_mesh()
    co = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    ev.to_mesh_clear()
    return co.reshape(-1, 3)


def shape_key_range(obj):
    action = obj.data.shape_keys.animation_data.action
    return tuple(round(v) for v in action.frame_range)


def test_sample_scene_is_baked_over_the_track_and_renders_a_sheet():
    from build_scene import build
    from fapmuscle.blender import rig_store
    from fapmuscle.blender.jobs import render
    from fapmuscle.core import _core
    from fapmuscle.samplehead import generate, write_fp_json, write_obj

    track = _core.decode_fap(str(TRACK))
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        head = generate(vertices=2500)
        write_obj(head, str(tmp / "head.obj"))
        write_fp_json(head, str(tmp / "head.json"))
        rep = build(str(tmp / "head.obj"), str(tmp / "head.json"), str(TRACK),
                    str(tmp / "sample.blend"), "basis")
        assert rep["frames"] == track.frames

        bpy.ops.wm.open_mainfile(filepath=str(tmp / "sample.blend"))
        scene = bpy.context.scene
        face = next(o for o in scene.objects if rig_store.is_rigged(o))
        assert (scene.frame_start, scene.frame_end) == (1, track.frames)
        assert scene.render.fps / scene.render.fps_base == track.fps
        first, last = shape_key_range(face)
        assert first <= 1 and last >= track.frames, (first, last)
        assert scene.camera is not None

        # the baked face moves at the height of the first expression
        rest = evaluated(face, scene, 1)
        peak = evaluated(face, scene, 18)
        assert np.abs(peak - rest).max() > 1e-3 * face.dimensions.length
        render.main(str(tmp / "sample.blend"), str(tmp), size=40, samples=1, anim=False)
        assert png_size(tmp / "contact_sheet.png") == (7 * 40, 3 * 40)
        assert png_size(tmp / "before_after.png") == (6 * 40, 3 * 40)
