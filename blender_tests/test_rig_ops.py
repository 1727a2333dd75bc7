"""Rig operators one by one: failures report and leave the scene unchanged, feature points
round-trip through JSON and .fdp, presets, animated sliders drive the preview, the face's
orientation option, and `bin/fapmuscle rig` end to end."""

import json
import subprocess
import tempfile
from pathlib import Path

import bpy
import numpy as np

from support import ROOT
from test_rig_samplehead import activate, import_sample_head, key_positions, mesh_co, ok

from fapmuscle.blender import fp_files, presets, rig_store, workflow  # noqa: E402
from fapmuscle.core import _core  # noqa: E402


def _raises(fn, *words):
    try:
        fn()
    except RuntimeError as exc:  # bpy.ops turns an ERROR report into RuntimeError
        msg = str(exc)
        assert all(w in msg for w in words), msg
        return msg
    raise AssertionError(f"{fn} did not fail")


def _sample_with_points(tmp, vertices=3000):
    from fapmuscle.samplehead import write_fp_json

    obj, parts, _, head = import_sample_head(vertices, tmp)
    fp = Path(tmp) / "fp.json"
    write_fp_json(head, fp)
    activate(obj)
    return obj, parts, fp


def test_failed_steps_leave_the_scene_unchanged():
    bpy.ops.mesh.primitive_cube_add()
    cube = bpy.context.object
    before = mesh_co(cube).copy()
    _raises(lambda: bpy.ops.fapmuscle.detect_points(), "Cube")
    assert len(cube.fapmuscle.feature_points) == 0 and cube.data.shape_keys is None
    with tempfile.TemporaryDirectory() as tmp:
        bad = Path(tmp) / "bad.json"
        bad.write_text('{"feature_points": {"2.1": {"vertex": 99}}}')
        _raises(lambda: bpy.ops.fapmuscle.import_points(filepath=str(bad)), "2.1", "99")
        bad.write_text('{"feature_points": {"2.1": ')
        _raises(lambda: bpy.ops.fapmuscle.import_points(filepath=str(bad)), "bad.json:1")
    assert len(cube.fapmuscle.feature_points) == 0
    assert not bpy.ops.fapmuscle.build_rig.poll(), "build_rig must need feature points"
    assert np.array_equal(mesh_co(cube), before)


def test_points_roundtrip_json_and_fdp():
    with tempfile.TemporaryDirectory() as tmp:
        obj, _, fp = _sample_with_points(tmp)
        ok(bpy.ops.fapmuscle.import_points(filepath=str(fp)), "import_points")
        first = fp_files.points_table(obj)
        assert first["9.3"]["vertex"] >= 0 and first["9.3"]["object"] == "skin"
        fapu = workflow.fapu(obj)
        assert fapu["MW"] > 0 and fapu["ES"] > 0 and fapu["IRISD"] > 0
        for ext in (".json", ".fdp"):
            out = Path(tmp) / f"out{ext}"
            ok(bpy.ops.fapmuscle.export_points(filepath=str(out)), f"export {ext}")
            ok(bpy.ops.fapmuscle.import_points(filepath=str(out)), f"import {ext}")
            again = fp_files.points_table(obj)
            skin = {k for k, p in first.items() if p["object"] == "skin" and p["vertex"] >= 0}
            assert skin <= set(again), sorted(skin - set(again))
            for k in skin:
                assert again[k]["vertex"] == first[k]["vertex"], k
                assert np.allclose(again[k]["co"], first[k]["co"], atol=1e-5), k
        assert "<fapu" in (Path(tmp) / "out.fdp").read_text()


def test_set_point_moves_it_onto_a_vertex():
    with tempfile.TemporaryDirectory() as tmp:
        obj, _, fp = _sample_with_points(tmp)
        ok(bpy.ops.fapmuscle.import_points(filepath=str(fp)), "import_points")
        ok(bpy.ops.fapmuscle.set_point(fdp="9.3", vertex=10), "set_point")
        p = obj.fapmuscle.feature_points["9.3"]
        assert p.vertex == 10 and np.allclose(p.co, obj.data.vertices[10].co)
        _raises(lambda: bpy.ops.fapmuscle.set_point(fdp="9.3", vertex=10 ** 7), "out of range")
        assert obj.fapmuscle.feature_points["9.3"].vertex == 10


def test_refit_keeps_the_placed_point_and_moves_the_others():
    with tempfile.TemporaryDirectory() as tmp:
        obj, _, _ = _sample_with_points(tmp)
        ok(bpy.ops.fapmuscle.detect_points(), "detect_points")
        assert not bpy.ops.fapmuscle.refit_points.poll()  # nothing placed yet
        before = rig_store.feature_points_world(obj)
        corner = obj.fapmuscle.feature_points["8.3"].vertex
        ring = {v for e in obj.data.edges if corner in e.vertices for v in e.vertices}
        moved_to = max(ring - {corner})  # a neighbour: the user nudges the lip corner
        ok(bpy.ops.fapmuscle.set_point(fdp="8.3", vertex=moved_to), "set_point")
        ok(bpy.ops.fapmuscle.refit_points(), "refit_points")
        after = rig_store.feature_points_world(obj)
        p = obj.fapmuscle.feature_points["8.3"]
        assert p.vertex == moved_to and p.confidence == 1.0
        assert json.loads(obj.fapmuscle.fit_report)["fixed"] == ["8.3"]
        assert set(after) == set(before)  # every point still there, the rest fitted again


def test_presets_and_region_settings():
    with tempfile.TemporaryDirectory() as tmp:
        obj, _, fp = _sample_with_points(tmp)
        ok(bpy.ops.fapmuscle.import_points(filepath=str(fp)), "import_points")
        ok(bpy.ops.fapmuscle.build_rig(), "build_rig")
        default = _core.RigSettings().to_dict()["regions"]
        ok(bpy.ops.fapmuscle.apply_preset(preset="firm"), "apply_preset")
        lips = obj.fapmuscle.regions["lips"]
        assert np.isclose(lips.k_s, 2 * default["lips"]["k_s"])
        token = obj.fapmuscle.rig_token
        lips.muscle_gain = 0.0
        assert obj.fapmuscle.rig_token != token, "a region edit must invalidate the cached rig"
        assert rig_store.rig_settings(obj).to_dict()["regions"]["lips"]["muscle_gain"] == 0.0
        presets.user_dir = lambda: Path(tmp) / "presets"
        ok(bpy.ops.fapmuscle.save_preset(name="mine"), "save_preset")
        ok(bpy.ops.fapmuscle.apply_preset(preset="default"), "apply_preset")
        assert np.isclose(obj.fapmuscle.regions["lips"].k_s, default["lips"]["k_s"])
        ok(bpy.ops.fapmuscle.apply_preset(preset="mine"), "apply_preset")
        assert obj.fapmuscle.regions["lips"].muscle_gain == 0.0


def test_keyframed_faps_drive_the_preview():
    with tempfile.TemporaryDirectory() as tmp:
        obj, _, fp = _sample_with_points(tmp)
        ok(bpy.ops.fapmuscle.import_points(filepath=str(fp)), "import_points")
        ok(bpy.ops.fapmuscle.build_rig(), "build_rig")
        neutral = key_positions(obj).copy()
        obj.keyframe_insert("fapmuscle.faps.open_jaw", frame=1)
        obj.fapmuscle.faps.open_jaw = 600
        obj.keyframe_insert("fapmuscle.faps.open_jaw", frame=10)
        bpy.context.scene.frame_set(1)
        assert np.abs(key_positions(obj) - neutral).max() < 1e-6
        bpy.context.scene.frame_set(10)
        assert obj.fapmuscle.faps.open_jaw == 600
        assert np.abs(key_positions(obj) - neutral).max() > 1e-3, "the animated jaw did not move"


def test_muscle_edit_is_kept_and_used():
    with tempfile.TemporaryDirectory() as tmp:
        obj, _, fp = _sample_with_points(tmp)
        ok(bpy.ops.fapmuscle.import_points(filepath=str(fp)), "import_points")
        ok(bpy.ops.fapmuscle.build_rig(), "build_rig")
        i = next(i for i, m in enumerate(obj.fapmuscle.muscles) if m.fap == 53)
        obj.fapmuscle.faps.stretch_l_cornerlip_o = 300
        moved = key_positions(obj).copy()
        obj.fapmuscle.faps.stretch_l_cornerlip_o = 0
        m = obj.fapmuscle.muscles[i]
        m.gain = 0.0
        assert m.edited
        ok(bpy.ops.fapmuscle.build_rig(), "rebuild")
        assert obj.fapmuscle.muscles[i].edited and obj.fapmuscle.muscles[i].gain == 0.0
        obj.fapmuscle.faps.stretch_l_cornerlip_o = 300
        assert not np.array_equal(key_positions(obj), moved), "the edited muscle had no effect"
        obj.fapmuscle.active_muscle = i
        ok(bpy.ops.fapmuscle.restore_muscle(), "restore_muscle")
        m = obj.fapmuscle.muscles[i]
        assert not m.edited and m.gain == 1.0
        obj.fapmuscle.faps.stretch_l_cornerlip_o = 0
        obj.fapmuscle.faps.stretch_l_cornerlip_o = 300
        assert np.allclose(key_positions(obj), moved, atol=1e-6)


def test_orientation_option():
    """A head turned to look along +X in the world: found by itself, or named by the user."""
    with tempfile.TemporaryDirectory() as tmp:
        obj, _, fp = _sample_with_points(tmp)
        obj.rotation_euler.z += np.pi / 2  # -Y -> +X
        bpy.context.view_layer.update()
        ok(bpy.ops.fapmuscle.detect_points(), "detect_points")
        r_auto = rig_store.face_rotation(obj)
        assert r_auto[1] @ np.array([-1.0, 0, 0]) > 0.95, r_auto  # face's -Y is world +X
        obj.fapmuscle.forward = "+X"
        ok(bpy.ops.fapmuscle.detect_points(), "detect_points")
        assert np.allclose(rig_store.face_rotation(obj)[1], [-1, 0, 0], atol=1e-9)


def _cli(*args):
    return subprocess.run([str(ROOT / "bin" / "fapmuscle"), *map(str, args)],
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def test_cli_rig_report():
    from fapmuscle.samplehead import generate, write_fp_json, write_obj

    with tempfile.TemporaryDirectory() as tmp:
        head = generate(vertices=2500)
        obj_path, fp, out, rep = (Path(tmp) / n for n in ("h.obj", "fp.json", "h.blend", "r.json"))
        write_obj(head, obj_path)
        write_fp_json(head, fp)
        proc = _cli("rig", obj_path, "--out", out, "--json", rep, "--fp-file", fp)
        assert proc.returncode == 0, proc.stderr + proc.stdout
        report = json.loads(rep.read_text())
        for key in ("vertices", "feature_points", "confidence", "fapu", "muscles", "warnings"):
            assert key in report, key
        assert report["vertices"] == len(head.skin_vertices) and report["muscles"] > 0
        exact = head.feature_points["9.3"]
        assert report["feature_points"]["9.3"]["vertex"] == exact["vertex"]
        assert np.allclose(report["feature_points"]["9.3"]["co"], exact["co"], atol=1e-5)
        assert out.exists()
        proc = _cli("rig", obj_path, "--out", out, "--json", rep, "--forward", "-Y")  # detect
        assert proc.returncode == 0, proc.stderr + proc.stdout
        report = json.loads(rep.read_text())
        assert report["forward"] == "-Y" and len(report["feature_points"]) > 30
        assert set(report["confidence"]) == set(report["feature_points"])
        assert report["parts"]["eyeball_l"]["kind"] == "eyeball_l", report["parts"]
        proc = _cli("rig", Path(tmp) / "missing.obj", "--out", out)
        assert proc.returncode == 2 and "missing.obj" in proc.stderr, proc.stderr


def test_moving_the_head_keeps_the_rig():
    """The rig lives in the object's own space: moving the object (and its parts with it)
    neither rebuilds the rig nor changes the deformation in local coordinates."""
    with tempfile.TemporaryDirectory() as tmp:
        obj, parts, fp = _sample_with_points(tmp)
        ok(bpy.ops.fapmuscle.find_parts(), "find_parts")
        ok(bpy.ops.fapmuscle.import_points(filepath=str(fp)), "import_points")
        ok(bpy.ops.fapmuscle.build_rig(), "build_rig")
        face = rig_store.face_rig(obj)
        obj.fapmuscle.faps.open_jaw = 500
        moved = key_positions(obj).copy()
        for p in parts:
            p.parent = obj
            p.matrix_parent_inverse = obj.matrix_world.inverted()
        obj.location = (1.0, 2.0, 3.0)
        obj.rotation_euler.z += 0.7
        bpy.context.view_layer.update()
        assert rig_store.face_rig(obj) is face, "moving the head rebuilt the rig"
        obj.fapmuscle.faps.open_jaw = 0
        obj.fapmuscle.faps.open_jaw = 500
        assert np.allclose(key_positions(obj), moved, atol=1e-6)


def test_parts_found_by_position_when_unnamed():
    with tempfile.TemporaryDirectory() as tmp:
        obj, parts, fp = _sample_with_points(tmp)
        ok(bpy.ops.fapmuscle.import_points(filepath=str(fp)), "import_points")
        names = {p.name: p for p in parts}
        for i, p in enumerate(parts):
            p.name = f"Mesh.{i:03d}"
        activate(obj)
        ok(bpy.ops.fapmuscle.find_parts(), "find_parts")
        got = {n: getattr(obj.fapmuscle, n) for n in names}
        assert got == names, {k: (v.name if v else None) for k, v in got.items()}


def test_failed_build_changes_nothing():
    with tempfile.TemporaryDirectory() as tmp:
        obj, _, fp = _sample_with_points(tmp)
        ok(bpy.ops.fapmuscle.import_points(filepath=str(fp)), "import_points")
        a, b = obj.data.edges[100].vertices  # the core refuses a zero-length edge
        obj.data.vertices[a].co = obj.data.vertices[b].co
        before = {k: tuple(getattr(obj.fapmuscle, k)) for k in ("rig_matrix", "face_rotation")}
        msg = _raises(lambda: bpy.ops.fapmuscle.build_rig(), "could not be built")
        assert not obj.fapmuscle.is_rig and obj.data.shape_keys is None, msg
        assert not obj.fapmuscle.rig_matrix_set and not obj.fapmuscle.muscles
        assert before == {k: tuple(getattr(obj.fapmuscle, k)) for k in before}
        assert not [o for o in bpy.data.objects if o.type == "EMPTY"]


def test_settings_from_another_core_version_still_load():
    with tempfile.TemporaryDirectory() as tmp:
        obj, _, fp = _sample_with_points(tmp)
        ok(bpy.ops.fapmuscle.import_points(filepath=str(fp)), "import_points")
        ok(bpy.ops.fapmuscle.build_rig(), "build_rig")
        stored = json.loads(obj.fapmuscle.solver_json)
        stored["retired_setting"] = 1.0
        stored["max_iterations"] = 3
        obj.fapmuscle.solver_json = json.dumps(stored)
        assert rig_store.rig_settings(obj).max_iterations == 3
        rig_store.face_rig(obj)


def test_regions_are_vertex_groups_to_paint():
    with tempfile.TemporaryDirectory() as tmp:
        obj, _, fp = _sample_with_points(tmp)
        ok(bpy.ops.fapmuscle.import_points(filepath=str(fp)), "import_points")
        ok(bpy.ops.fapmuscle.build_rig(), "build_rig")
        face = rig_store.face_rig(obj)
        groups = {g.name for g in obj.vertex_groups}
        assert {"FAP lips", "FAP nose", "FAP jaw"} <= groups, groups
        derived = np.asarray(face.regions)
        assert np.array_equal(rig_store.region_weights(obj), derived)
        lip = int(np.nonzero(derived == list(_core.REGIONS).index("lips"))[0][0])
        obj.vertex_groups["FAP cheeks"].add([lip], 1.0, "REPLACE")  # paint it
        obj.vertex_groups["FAP lips"].add([lip], 0.2, "REPLACE")
        ok(bpy.ops.fapmuscle.build_rig(), "rebuild")
        again = np.asarray(rig_store.face_rig(obj).regions)
        assert again[lip] == list(_core.REGIONS).index("cheeks")
        assert np.sum(again != derived) == 1
        ok(bpy.ops.fapmuscle.build_rig(reset_regions=True), "rebuild, reset regions")
        assert np.array_equal(rig_store.region_weights(obj), derived)


def test_check_says_what_is_wrong():
    import bmesh

    from fapmuscle.blender import mesh_check

    with tempfile.TemporaryDirectory() as tmp:
        obj, _, _ = _sample_with_points(tmp)
        findings, _ = mesh_check.check(obj)
        assert not [f for f in findings if f["severity"] != "info"], findings
        obj.modifiers.new("Subdivision", "SUBSURF")
        bm = bmesh.new()
        bm.from_mesh(obj.data)
        bmesh.ops.create_cube(bm, size=0.01)  # a loose part
        bm.to_mesh(obj.data)
        bm.free()
        obj.rotation_euler.z += np.pi / 2  # now it looks along +X
        bpy.context.view_layer.update()
        ok(bpy.ops.fapmuscle.check_mesh(), "check_mesh")
        codes = {f["code"]: f for f in json.loads(obj.fapmuscle.report)}
        assert {"modifiers", "loose_parts", "orientation"} <= set(codes), codes
        assert "+X" in codes["orientation"]["message"] and codes["modifiers"]["fix"]


def _undoable(op, **kw):
    """Run op the way a click does (pushing an undo step), then undo it."""
    ok(op("EXEC_DEFAULT", True, **kw), op.idname_py())
    ok(bpy.ops.ed.undo(), "undo")


def test_every_step_undoes():
    with tempfile.TemporaryDirectory() as tmp:
        obj, _, fp = _sample_with_points(tmp)
        original = mesh_co(obj).copy()
        bpy.ops.ed.undo_push(message="start")
        _undoable(bpy.ops.fapmuscle.import_points, filepath=str(fp))
        obj = bpy.data.objects["skin"]
        assert len(obj.fapmuscle.feature_points) == 0
        ok(bpy.ops.fapmuscle.import_points("EXEC_DEFAULT", True, filepath=str(fp)), "import")
        _undoable(bpy.ops.fapmuscle.build_rig)
        obj = bpy.data.objects["skin"]
        assert not obj.fapmuscle.is_rig and obj.data.shape_keys is None
        assert not [o for o in bpy.data.objects if o.type == "EMPTY"]
        ok(bpy.ops.fapmuscle.build_rig("EXEC_DEFAULT", True), "build")
        obj = bpy.data.objects["skin"]
        obj.fapmuscle.faps.open_jaw = 400
        moved = key_positions(obj).copy()
        bpy.ops.ed.undo_push(message="jaw")
        _undoable(bpy.ops.fapmuscle.reset_neutral)
        obj = bpy.data.objects["skin"]
        assert obj.fapmuscle.faps.open_jaw == 400 and np.array_equal(key_positions(obj), moved)
        _undoable(bpy.ops.fapmuscle.apply_preset, preset="firm")
        _undoable(bpy.ops.fapmuscle.remove_rig)
        obj = bpy.data.objects["skin"]
        assert obj.fapmuscle.is_rig and np.array_equal(key_positions(obj), moved)
        obj.fapmuscle.faps.open_jaw = 0  # the restored rig still previews (cache vs undo)
        assert np.array_equal(key_positions(obj), original) or \
            np.abs(key_positions(obj) - original).max() < 1e-4


def test_plain_point_files_are_in_the_face_files_axes():
    """`{fdp: vertex}` and `{fdp: [x, y, z]}` (pose --fp-file's form): coordinates in the OBJ's
    own axes, which Blender's importer keeps as the mesh's local coordinates."""
    with tempfile.TemporaryDirectory() as tmp:
        obj, _, _, head = import_sample_head(2500, tmp)
        activate(obj)
        from fapmuscle.samplehead import to_obj_axes

        tip = head.feature_points["9.3"]
        plain = {"9.3": to_obj_axes([tip["co"]])[0].tolist(), "2.1":
                 head.feature_points["2.1"]["vertex"]}
        path = Path(tmp) / "plain.json"
        path.write_text(json.dumps(plain))
        ok(bpy.ops.fapmuscle.import_points(filepath=str(path)), "import_points")
        world = rig_store.feature_points_world(obj)
        assert np.allclose(world["9.3"], tip["co"], atol=1e-5), (world["9.3"], tip["co"])
        assert obj.fapmuscle.feature_points["9.3"].vertex == tip["vertex"]  # snapped onto it
        assert np.allclose(world["2.1"], head.feature_points["2.1"]["co"], atol=1e-5)


def test_moving_the_pivot_empties_moves_the_rig():
    with tempfile.TemporaryDirectory() as tmp:
        obj, parts, fp = _sample_with_points(tmp)
        ok(bpy.ops.fapmuscle.import_points(filepath=str(fp)), "import_points")
        ok(bpy.ops.fapmuscle.build_rig(), "build_rig")
        rig = obj.fapmuscle
        assert rig.eye_center_l is not None and rig.jaw_pivot is not None
        before = rig_store.face_rig(obj).eye_centers["eyeball_l"]
        m = rig.eye_center_l.matrix_world.copy()
        m.translation.z += 0.003  # 3 mm up in the world (the empty is parented to the head)
        rig.eye_center_l.matrix_world = m
        bpy.context.view_layer.update()
        after = rig_store.face_rig(obj).eye_centers["eyeball_l"]
        assert abs((after[2] - before[2]) - 0.003) < 1e-6, (before, after)


def test_lips_from_neutral_is_a_rig_setting_in_the_panel():
    """The FAP Animation panel's switch: on (the default), a lower-lip FAP sent with the jaw
    puts the lip where it says; off, the lip moves that far past where the jaw took it. It is
    kept in the .blend's rig settings and rebuilds the rig."""
    with tempfile.TemporaryDirectory() as tmp:
        obj, parts, fp = _sample_with_points(tmp)
        ok(bpy.ops.fapmuscle.find_parts(), "find_parts")
        ok(bpy.ops.fapmuscle.import_points(filepath=str(fp)), "import_points")
        ok(bpy.ops.fapmuscle.build_rig(), "build_rig")
        assert obj.fapmuscle.faps_from_neutral and rig_store.rig_settings(obj).faps_from_neutral
        vi = obj.fapmuscle.feature_points["2.3"].vertex
        f = np.zeros(68)
        f[2], f[4] = 400, -300  # open_jaw, raise_b_midlip

        def lip_height():
            rig = rig_store.face_rig(obj)
            rig.evaluate(np.zeros(68))
            return rig.evaluate(f)["skin"][vi][2], rig.fapu["MNS"]

        on, mns = lip_height()
        obj.fapmuscle.faps_from_neutral = False
        assert not rig_store.rig_settings(obj).faps_from_neutral
        off, _ = lip_height()
        assert off < on - 0.1 * 300 * mns, (on, off)  # the jaw's carry on top
        obj.fapmuscle.faps_from_neutral = True
        assert lip_height()[0] == on
