"""File > Import / Export MPEG-4 FAP (.fap) on a rigged sample head: frame-rate policies, start
frame, keyed FAP properties, summary, and the round trip import -> export -> decode."""

import tempfile
from pathlib import Path

import bpy
import numpy as np

from test_bake import rigged_head, shared_tracks, xface

TMP = Path(tempfile.mkdtemp(prefix="fapmuscle_io_test_"))


def _decode(path):
    from fapmuscle.core import _core

    return _core.decode_fap(str(path))


def test_round_trip_gives_the_same_values_at_every_frame():
    from fapmuscle.blender import fap_export, fap_import

    obj = rigged_head(1200)
    obj.fapmuscle.preview = False  # keeps the test about the keys, not the preview
    files = shared_tracks()
    multi = [p for p in files if _decode(p).frames > 1]
    picked = multi + [p for p in files if p not in multi][::10]
    scene = bpy.context.scene
    for path in picked:
        src = fap_import.read_track(path)
        fap_import.import_track(obj, src, scene, start_frame=1, fps_policy="SET_SCENE")
        out = TMP / ("rt_" + path.name.replace(" ", "_"))
        fap_export.export_track(obj, scene, out, fps=src.fps)
        back = _decode(out)
        assert back.frames == src.frames, path.name
        assert back.fps == src.fps, path.name
        np.testing.assert_array_equal(back.values, src.values, err_msg=path.name)
        used = src.mask.any(axis=0)
        if used[0]:
            np.testing.assert_array_equal(back.viseme, src.viseme, err_msg=path.name)
        if used[1]:
            np.testing.assert_array_equal(back.expression, src.expression, err_msg=path.name)
        text = out.read_text().splitlines()
        assert len(text[1].split()) == 68, "masks have 68 tokens"


def test_set_scene_rate_and_range_from_a_start_frame():
    from fapmuscle.blender import bake_fcurves, bake_source, fap_import

    obj = rigged_head(1200)
    scene = bpy.context.scene
    scene.render.fps, scene.render.fps_base = 30, 1.0
    src = fap_import.read_track(xface("joy.fap"))
    s = fap_import.import_track(obj, src, scene, start_frame=10, fps_policy="SET_SCENE",
                                source=str(xface("joy.fap")))
    assert bake_source.scene_fps(scene) == src.fps == 25
    assert (scene.frame_start, scene.frame_end) == (10, 10 + src.frames - 1)
    assert s["frames"] == src.frames and s["start_frame"] == 10
    assert "open_jaw" in s["faps_used"]
    fc = bake_fcurves.curves_of(obj, "fapmuscle.faps.open_jaw")["fapmuscle.faps.open_jaw"][0]
    assert len(fc.keyframe_points) == src.frames
    for i in (0, 40, src.frames - 1):
        assert abs(fc.evaluate(10 + i) - src.values[i, 2]) < 1e-3
    # linear between the frames (a re-bake at sub-frames or another rate interpolates)
    mid = (src.values[40, 2] + src.values[41, 2]) / 2
    assert abs(fc.evaluate(10 + 40.5) - mid) < 1e-3
    # the keyed property drives obj.fapmuscle.faps at the frame
    scene.frame_set(10 + 40)
    assert abs(obj.fapmuscle.faps.open_jaw - src.values[40, 2]) < 1e-3


def test_resample_to_the_scene_rate():
    from fapmuscle.blender import bake_source, fap_import

    obj = rigged_head(1200)
    scene = bpy.context.scene
    scene.render.fps, scene.render.fps_base = 50, 1.0
    src = fap_import.read_track(xface("fear.fap"))
    s = fap_import.import_track(obj, src, scene, start_frame=1, fps_policy="RESAMPLE")
    want = src.resample(50.0)
    assert bake_source.scene_fps(scene) == 50
    assert s["frames"] == want.frames == 2 * src.frames - 1
    got = bake_source.sample_faps(obj, np.arange(1, want.frames + 1))
    np.testing.assert_allclose(got["values"], want.values, atol=1e-3)


def test_export_at_another_rate():
    from fapmuscle.blender import fap_export, fap_import

    obj = rigged_head(1200)
    scene = bpy.context.scene
    src = fap_import.read_track(xface("beg.fap"))
    fap_import.import_track(obj, src, scene, fps_policy="SET_SCENE")
    out = TMP / "beg_50.fap"
    s = fap_export.export_track(obj, scene, out, fps=2 * src.fps)
    back = _decode(out)
    assert back.fps == 2 * src.fps and back.frames == s["frames"] == 2 * src.frames - 1
    np.testing.assert_array_equal(back.values[::2], src.values)
    mid = (src.values[:-1] + src.values[1:]) / 2
    assert np.abs(back.values[1::2] - mid).max() <= 0.5 + 1e-9  # integers, linearly between


def test_hand_keyed_faps_export_without_an_import():
    from fapmuscle.blender import fap_export

    obj = rigged_head(1200)
    scene = bpy.context.scene
    faps = obj.fapmuscle.faps
    for frame, value in ((1, 0.0), (11, 300.0)):
        faps.open_jaw = value
        obj.keyframe_insert('fapmuscle.faps.open_jaw', frame=frame)
    faps.viseme_select1, faps.viseme_select2, faps.viseme_blend = 10, 10, 63
    obj.keyframe_insert('fapmuscle.faps.viseme_select1', frame=1)
    out = TMP / "hand.fap"
    fap_export.export_track(obj, scene, out)  # at the scene's rate
    back = _decode(out)
    assert back.fps == scene.render.fps / scene.render.fps_base and back.frames == 11
    assert back.values[0, 2] == 0 and back.values[10, 2] == 300
    assert back.mask[:, 2].all() and back.mask[:, 0].all()
    assert (back.viseme[:, 0] == 10).all()


def test_bad_files_name_the_file_and_line():
    from fapmuscle.blender import fap_import
    from fapmuscle.errors import FapmuscleError

    bad = TMP / "bad.fap"
    bad.write_text("2.1 bad 25 1\n0 1 1\n0 5\n")
    try:
        fap_import.read_track(bad)
        raise AssertionError("a malformed track must not import")
    except FapmuscleError as exc:
        assert "bad.fap:2" in str(exc), str(exc)
    try:
        fap_import.read_track(TMP / "missing.fap")
        raise AssertionError("a missing track must not import")
    except FapmuscleError as exc:
        assert "missing.fap" in str(exc)


def test_import_operator_and_menus():
    obj = rigged_head(1200)
    path = xface("hate.fap")
    assert bpy.ops.fapmuscle.import_fap(filepath=str(path), rig=obj.name, start_frame=5,
                                        fps_policy="SET_SCENE") == {"FINISHED"}
    assert bpy.context.scene.frame_start == 5
    assert obj.animation_data.action is not None
    out = TMP / "op_export.fap"
    bpy.context.view_layer.objects.active = obj
    from fapmuscle.blender import compat

    with compat.temp_override(bpy.context, object=obj, active_object=obj):
        assert bpy.ops.fapmuscle.export_fap(filepath=str(out), fps=25) == {"FINISHED"}
    assert _decode(out).frames == _decode(path).frames
    import_menu = [f.__name__ for f in bpy.types.TOPBAR_MT_file_import._dyn_ui_initialize()]
    export_menu = [f.__name__ for f in bpy.types.TOPBAR_MT_file_export._dyn_ui_initialize()]
    assert "_menu" in import_menu and "_menu" in export_menu


