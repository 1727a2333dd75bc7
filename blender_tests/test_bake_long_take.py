"""Long takes: a generated take (every low-level FAP moving) baked exact plays back the solve
within the bound and reports its peak memory; a shape cap that keeps the bake from the bound is a
warning with the fix; a bake cancelled halfway leaves the scene, and the bake before it, as they
were."""

import bpy
import numpy as np

from test_bake import reference, rigged_head, scene_error, snapshot, TMP

FRAMES = 400
FLOAT_SLACK = 2e-6  # shape keys and key values are float32: relative to the head diagonal


def import_take(obj, frames=FRAMES):
    from fapmuscle.blender import fap_import
    from fapmuscle.core import _core
    from fapmuscle.samplehead.take import take_track

    path = TMP / f"take{frames}.fap"
    track = take_track(frames)
    _core.write_fap(track, str(path))
    fap_import.import_track(obj, fap_import.read_track(path), bpy.context.scene, start_frame=1,
                            fps_policy="SET_SCENE", source=str(path))
    return track


def test_a_generated_take_bakes_exact_within_the_bound_and_reports_its_memory():
    from fapmuscle.blender import bake_run

    obj = rigged_head(1200)
    track = import_take(obj)
    rep = bake_run.bake(obj, bpy.context.scene, mode="exact")
    assert rep["mode"] == "exact" and rep["frames"] == FRAMES
    assert rep["bound_met"] and rep["max_error"] <= rep["bound"], rep
    assert rep["warning"] is None
    assert rep["peak_memory_mb"] > 0
    ref = reference(obj, track)
    for i in (0, FRAMES // 3, FRAMES - 1):
        skin, parts = scene_error(obj, i + 1, ref, i)
        assert skin <= rep["bound"] + FLOAT_SLACK, (i, skin)
        for name, err in parts.items():
            assert err <= rep["bound"] + FLOAT_SLACK, (i, name, err)


def test_a_shape_cap_short_of_the_bound_is_a_warning_with_the_fix():
    from fapmuscle.blender import bake_run, bake_write

    obj = rigged_head(1200)
    import_take(obj)
    rep = bake_run.bake(obj, bpy.context.scene, mode="exact", max_shapes=3)
    assert not rep["bound_met"] and rep["shape_keys"] >= 3
    assert rep["max_error"] > rep["bound"]
    assert "raise Max shapes to 6" in rep["warning"] and "WARNING" in bake_run.summary(rep)
    assert rep["fix"] == {"mode": "EXACT", "max_shapes": 6}
    # The panel's fix button: the bake operator with the shapes raised, kept in the scene.
    bpy.context.view_layer.objects.active = obj
    assert bpy.ops.fapmuscle.bake(mode="EXACT", max_shapes=6) == {"FINISHED"}
    assert bpy.context.scene.fapmuscle_bake.max_shapes == 6
    again = bake_write.record(obj)
    assert "at 6 shapes" in again["warning"] and again["max_error"] < rep["max_error"]


def test_a_bake_cancelled_halfway_leaves_the_scene_and_the_last_bake_as_they_were():
    from fapmuscle.blender import bake_run

    obj = rigged_head(1200)
    import_take(obj, 120)
    bake_run.bake(obj, bpy.context.scene, mode="exact")
    import_take(obj)
    before = snapshot(obj)
    steps = bake_run.Bake(obj, bpy.context.scene, mode="exact").run(chunk=16)
    for frac in steps:
        assert 0 <= frac < 1
        if frac >= 0.5:
            break
    steps.close()  # what Esc does in the modal operator
    assert snapshot(obj) == before
    assert np.isfinite(bake_run.peak_memory_mb())
