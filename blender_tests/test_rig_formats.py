"""Faces arrive as .obj, .ply, .glb, .fbx or .blend, each importer with its own habits (object
rotations, axis conversion in the vertices, scale): the sample head written by Blender's
exporters and read back through face_import lands on the same world-space feature points."""

import tempfile
from pathlib import Path

import bpy
import numpy as np

from test_rig_samplehead import activate, import_sample_head, ok, world_width

from fapmuscle.blender import face_import, rig_store  # noqa: E402

EXPORTERS = {
    ".ply": lambda p: bpy.ops.export_mesh.ply(filepath=p, use_selection=True),
    ".glb": lambda p: bpy.ops.export_scene.gltf(filepath=p, use_selection=True,
                                                export_format="GLB"),
    ".fbx": lambda p: bpy.ops.export_scene.fbx(filepath=p, use_selection=True),
    ".blend": lambda p: bpy.ops.wm.save_as_mainfile(filepath=p, copy=True),
}
POINTS = ("9.3", "8.3", "8.4")


def _world(obj):
    return rig_store.transform(rig_store.neutral_positions(obj), np.array(obj.matrix_world))


def _points(obj):
    activate(obj)
    ok(bpy.ops.fapmuscle.detect_points(), "detect_points")
    world = rig_store.feature_points_world(obj)
    return {k: np.array(world[k]) for k in POINTS}, world_width(obj)


def _gap(a, b):
    """Largest distance from a point of `a` to the nearest point of `b`."""
    from fapmuscle.detect.mesh import nearest

    _, dist = nearest(b, a)
    return float(dist.max())


def test_every_face_format_lands_in_the_same_place():
    with tempfile.TemporaryDirectory() as tmp:
        obj, _, _, _ = import_sample_head(4000, tmp)
        ref, width = _points(obj)
        skin = _world(obj)
        for ext, export in EXPORTERS.items():
            path = str(Path(tmp) / f"face{ext}")
            activate(obj)
            export(path)
            bpy.ops.wm.read_homefile(use_empty=True)
            face, _ = face_import.import_face(path)
            world = _world(face)
            gap = max(_gap(world, skin), _gap(skin, world))
            assert gap < 1e-4 * width, f"{ext}: the skin moved by {gap / width:.2g} head widths"
            got, w = _points(face)
            assert abs(w - width) < 0.01 * width, f"{ext}: head width {w} vs {width}"
            far = {k: round(float(np.linalg.norm(got[k] - ref[k]) / width), 3) for k in POINTS
                   if np.linalg.norm(got[k] - ref[k]) > 0.02 * width}
            assert not far, f"{ext}: points moved (fraction of the head width): {far}"
            bpy.ops.wm.read_homefile(use_empty=True)
            obj, _, _, _ = import_sample_head(4000, tmp)
