"""Feature-point files without bpy: the project's JSON (docs/ARCHITECTURE.md "Files") and Xface
.fdp XML. Coordinates of the full JSON form are Blender axes ("axes": "blender") or OBJ axes
("axes": "obj"); those of the plain form (fdp -> vertex index or [x, y, z]) are in the face file's
own axes, i.e. the mesh's local coordinates as an importer reads them."""

import json
from pathlib import Path

from ..errors import FapmuscleError


def _obj_to_blender(co):
    x, y, z = co
    return (x, -z, y)


def read_json_points(path):
    """{fdp: {"vertex", "co" or None, "local", "object"}} from a feature-point JSON file, in the
    full form ({"axes", "feature_points": {...}}: co in world axes) or the plain form (fdp ->
    vertex index or [x, y, z]: co local to the face mesh, "local" True)."""
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError) as exc:
        raise FapmuscleError(f"{path}: cannot be read ({exc})") from exc
    except json.JSONDecodeError as exc:
        raise FapmuscleError(f"{path}:{exc.lineno}: not valid JSON ({exc.msg})") from exc
    if not isinstance(data, dict):
        raise FapmuscleError(f"{path}: expected an object of feature points")
    plain = "feature_points" not in data
    axes = data.get("axes", "blender") if not plain else "local"
    if axes not in ("blender", "obj", "local"):
        raise FapmuscleError(f"{path}: axes {axes!r}: use 'blender' or 'obj'")
    table = data.get("feature_points", data)
    if not isinstance(table, dict):
        raise FapmuscleError(f"{path}: feature_points must be an object")
    out = {}
    for fdp, p in table.items():
        where = f"{path}: feature point {fdp}"
        if isinstance(p, bool):
            raise FapmuscleError(f"{where}: expected a vertex index, [x, y, z] or an object")
        if isinstance(p, int):
            p = {"vertex": p}
        elif isinstance(p, (list, tuple)):
            p = {"co": p}
        elif not isinstance(p, dict):
            raise FapmuscleError(f"{where}: expected a vertex index, [x, y, z] or an object")
        co = p.get("co")
        if co is not None:
            if len(co) != 3 or not all(isinstance(c, (int, float)) for c in co):
                raise FapmuscleError(f"{where}: co must be [x, y, z], got {co!r}")
            co = _obj_to_blender(co) if axes == "obj" else tuple(co)
        v = p.get("vertex")
        if v is not None and (not isinstance(v, int) or isinstance(v, bool) or v < -1):
            raise FapmuscleError(f"{where}: vertex must be an index, got {v!r}")
        if v is None and co is None:
            raise FapmuscleError(f"{where}: neither vertex nor co is given")
        out[str(fdp)] = {"vertex": -1 if v is None else v, "co": co, "local": plain,
                         "object": p.get("object", "skin"), "confidence": 1.0}
    return out


def read_fdp_points(path):
    """{fdp: {"vertex"}} from an Xface .fdp XML file (vertex indices of the face mesh), read by
    the core's .fdp reader."""
    from ..core import _core

    try:
        fdp = _core.read_fdp(str(path))
    except (ValueError, OSError) as exc:
        raise FapmuscleError(str(exc)) from exc
    out = {name: {"vertex": int(v), "co": None, "object": "skin", "confidence": 1.0}
           for name, v in fdp["feature_points"].items()}
    if not out:
        raise FapmuscleError(f"{path}: no <fdp> feature points in the file")
    return out


def read_points(path):
    return read_fdp_points(path) if str(path).lower().endswith(".fdp") else read_json_points(path)
