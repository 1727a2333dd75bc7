"""The rig workflow on faces the add-on has never seen (../shared/data/faces): MediaPipe's
canonical face (joined lips: the mouth is cut open first) and Candide-3 (its .wfm has no
Blender importer: converted here to a mesh). Known points: MediaPipe landmark indices, and
Candide-3's own FAP annotations (a FAP block that moves one vertex names its feature point)."""

import re
import tempfile
from pathlib import Path

import bpy
import numpy as np

from support import Skip, shared_file
from test_rig_samplehead import activate, report_accuracy, rig_workflow, save_reopen_remove

from fapmuscle.blender import compat, rig_store  # noqa: E402
from fapmuscle.core import _core  # noqa: E402

# MPEG-4 FDP -> MediaPipe face-mesh landmark (= OBJ vertex index). The face's left is +x.
# Eye corners follow MPEG-4's naming: 3.7 / 3.11 left / right corner of the left eye (outer /
# inner), 3.8 / 3.12 left / right corner of the right eye (inner / outer).
MEDIAPIPE = {
    "2.1": 152, "2.2": 13, "2.3": 14, "8.1": 0, "8.2": 17, "8.3": 291, "8.4": 61,
    "9.3": 4, "3.1": 386, "3.2": 159, "3.3": 374, "3.4": 145,
    "3.7": 263, "3.11": 362, "3.8": 133, "3.12": 33,
    "4.1": 336, "4.2": 107, "4.3": 334, "4.4": 105,
}


def test_mediapipe_canonical_face():
    path = shared_file("faces/mediapipe/canonical_face_model.obj")
    compat.import_obj(str(path))
    obj = next(o for o in bpy.context.scene.objects if o.type == "MESH")
    # landmark positions in world axes before the cut (the cut only appends vertices)
    world = rig_store.transform(rig_store.neutral_positions(obj), np.array(obj.matrix_world))
    known = {fdp: tuple(world[i]) for fdp, i in MEDIAPIPE.items()}
    with tempfile.TemporaryDirectory() as tmp:
        errors = rig_workflow(obj, known=known, cut_mouth=True, only_fap_points=False)
        save_reopen_remove(Path(tmp) / "mediapipe.blend", obj.name, [])
    report_accuracy("MediaPipe", *errors)


def read_wfm(path):
    """Candide-3 .wfm -> (vertices (N,3) in the file's axes: y up, face toward +z, triangles,
    {fdp: vertex} from the FAP blocks that move one vertex)."""
    lines = [l.strip() for l in Path(path).read_text(errors="replace").splitlines()]

    def section(title):
        i = lines.index(f"# {title}:") + 1
        while not lines[i] or lines[i].startswith("#"):
            i += 1
        n = int(lines[i])
        return [lines[i + 1 + k].split() for k in range(n)]

    verts = np.array([[float(t) for t in row[:3]] for row in section("VERTEX LIST")])
    faces = [[int(t) for t in row[:3]] for row in section("FACE LIST")]
    fdp_of = {f["number"]: f["fdp"] for f in _core.fap_table() if f["fdp"]}
    points = {}
    for i, line in enumerate(lines):
        m = re.match(r"# FAP\s*(\d+)\b", line)
        if not m or int(m.group(1)) not in fdp_of:
            continue
        j = i + 1
        while lines[j].startswith("#"):
            j += 1
        if lines[j].isdigit() and int(lines[j]) == 1:
            points.setdefault(fdp_of[int(m.group(1))], int(lines[j + 1].split()[0]))
    return verts, faces, points


def test_candide3():
    path = shared_file("faces/candide3/candide3.wfm")
    verts, faces, points = read_wfm(path)
    if len(points) < 10:
        raise Skip(f"{path}: only {len(points)} annotated feature points were read")
    blender = np.stack([verts[:, 0], -verts[:, 2], verts[:, 1]], axis=1)  # y-up -> Blender
    mesh = bpy.data.meshes.new("candide3")
    mesh.from_pydata(blender.tolist(), [], faces)
    mesh.validate()
    obj = bpy.data.objects.new("candide3", mesh)
    bpy.context.scene.collection.objects.link(obj)
    activate(obj)
    known = {fdp: tuple(blender[v]) for fdp, v in points.items()}
    from fapmuscle.blender import mesh_check

    findings, _ = mesh_check.check(obj)
    if any(f["code"] == "inconsistent_winding" for f in findings):
        # Candide's triangles are wound both ways: apply the fix the check gives
        import bmesh

        bm = bmesh.new()
        bm.from_mesh(mesh)
        bmesh.ops.recalc_face_normals(bm, faces=bm.faces)
        bm.to_mesh(mesh)
        bm.free()
        findings, _ = mesh_check.check(obj)
        assert not any(f["code"] == "inconsistent_winding" for f in findings), findings
    with tempfile.TemporaryDirectory() as tmp:
        errors = rig_workflow(obj, known=known, cut_mouth=mesh_check.needs_mouth_cut(findings),
                              only_fap_points=False)
        save_reopen_remove(Path(tmp) / "candide.blend", obj.name, [])
    report_accuracy("Candide-3", *errors)


def test_cut_mouth_is_an_undoable_mesh_edit():
    compat.import_obj(str(shared_file("faces/mediapipe/canonical_face_model.obj")))
    obj = next(o for o in bpy.context.scene.objects if o.type == "MESH")
    activate(obj)
    n, name = len(obj.data.vertices), obj.name
    bpy.ops.ed.undo_push(message="imported")
    assert bpy.ops.fapmuscle.cut_mouth("EXEC_DEFAULT", True) == {"FINISHED"}
    obj = bpy.data.objects[name]
    assert len(obj.data.vertices) > n
    from fapmuscle.blender import mesh_check

    findings, _ = mesh_check.check(obj)
    assert not mesh_check.needs_mouth_cut(findings), "still no mouth opening after the cut"
    assert bpy.ops.ed.undo() == {"FINISHED"}
    assert len(bpy.data.objects[name].data.vertices) == n
