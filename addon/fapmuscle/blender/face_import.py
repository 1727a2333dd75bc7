"""Bring a face file into the scene with Blender's own importers and pick the face object:
.obj .ply .glb/.gltf .fbx, or a .blend (opened; its rigged object, else its largest mesh)."""

from pathlib import Path

import bpy

from ..errors import FapmuscleError
from . import compat

FORMATS = (".obj", ".ply", ".glb", ".gltf", ".fbx", ".blend")


def import_face(path):
    """Import `path`; returns (face object, other mesh objects that came with it)."""
    path = Path(path)
    ext = path.suffix.lower()
    if ext not in FORMATS:
        raise FapmuscleError(f"{path}: unsupported face format '{ext}' (use {', '.join(FORMATS)})")
    if not path.is_file():
        raise FapmuscleError(f"{path}: no such file")
    if ext == ".blend":
        bpy.ops.wm.open_mainfile(filepath=str(path))
        meshes = [o for o in bpy.context.scene.objects if o.type == "MESH"]
        rigged = [o for o in meshes if o.fapmuscle.is_rig]
        new = meshes
        face = rigged[0] if rigged else _largest(meshes, path)
    else:
        before = set(bpy.data.objects)
        try:
            _IMPORTERS[ext](str(path))
        except RuntimeError as exc:
            raise FapmuscleError(f"{path}: Blender's importer failed: {exc}") from exc
        new = [o for o in bpy.data.objects if o not in before and o.type == "MESH"]
        face = _largest(new, path)
    return face, [o for o in new if o != face]


def _largest(meshes, path):
    meshes = [o for o in meshes if len(o.data.polygons)]
    if not meshes:
        raise FapmuscleError(f"{path}: the file holds no mesh with faces")
    return max(meshes, key=lambda o: len(o.data.vertices))


_IMPORTERS = {".obj": compat.import_obj, ".ply": compat.import_ply, ".glb": compat.import_gltf,
              ".gltf": compat.import_gltf, ".fbx": compat.import_fbx}
