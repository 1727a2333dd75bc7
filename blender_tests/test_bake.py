"""Bake on the project's sample head, headless: every shared .fap in both modes, the scene at a
frame against the core's solve, re-bake, failure and cancel leaving the scene as it was."""

import tempfile
from pathlib import Path

import bpy
import numpy as np

from support import SHARED, Skip

TMP = Path(tempfile.mkdtemp(prefix="fapmuscle_bake_test_"))
_blends = {}
FLOAT_SLACK = 2e-6  # shape keys and key values are float32: relative to the head diagonal


def rigged_head(vertices=1200):
    """The sample head at `vertices`, rigged with the generator's exact feature points, opened
    fresh from a .blend made once per Blender process; returns the rigged object."""
    path = _blends.get(vertices)
    if path is None:
        from fapmuscle.samplehead import generate, write_fp_json, write_obj

        from fapmuscle.blender.jobs.rig import rig_face

        head = generate(vertices=vertices)
        obj_path, fp_path = TMP / f"head{vertices}.obj", TMP / f"head{vertices}.json"
        write_obj(head, str(obj_path))
        write_fp_json(head, str(fp_path))
        bpy.ops.wm.read_homefile(use_empty=True)
        rig_face(str(obj_path), fp_file=str(fp_path))
        path = TMP / f"rig{vertices}.blend"
        bpy.ops.wm.save_as_mainfile(filepath=str(path), copy=True)
        _blends[vertices] = path
    bpy.ops.wm.open_mainfile(filepath=str(path))
    return next(o for o in bpy.context.scene.objects if o.type == "MESH" and o.fapmuscle.is_rig)


def shared_tracks():
    d = SHARED / "data" / "fap"
    files = sorted(d.rglob("*.fap")) if d.exists() else []
    if not files:
        raise Skip(f"no .fap files under {d} (tests read ../shared/data beside the checkout)")
    return files


def xface(name):
    p = SHARED / "data" / "fap" / "xface" / name
    if not p.exists():
        raise Skip(f"{p} is absent")
    return p


def evaluated_face(obj, ob=None):
    """Evaluated vertex positions of `ob` (default obj) in the rig's face axes."""
    from fapmuscle.blender import rig_store

    ob = ob or obj
    dg = bpy.context.evaluated_depsgraph_get()
    mesh = ob.evaluated_get(dg).data
    co = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    return rig_store.local_to_face(obj, co.reshape(-1, 3), ob)


def reference(obj, track):
    """The core's solve of every frame of `track` as the bake runs it: in order from the neutral
    face (the skin solve is warm-started, so the history is part of the answer)."""
    from fapmuscle.blender import rig_store

    rig = rig_store.face_rig(obj)
    rig.evaluate(np.zeros(68))
    return {k: np.array(v) for k, v in rig.evaluate_track_parts(track).items()}


def scene_error(obj, frame, ref, i):
    """Largest vertex distance (relative to the head diagonal) between the scene at `frame` and
    frame i of the reference solve, for the skin and for each baked part."""
    from fapmuscle.blender import bake_write, rig_store

    bpy.context.scene.frame_set(frame)
    rep = bake_write.record(obj)
    d = rep["head_diagonal"]
    skin = np.linalg.norm(evaluated_face(obj) - ref["skin"][i], axis=1).max() / d
    parts = {}
    for name, ob in rig_store.rig_parts(obj).items():
        if name in ref and name in rep["parts"]:
            parts[name] = np.linalg.norm(evaluated_face(obj, ob) - ref[name][i], axis=1).max() / d
    return skin, parts


def reference_neutral(obj):
    from fapmuscle.blender import rig_store

    return rig_store.local_to_face(obj, rig_store.neutral_positions(obj))


def import_and_bake(obj, path, mode, **kw):
    from fapmuscle.blender import bake_run, fap_import

    track = fap_import.read_track(path)
    fap_import.import_track(obj, track, bpy.context.scene, start_frame=1,
                            fps_policy="SET_SCENE", source=str(path))
    return track, bake_run.bake(obj, bpy.context.scene, mode=mode, **kw)


def snapshot(obj):
    """What a failed or cancelled bake must leave untouched."""
    from fapmuscle.blender import rig_store

    out = {"actions": sorted(a.name for a in bpy.data.actions),
           "record": obj.get("fapmuscle_bake")}
    for ob in [obj] + list(rig_store.rig_parts(obj).values()):
        keys = ob.data.shape_keys
        out[ob.name] = None if keys is None else [
            (kb.name, kb.value, np.array([v.co[:] for v in kb.data[:50]]).round(7).tobytes())
            for kb in keys.key_blocks]
        ad = keys.animation_data if keys is not None else None
        out[ob.name + ":curves"] = None if ad is None or ad.action is None else sorted(
            (fc.data_path, len(fc.keyframe_points)) for fc in ad.action.fcurves)
    return out


# ---------------------------------------------------------------------------------------- tests
def test_every_shared_track_bakes_in_both_modes():
    files = shared_tracks()
    obj = rigged_head(1200)
    from fapmuscle.blender import bake_source

    scene = bpy.context.scene
    for path in files:
        for mode in ("basis", "exact"):
            track, rep = import_and_bake(obj, path, mode)
            where = f"{path.name} ({mode})"
            assert rep["frames"] == track.frames, where
            assert (scene.frame_start, scene.frame_end) == (1, track.frames), where
            assert abs(bake_source.scene_fps(scene) - track.fps) < 1e-9, where
            assert rep["fps"] == track.fps, where
            for k in ("shape_keys", "fcurves", "seconds", "max_error", "mean_error",
                      "unsupported_faps"):
                assert k in rep, (where, k)
            assert rep["mean_error"] <= rep["max_error"], where
            if mode == "exact":
                assert rep["bound_met"] and rep["max_error"] <= rep["bound"], where
            # the scene at one frame against the solve for that frame
            i = track.frames // 2
            err, parts = scene_error(obj, i + 1, reference(obj, track), i)
            limit = rep["max_error"] if mode == "basis" else rep["bound"]
            assert err <= limit + FLOAT_SLACK, (where, err, limit)
            for name, e in parts.items():
                assert e <= rep["parts"][name]["max_error"] + FLOAT_SLACK, (where, name, e)
                assert rep["parts"][name]["max_error"] <= rep["tolerance"], (where, name)


def test_scene_matches_the_solve_at_every_frame_in_both_modes():
    path = xface("joy.fap")
    obj = rigged_head(1200)
    for mode in ("basis", "exact"):
        track, rep = import_and_bake(obj, path, mode)
        limit = rep["max_error"] if mode == "basis" else rep["bound"]
        assert rep["shape_keys"] > 0 and rep["fcurves"] == rep["shape_keys"]
        assert rep["keys"] == rep["shape_keys"] * track.frames
        ref = reference(obj, track)
        for i in range(0, track.frames, 7):
            err, parts = scene_error(obj, i + 1, ref, i)
            assert err <= limit + FLOAT_SLACK, (mode, i, err, limit)
            for name, e in parts.items():
                assert e <= rep["parts"][name]["max_error"] + FLOAT_SLACK, (mode, name, i, e)
    # eyeballs and teeth move as rigid bodies; the report's Kabsch residual says so
    for name in ("eyeball_l", "eyeball_r", "teeth_upper", "teeth_lower"):
        if name in rep["parts"]:
            assert rep["parts"][name]["rigid_residual"] < 1e-6, (name, rep["parts"][name])


def test_basis_mode_makes_one_key_per_fap_used_and_reports_a_real_error():
    path = xface("anger.fap")
    obj = rigged_head(1200)
    track, rep = import_and_bake(obj, path, "basis")
    names = [kb.name for kb in obj.data.shape_keys.key_blocks if kb.name.startswith("fap:")]
    from fapmuscle.core import _core

    used = {f["name"] for f in _core.fap_table()
            if (track.values[:, f["number"] - 1] != 0).any() and f["number"] > 2}
    keyed = set(n[4:] for n in names)
    assert keyed <= used, keyed - used
    # a FAP used but not keyed on the skin moves no skin vertex (eyeball FAPs move the eyeballs)
    from fapmuscle.blender import rig_store

    rig = rig_store.face_rig(obj)
    table = {f["name"]: f["number"] for f in _core.fap_table()}
    for name in used - keyed:
        faps = np.zeros(68)
        faps[table[name] - 1] = np.abs(track.values[:, table[name] - 1]).max()
        rig.evaluate(np.zeros(68))
        moved = np.linalg.norm(np.array(rig.evaluate(faps)["skin"]) - reference_neutral(obj),
                               axis=1).max()
        assert moved <= 1e-8 * rep["head_diagonal"], (name, moved)
    # the muscles and the skin solve are not linear: the mix departs from the solve
    assert 0 < rep["mean_error"] < rep["max_error"] < 0.05


def test_exact_mode_bound_follows_the_tolerance():
    path = xface("joy.fap")
    obj = rigged_head(1200)
    _, loose = import_and_bake(obj, path, "exact", tolerance=1e-3)
    _, tight = import_and_bake(obj, path, "exact", tolerance=1e-4, max_shapes=200)
    assert loose["bound_met"] and tight["bound_met"], (loose, tight)
    assert loose["max_error"] <= 1e-3 and tight["max_error"] <= 1e-4
    assert tight["shape_keys"] > loose["shape_keys"]


def test_rebake_replaces_the_previous_bake():
    path = xface("joy.fap")
    obj = rigged_head(1200)
    import_and_bake(obj, path, "exact")
    _, rep = import_and_bake(obj, path, "basis")
    keys = obj.data.shape_keys
    names = [kb.name for kb in keys.key_blocks]
    assert not [n for n in names if n.startswith("fap:svd") or n.startswith("fap~")], names
    curves = [fc.data_path for fc in keys.animation_data.action.fcurves]
    skin_keys = rep["shape_keys"] - sum(p["shape_keys"] for p in rep["parts"].values())
    assert len(curves) == len([n for n in names if n.startswith("fap:")]) == skin_keys
    assert all(f'key_blocks["{n}"].value' in curves for n in names if n.startswith("fap:"))
    orphans = [a.name for a in bpy.data.actions if a.users == 0 and a.get("fapmuscle")]
    assert not orphans, orphans


def test_a_failed_bake_leaves_the_scene_as_it_was():
    from fapmuscle.blender import bake_fcurves, bake_run

    path = xface("joy.fap")
    obj = rigged_head(1200)
    import_and_bake(obj, path, "basis")  # a previous bake that must survive
    before = snapshot(obj)
    real = bake_fcurves.write_curve
    calls = []

    def failing(*a, **kw):
        calls.append(1)
        if len(calls) == 5:
            raise RuntimeError("disk full (test)")
        return real(*a, **kw)

    bake_fcurves.write_curve = failing
    try:
        bake_run.bake(obj, bpy.context.scene, mode="exact")
        raise AssertionError("the bake should have failed")
    except RuntimeError as exc:
        assert "disk full" in str(exc)
    finally:
        bake_fcurves.write_curve = real
    after = snapshot(obj)
    assert after == before, [(k, v, after.get(k)) for k, v in before.items() if v != after.get(k)]


def test_a_first_bake_that_fails_removes_the_shape_keys_it_created():
    from fapmuscle.blender import bake_fcurves, bake_run, fap_import, rig_store

    obj = rigged_head(1200)
    obj.fapmuscle.preview = False  # no preview key either: the mesh has no shape keys at all
    fap_import.import_track(obj, fap_import.read_track(xface("joy.fap")), bpy.context.scene)
    targets = [obj] + list(rig_store.rig_parts(obj).values())
    for ob in targets:
        ob.shape_key_clear()
    n_actions = len(bpy.data.actions)
    real = bake_fcurves.write_curve
    bake_fcurves.write_curve = lambda *a, **kw: (_ for _ in ()).throw(RuntimeError("boom"))
    try:
        bake_run.bake(obj, bpy.context.scene, mode="basis")
        raise AssertionError("the bake should have failed")
    except RuntimeError as exc:
        assert "boom" in str(exc)
    finally:
        bake_fcurves.write_curve = real
    assert all(ob.data.shape_keys is None for ob in targets)
    assert len(bpy.data.actions) == n_actions


def test_a_cancelled_bake_changes_nothing():
    from fapmuscle.blender import bake_run, fap_import

    obj = rigged_head(1200)
    fap_import.import_track(obj, fap_import.read_track(xface("fear.fap")), bpy.context.scene)
    before = snapshot(obj)
    steps = bake_run.Bake(obj, bpy.context.scene, mode="exact").run(chunk=4)
    for _, frac in zip(range(5), steps):
        assert 0 <= frac < 1
    steps.close()  # what Esc does in the modal operator
    assert snapshot(obj) == before


def test_edited_fap_curves_rebake():
    from fapmuscle.blender import bake_fcurves, bake_run, bake_source

    path = xface("joy.fap")
    obj = rigged_head(1200)
    track, _ = import_and_bake(obj, path, "basis")
    fc = bake_fcurves.curves_of(obj, bake_source.PREFIX + "open_jaw")[
        bake_source.PREFIX + "open_jaw"][0]
    kp = fc.keyframe_points[19]  # frame 20
    kp.co.y = kp.handle_left.y = kp.handle_right.y = 400.0
    fc.update()
    rep = bake_run.bake(obj, bpy.context.scene, mode="exact")
    from fapmuscle.core import _core

    values = track.values.copy()
    values[19, 2] = 400.0
    edited = _core.FapTrack(track.fps, values, mask=track.mask, viseme=track.viseme,
                            expression=track.expression)
    ref = reference(obj, edited)
    err, _ = scene_error(obj, 20, ref, 19)
    assert err <= rep["bound"] + FLOAT_SLACK
    moved = np.linalg.norm(ref["skin"][19] - reference(obj, track)["skin"][19], axis=1).max()
    assert moved / rep["head_diagonal"] > 10 * rep["bound"]  # the edit shows


def test_the_bake_operator_runs_and_reports():
    from fapmuscle.blender import bake_write, compat, fap_import

    assert hasattr(bpy.types, "FAPMUSCLE_PT_animation")  # the sidebar panel is registered
    obj = rigged_head(1200)
    fap_import.import_track(obj, fap_import.read_track(xface("pride.fap")), bpy.context.scene)
    bpy.context.view_layer.objects.active = obj
    bpy.context.scene.fapmuscle_bake.mode = "EXACT"
    with compat.temp_override(bpy.context, object=obj, active_object=obj):
        assert bpy.ops.fapmuscle.bake() == {"FINISHED"}
    rep = bake_write.record(obj)
    assert rep["mode"] == "exact" and rep["shape_keys"] > 0
    with compat.temp_override(bpy.context, object=obj, active_object=obj):
        assert bpy.ops.fapmuscle.remove_bake() == {"FINISHED"}
    assert not [kb for kb in obj.data.shape_keys.key_blocks if kb.name.startswith("fap:")]
    assert bake_write.record(obj) is None


def test_unsupported_faps_are_reported():
    from fapmuscle.blender import bake_run, fap_import, rig_store

    obj = rigged_head(1200)
    rig = rig_store.face_rig(obj)
    unsupported = dict(rig.unsupported_faps)
    if not unsupported:
        obj.fapmuscle.tongue = None  # without a tongue part the tongue FAPs cannot show
        rig = rig_store.face_rig(obj)
        unsupported = dict(rig.unsupported_faps)
    assert unsupported, "the rig reports no unsupported FAP even without a tongue"
    fap = min(unsupported)
    from fapmuscle.core import _core

    values = np.zeros((3, 68))
    values[:, fap - 1] = [0, 100, 200]
    values[:, 2] = [0, 200, 400]  # open_jaw, which every rig shows
    track = _core.FapTrack(25.0, values)
    s = fap_import.import_track(obj, track, bpy.context.scene)
    assert str(fap) in s["unsupported_faps"], s
    rep = bake_run.bake(obj, bpy.context.scene, mode="basis")
    assert str(fap) in rep["unsupported_faps"]


def test_frames_that_keep_folds_or_saturate_are_reported():
    from fapmuscle.blender import bake_run, fap_import
    from fapmuscle.core import _core

    obj = rigged_head(1200)
    values = np.zeros((4, 68))
    values[1, 2] = 300  # open_jaw: clean
    values[2, 36] = 405  # squeeze_l_eyebrow at 45%: locality first, a few polygons stay folded
    values[3, 4] = 1860  # raise_b_midlip at its range end: the lower lip through the upper;
    values[3, 3] = 600  # lower_t_midlip at its end: the upper lip down through it. Each stops
    # at its own limit, which does not keep the two from folding the lips together.
    fap_import.import_track(obj, _core.FapTrack(25.0, values), bpy.context.scene)
    rep = bake_run.bake(obj, bpy.context.scene, mode="exact")
    assert rep["folded_frames"] == [3, 4], rep["folded_frames"]
    assert rep["saturated_frames"] == [4], rep["saturated_frames"]
    text = bake_run.summary(rep)
    assert "2 frames keep folded polygons (first: frame 3" in text
    assert "1 frames saturated (first: frame 4" in text


def test_a_part_the_new_track_leaves_still_loses_its_old_keys():
    from fapmuscle.blender import bake_run, fap_import, rig_store
    from fapmuscle.core import _core

    obj = rigged_head(1200)
    import_and_bake(obj, xface("joy.fap"), "exact")  # moves the eyeballs (yaw/pitch FAPs)
    parts = rig_store.rig_parts(obj)
    moved = [n for n, ob in parts.items() if ob.data.shape_keys is not None and any(
        kb.name.startswith("fap:") for kb in ob.data.shape_keys.key_blocks)]
    assert moved, "joy.fap moves some part"
    values = np.zeros((4, 68))
    values[:, 30] = [0, 100, 200, 100]  # raise_l_i_eyebrow: the skin only
    fap_import.import_track(obj, _core.FapTrack(25.0, values), bpy.context.scene)
    rep = bake_run.bake(obj, bpy.context.scene, mode="basis")
    for name, ob in parts.items():
        keys = ob.data.shape_keys
        names = [kb.name for kb in keys.key_blocks] if keys is not None else []
        n_bake = len([n for n in names if n.startswith("fap:")])
        assert n_bake == rep["parts"][name]["shape_keys"], (name, names)
        if keys is not None and keys.animation_data and keys.animation_data.action:
            paths = [fc.data_path for fc in keys.animation_data.action.fcurves]
            assert len([p for p in paths if 'key_blocks["fap:' in p]) == n_bake, (name, paths)
    assert any(rep["parts"][n]["shape_keys"] == 0 for n in moved), rep["parts"]
