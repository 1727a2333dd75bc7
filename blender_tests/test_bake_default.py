"""The default bake plays back what the preview shows (auto: basis within the tolerance, else
exact); an explicit basis bake past the tolerance warns with the fix; a bake with nothing keyed is
refused and leaves the scene as it was."""

import bpy

from test_bake import FLOAT_SLACK, rigged_head, reference, scene_error, shared_tracks, snapshot
from test_bake import import_and_bake, xface


def _refused(obj, words):
    from fapmuscle.blender import bake_run
    from fapmuscle.errors import FapmuscleError

    before = snapshot(obj)
    try:
        bake_run.bake(obj, bpy.context.scene)
    except FapmuscleError as exc:
        assert all(w in str(exc) for w in words), str(exc)
    else:
        raise AssertionError("the bake should have been refused")
    assert snapshot(obj) == before


def test_nothing_keyed_is_refused():
    obj = rigged_head(1200)
    _refused(obj, ("nothing to bake", "Import a track", "key the preview sliders"))
    bpy.context.view_layer.objects.active = obj
    try:
        bpy.ops.fapmuscle.bake(mode="SCENE")
        raise AssertionError("the operator should have refused")
    except RuntimeError as exc:  # background Blender raises what the operator reports
        assert "nothing to bake" in str(exc), exc


def test_keys_that_stay_neutral_bake_nothing_and_say_so():
    from fapmuscle.blender import bake_run

    obj = rigged_head(1200)
    faps = obj.fapmuscle.faps
    for frame in (1, 10):
        faps.keyframe_insert("open_jaw", frame=frame)  # keyed, but at 0 throughout
    rep = bake_run.bake(obj, bpy.context.scene)
    assert rep["shape_keys"] == 0 and "stays at 0 in frames 1..10" in rep["warning"], rep


def test_the_default_bake_of_every_shared_track_is_within_the_tolerance():
    obj = rigged_head(1200)
    for path in shared_tracks():
        track, rep = import_and_bake(obj, path, "auto")
        where = f"{path.name}: {rep['mode']}, basis mix {rep['basis_error']}"
        assert rep["requested_mode"] == "auto" and rep["mode"] in ("basis", "exact"), where
        assert rep["max_error"] <= rep["tolerance"], where
        assert rep["warning"] is None or rep["shape_keys"] == 0, where
        if rep["mode"] == "exact":
            assert rep["basis_error"] > rep["tolerance"], where
        i = track.frames // 2
        err, _ = scene_error(obj, i + 1, reference(obj, track), i)
        assert err <= rep["tolerance"] + FLOAT_SLACK, (where, err)


def test_the_scene_setting_defaults_to_auto():
    from fapmuscle.blender import bake_run

    assert bpy.context.scene.fapmuscle_bake.mode == "AUTO" == bake_run.DEFAULTS["mode"]


def test_a_basis_bake_past_the_tolerance_warns_with_the_fix():
    from fapmuscle.blender import bake_run, bake_write

    obj = rigged_head(1200)
    _, rep = import_and_bake(obj, xface("joy.fap"), "basis")
    assert rep["max_error"] > rep["tolerance"], rep["max_error"]
    assert "Exact" in rep["warning"] and "over the tolerance" in rep["warning"]
    assert "WARNING" in bake_run.summary(rep)
    assert bake_write.record(obj)["warning"] == rep["warning"]  # what the panel shows
    _, rep = import_and_bake(obj, xface("joy.fap"), "exact")
    assert rep["warning"] is None
