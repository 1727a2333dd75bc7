"""Feature points of a rigged object to and from files (readers in fapmuscle.io.fp_files):
Xface .fdp XML (vertex indices) and the project's JSON (docs/ARCHITECTURE.md "Files")."""

import json
import xml.etree.ElementTree as ET
from pathlib import Path

from ..errors import FapmuscleError
from ..io.fp_files import read_points
from . import rig_store, workflow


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
