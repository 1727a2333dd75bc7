"""Feature points to and from files: Xface .fdp XML (vertex indices) and the project's JSON
(docs/ARCHITECTURE.md "Files"). Coordinates of the full JSON form are world (Blender) axes ("axes":
"blender") or OBJ axes ("axes": "obj"); those of the plain form (fdp -> [x, y, z]) are in the face
file's own axes, i.e. the mesh's local coordinates as Blender's importer read them."""

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from ..errors import FapmuscleError
from . import rig_store, workflow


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
    """{fdp: {"vertex"}} from an Xface .fdp XML file (vertex indices of the face mesh)."""
    path = Path(path)
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as exc:
        raise FapmuscleError(f"{path}: not a readable .fdp XML file ({exc})") from exc
    out = {}
    for el in root.iter("fdp"):
        name, index = el.get("name"), el.get("index")
        if not name or index is None:
            raise FapmuscleError(f"{path}: an <fdp> element lacks its name or index attribute")
        try:
            out[name] = {"vertex": int(index), "co": None, "object": "skin", "confidence": 1.0}
        except ValueError:
            raise FapmuscleError(f"{path}: feature point {name}: index {index!r} is not an "
                                 "integer") from None
    if not out:
        raise FapmuscleError(f"{path}: no <fdp> feature points in the file")
    return out


def read_points(path):
    return read_fdp_points(path) if str(path).lower().endswith(".fdp") else read_json_points(path)


def import_points(obj, path):
    """Replace the object's feature points with those of the file; returns how many."""
    pts = read_points(path)
    for fdp, p in pts.items():
        if p["co"] is None and p["vertex"] < 0:
            raise FapmuscleError(f"{path}: feature point {fdp} has no vertex")
    workflow.store_points(obj, pts, world=True)
    rig_store.touch(obj)
    return len(pts)


def points_table(obj):
    """{fdp: {"vertex", "co" (world), "object", "confidence"}} of the stored points."""
    world = rig_store.feature_points_world(obj)
    return {fp.fdp: {"vertex": fp.vertex, "co": [round(c, 6) for c in world[fp.fdp]],
                     "object": fp.object, "confidence": round(fp.confidence, 3)}
            for fp in obj.fapmuscle.feature_points}


def export_points(obj, path):
    path = Path(path)
    if not obj.fapmuscle.feature_points:
        raise FapmuscleError(f"'{obj.name}' has no feature points to export")
    if path.suffix.lower() == ".fdp":
        text = fdp_xml(obj)
    else:
        text = json.dumps({"axes": "blender", "object": obj.name,
                           "feature_points": points_table(obj)}, indent=1)
    try:
        path.write_text(text)
    except OSError as exc:
        raise FapmuscleError(f"{path}: cannot be written ({exc})") from exc
    return len(obj.fapmuscle.feature_points)


def fdp_xml(obj):
    """Xface-style .fdp XML: FAPU (model units, x1024 as Xface writes them) and one <fdp> per
    skin point with its vertex index."""
    root = ET.Element("xfdp")
    head = ET.SubElement(root, "head")
    ET.SubElement(head, "file", version="0.2")
    fapu = workflow.fapu(obj)
    if fapu:
        ET.SubElement(head, "fapu", **{f"{k}0": f"{fapu[k] * 1024:g}"
                                       for k in ("ENS", "ES", "IRISD", "MNS", "MW") if k in fapu})
    ET.SubElement(head, "translation", x="0", y="0", z="0")
    ET.SubElement(head, "rotation", axis_angle="0", axis_x="1", axis_y="0", axis_z="0")
    source = ET.SubElement(root, "source")
    rest = ET.SubElement(source, "entity", alias="Rest", category="Expression")
    ET.SubElement(rest, "mesh", file=obj.data.name, format="blend")
    for fp in obj.fapmuscle.feature_points:
        if fp.object != "skin" or fp.vertex < 0:
            continue
        el = ET.SubElement(root, "fdp", affects=obj.data.name, index=str(fp.vertex), name=fp.fdp)
        ET.SubElement(el, "indices").text = f"{fp.vertex} "
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8" standalone="no" ?>\n' + \
        ET.tostring(root, encoding="unicode") + "\n"


def nearest_vertex(obj, world_co):
    """Index of the neutral vertex nearest to a world position."""
    local = rig_store.transform([world_co], np.linalg.inv(np.array(obj.matrix_world)))[0]
    d = np.linalg.norm(rig_store.neutral_positions(obj) - local, axis=1)
    return int(np.argmin(d))
