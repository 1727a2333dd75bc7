"""The whole rig workflow through the operators on the project's sample head, imported from OBJ
by Blender's own importer (which rotates the Y-up file with the object transform), at two
densities: check, parts, detection against the generator's exact points, build, every FAP
slider deforms, reset is exact, save/reopen keeps the rig, remove restores the mesh."""

import tempfile
from pathlib import Path

import bpy
import numpy as np

from fapmuscle.blender import compat, mesh_check, rig_store
from fapmuscle.blender.properties import LOW_LEVEL_FAPS, PART_NAMES

TOLERANCE = 0.05  # of the head's width


def ok(result, what):
    assert result == {"FINISHED"}, f"{what} returned {result}"


def activate(obj):
    for o in bpy.context.view_layer.objects:
        o.select_set(False)
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj


def key_positions(ob, name=rig_store.PREVIEW_KEY):
    kb = ob.data.shape_keys.key_blocks[name]
    co = np.empty(len(kb.data) * 3, dtype=np.float32)
    kb.data.foreach_get("co", co)
    return co.reshape(-1, 3)


def mesh_co(ob):
    co = np.empty(len(ob.data.vertices) * 3, dtype=np.float32)
    ob.data.vertices.foreach_get("co", co)
    return co.reshape(-1, 3)


def world_width(obj):
    """The head's width across the face (world x after the face rotation)."""
    q = rig_store.local_to_face(obj, rig_store.neutral_positions(obj))
    return float(np.ptp(q[:, 0]))


def fap_points():
    """The FDP ids some FAP moves (the points detection must find)."""
    out = set()
    for f in rig_store._core.fap_table():
        out.update(t.strip() for t in str(f["fdp"] or "").split(",") if t.strip())
    return out


def point_errors(obj, known, only_fap_points=True):
    """({fdp: distance to the known world position / head width}, [known points not found]);
    by default only the points some FAP moves (the ones detection must find)."""
    width = world_width(obj)
    found = rig_store.feature_points_world(obj)
    wanted = {k: v for k, v in known.items() if k in fap_points() or not only_fap_points}
    missing = sorted(set(wanted) - set(found))
    errors = {k: float(np.linalg.norm(np.subtract(found[k], wanted[k]))) / width
              for k in wanted if k in found}
    return errors, missing


def assert_accuracy(errors, missing, tolerance=TOLERANCE):
    bad = {k: round(e, 3) for k, e in sorted(errors.items()) if e > tolerance}
    assert not missing and not bad, (f"detection left out {missing}; points farther than "
                                     f"{tolerance:.0%} of the head width: {bad}")


def check_every_fap_deforms(obj):
    """Each low-level FAP the rig supports moves the skin or a part when its slider moves."""
    face = rig_store.face_rig(obj)
    unsupported = {int(k) for k in dict(face.unsupported_faps)}
    obs = [obj] + list(rig_store.rig_parts(obj).values())
    neutral = {ob.name: key_positions(ob).copy() for ob in obs}
    width = world_width(obj)
    faps = obj.fapmuscle.faps
    still = []
    for f in LOW_LEVEL_FAPS:
        if f["number"] in unsupported:
            continue
        lo, hi = f["range"]
        setattr(faps, f["name"], 0.5 * (hi if hi > 0 else lo))
        moved = max(float(np.abs(key_positions(ob) - neutral[ob.name]).max()) for ob in obs)
        setattr(faps, f["name"], 0.0)
        if moved < 1e-4 * width:
            still.append(f["name"])
    assert not still, f"these FAP sliders do not deform the face: {still}"
    return len(LOW_LEVEL_FAPS) - len(unsupported)


def rig_workflow(obj, others=(), known=None, cut_mouth=False, only_fap_points=True):
    """Drive the operators on `obj`; returns point_errors() of the detection (checked by the
    caller at the end, so that the rest of the workflow is tested whatever detection does)."""
    activate(obj)
    original = {ob.name: mesh_co(ob).copy() for ob in [obj, *others]}
    ok(bpy.ops.fapmuscle.check_mesh(), "check_mesh")
    if cut_mouth:
        findings, _ = mesh_check.check(obj)
        assert mesh_check.needs_mouth_cut(findings), "the check did not report the joined lips"
        n = len(obj.data.vertices)
        ok(bpy.ops.fapmuscle.cut_mouth(), "cut_mouth")
        assert len(obj.data.vertices) > n, "cut mouth split no vertices"
        original[obj.name] = mesh_co(obj).copy()
    if others:
        ok(bpy.ops.fapmuscle.find_parts(), "find_parts")
    ok(bpy.ops.fapmuscle.detect_points(), "detect_points")
    errors = point_errors(obj, known, only_fap_points) if known else ({}, [])
    ok(bpy.ops.fapmuscle.build_rig(), "build_rig")
    assert obj.fapmuscle.is_rig and len(obj.fapmuscle.muscles) > 0
    assert len(obj.fapmuscle.regions) == len(rig_store._core.REGIONS)
    check_every_fap_deforms(obj)
    obj.fapmuscle.faps.open_jaw = 400
    ok(bpy.ops.fapmuscle.reset_neutral(), "reset_neutral")
    assert obj.fapmuscle.faps.open_jaw == 0
    assert np.array_equal(key_positions(obj), original[obj.name]), "reset is not the exact mesh"
    return errors


def save_reopen_remove(path, face_name, part_names):
    """Save, reopen: the rig rebuilds from the file by itself and still deforms; then remove
    returns every mesh exactly as it was."""
    obj = bpy.data.objects[face_name]
    before = {n: mesh_co(bpy.data.objects[n]).copy() for n in [face_name, *part_names]}
    bpy.ops.wm.save_as_mainfile(filepath=str(path))
    bpy.ops.wm.open_mainfile(filepath=str(path))
    rig_store._cache.clear()
    obj = bpy.data.objects[face_name]
    assert rig_store.is_rigged(obj)
    activate(obj)
    neutral = key_positions(obj).copy()
    obj.fapmuscle.faps.open_jaw = 500  # the live preview rebuilds the rig without asking
    assert np.abs(key_positions(obj) - neutral).max() > 0, "the reopened rig does not deform"
    ok(bpy.ops.fapmuscle.remove_rig(), "remove_rig")
    assert not obj.fapmuscle.is_rig and len(obj.fapmuscle.feature_points) == 0
    for n, co in before.items():
        ob = bpy.data.objects[n]
        assert ob.data.shape_keys is None, f"{n} kept shape keys"
        assert np.array_equal(mesh_co(ob), co), f"{n} is not exactly as it was"
    assert not [g.name for g in obj.vertex_groups if g.name.startswith("FAP ")]
    assert not [o.name for o in bpy.data.objects if o.type == "EMPTY"], "pivot empties remain"


def import_sample_head(vertices, tmp):
    from fapmuscle.samplehead import generate, write_obj

    head = generate(vertices=vertices)
    path = Path(tmp) / "head.obj"
    write_obj(head, path)
    compat.import_obj(str(path))
    obj = bpy.data.objects["skin"]
    assert abs(obj.rotation_euler.x) > 1.0, "expected Blender's importer to rotate the Y-up file"
    known = {k: p["co"] for k, p in head.feature_points.items() if p.get("object") == "skin"}
    return obj, [bpy.data.objects[n] for n in PART_NAMES], known, head


def _sample_head(vertices):
    with tempfile.TemporaryDirectory() as tmp:
        obj, parts, known, _ = import_sample_head(vertices, tmp)
        errors = rig_workflow(obj, parts, known)
        assert {n: getattr(obj.fapmuscle, n) for n in PART_NAMES} == \
            {n: p for n, p in zip(PART_NAMES, parts)}, "find_parts did not find every part"
        save_reopen_remove(Path(tmp) / "rig.blend", obj.name, [p.name for p in parts])
    report_accuracy(f"sample head, {vertices} vertices", *errors)


def report_accuracy(what, errors, missing):
    worst = max(errors, key=errors.get)
    print(f"  {what}: {len(errors)} points, worst {worst} at {errors[worst]:.3f} of the head "
          f"width, median {np.median(list(errors.values())):.3f}")
    assert_accuracy(errors, missing)


def test_sample_head_coarse():
    _sample_head(3000)


def test_sample_head_fine():
    _sample_head(12000)
