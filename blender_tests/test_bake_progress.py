"""What the bake shows before, while and after it runs: why it is greyed out, frames done and
time left for the status bar, and a report the panel drops once the FAP keys change."""

import bpy

from test_bake import import_and_bake, rigged_head, xface


def test_progress_counts_frames_and_time_left():
    from fapmuscle.blender import bake_run, fap_import
    from fapmuscle.blender.ops_bake import status_text

    obj = rigged_head(1200)
    track = fap_import.read_track(xface("joy.fap"))
    fap_import.import_track(obj, track, bpy.context.scene, start_frame=1, fps_policy="SET_SCENE")
    bake = bake_run.Bake(obj, bpy.context.scene)
    seen = [bake.progress() for _ in bake.run()]
    assert seen[0] == (0, track.frames, None) and seen[-1][:2] == (track.frames, track.frames)
    assert seen[-1][2] == 0.0 and any(0 < d < track.frames and t > 0 for d, _, t in seen)
    assert status_text(16, 108, 3.4) == ("Baking FAP animation: 16/108 frames, about 3 s left "
                                         "(Esc cancels)")
    assert status_text(0, 108, None) == "Baking FAP animation: 0/108 frames (Esc cancels)"


def test_the_report_goes_stale_when_the_keys_change():
    from fapmuscle.blender import bake_source, bake_write

    obj = rigged_head(1200)
    _, rep = import_and_bake(obj, xface("joy.fap"), "auto")
    assert bake_write.record(obj)["keys_stamp"] == bake_source.keys_stamp(obj)
    fc = bake_source.bake_fcurves.curves_of(obj, bake_source.PREFIX)["fapmuscle.faps.open_jaw"][0]
    fc.keyframe_points[3].co.y += 10  # an edit in the Graph Editor
    assert bake_write.record(obj)["keys_stamp"] != bake_source.keys_stamp(obj)
    import_and_bake(obj, xface("anger.fap"), "auto")
    assert bake_write.record(obj)["keys_stamp"] == bake_source.keys_stamp(obj)
    stamp = bake_source.keys_stamp(obj)
    from fapmuscle.blender import fap_import

    track = fap_import.read_track(xface("joy.fap"))  # a new import after the bake
    fap_import.import_track(obj, track, bpy.context.scene, start_frame=1, fps_policy="SET_SCENE")
    assert bake_source.keys_stamp(obj) != stamp


def test_greyed_out_bake_says_why():
    from fapmuscle.blender.ops_bake import why_not

    assert why_not(bpy.context) == "Select a face mesh"
    try:
        bpy.ops.fapmuscle.bake()
        raise AssertionError("the bake should be greyed out")
    except RuntimeError as exc:  # Blender puts the poll message in the error
        assert "Select a face mesh" in str(exc), exc
    bpy.ops.mesh.primitive_plane_add()
    assert "has no face rig" in why_not(bpy.context)
    obj = rigged_head(1200)
    bpy.context.view_layer.objects.active = obj
    assert why_not(bpy.context) is None
