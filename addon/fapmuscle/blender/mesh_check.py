"""Step 1: what is wrong with a face object, in plain words: one finding per kind of problem, with
one fix where one exists. Plain functions (no operators), raising FapmuscleError."""

from collections import Counter

import numpy as np

from ..errors import FapmuscleError
from ..parts.kinds import KINDS
from . import parts_store, rig_store


def world_mesh(obj):
    """(world vertices (N,3), polygons) of the object's neutral mesh."""
    local = rig_store.neutral_positions(obj)
    return rig_store.transform(local, np.array(obj.matrix_world, dtype=np.float64)), \
        rig_store.mesh_polygons(obj.data)


def require_face(obj):
    if obj is None:
        raise FapmuscleError("no object selected: select the face mesh")
    if obj.type != "MESH":
        raise FapmuscleError(f"'{obj.name}' is a {obj.type.lower()}, not a mesh: select the face mesh")
    if len(obj.data.polygons) == 0:
        raise FapmuscleError(f"'{obj.name}' has no faces (polygons): it cannot be rigged")


def finding(code, message, fix="", severity="warning"):
    return {"code": code, "message": message, "fix": fix, "severity": severity}


def check(obj, forward="AUTO"):
    """(findings [{code, message, fix, severity}], the frame of the user's axis or None)."""
    from ..detect import check_mesh, find_face_frame

    require_face(obj)
    out = []
    mods = [m.name for m in obj.modifiers if m.show_viewport]
    if mods:
        out.append(finding("modifiers", f"modifiers are not applied ({', '.join(mods)}): the rig "
                           "deforms the base mesh", "apply them (Object > Apply > Visual Geometry "
                           "to Mesh) or remove them"))
    if obj.data.users > 1:
        out.append(finding("shared_mesh", f"the mesh '{obj.data.name}' is shared by "
                           f"{obj.data.users} objects: the preview would move all of them",
                           "make it single-user (Object > Relations > Make Single User)"))
    verts, polys = world_mesh(obj)
    pieces, kinds, _ = parts_store.pieces_and_kinds(obj)
    own = [(p, k) for p, k in zip(pieces, kinds) if p.source == obj.name]
    skin = [p.index for p, k in own if k == "skin"]
    if len(own) > 1 and skin:  # (without a skin check_mesh says how to separate the parts)
        out.append(_loose_parts(own))
    for item in check_mesh(verts, polys, skin=np.sort(np.concatenate(skin)) if skin else None):
        if item["code"] == "orientation" and forward != "AUTO":
            continue  # the user named the axis
        if item["code"] == "no_mouth_opening":
            apart = _lips_apart(obj, verts, polys)
            if apart:
                out.append(finding("lips_touch", "the lips touch but are apart (they run on into "
                                   "a mouth socket): they can part as they are", "", "info"))
                continue
            if apart is None:  # without the lip points, joined and touching lips look alike
                out.append(finding("no_mouth_opening", "no mouth opening: the lips are joined, or "
                                   "they touch and run on into a mouth socket", UNSURE_LIPS_FIX))
                continue
        out.append(_as_finding(item))
    frame = None
    if forward != "AUTO":  # check_mesh found the frame by itself; validate the user's axis
        try:
            frame = find_face_frame(verts, polys, forward)
        except FapmuscleError as exc:
            out.append(finding("no_face", f"no face found looking along {forward}: {exc}",
                               "set 'Face looks along' to Auto or to another axis", "error"))
    return out, frame


UNSURE_LIPS_FIX = ("Detect Feature Points, then Check Face Mesh again: touching lips can part "
                   "as they are; joined lips need Cut Mouth Open")


def _lips_apart(obj, verts, polys):
    """With the lip points stored: do the lips touch without being joined (ICT's head)? None
    when the lip points are not stored yet."""
    from ..detect.cut import LIP_POINTS, lips_apart

    fps = obj.fapmuscle.feature_points
    points = {k: {"vertex": fps[k].vertex} for k in LIP_POINTS
              if fps.get(k) is not None and fps[k].object == "skin" and fps[k].vertex >= 0}
    if len(points) != len(LIP_POINTS):
        return None
    return lips_apart(verts, polys, points)


def _loose_parts(pieces):
    """One finding naming what the loose parts are (and the pieces cut out of them, such as a
    tongue modelled with the gums); a warning when some are not recognised."""
    counts = Counter(k for p, k in pieces if not p.cut)
    listed = ", ".join(f"{n} {KINDS[k][0].lower()}" for k, n in counts.most_common())
    cut = sorted({KINDS[k][0].lower() for p, k in pieces if p.cut})
    if cut:
        listed += f"; cut out of them: {', '.join(cut)}"
    loose = sum(not p.cut for p, _ in pieces)
    unknown = counts.get("other", 0)
    if not unknown:
        return finding("loose_parts", f"{loose} loose parts, each moved as what it is: "
                       f"{listed}", "", "info")
    return finding("loose_parts", f"{loose} loose parts ({listed}): {unknown} not recognised "
                   "follow the nearest skin", "set their kind in the Parts list (Find Face Parts "
                   "lists them)")


_SEVERITY = {"orientation": "info", "no_face": "error", "no_polygons": "error"}
_FIXES = {"orientation": "the rig uses the face's own axes: nothing to do, or set 'Face looks "
                         "along' to name the axis", "no_mouth_opening": "run Cut Mouth Open",
          "loose_parts": "separate them (Edit Mode > P > By Loose Parts)",
          "inconsistent_winding": "Edit Mode > Mesh > Normals > Recalculate Outside",
          "zero_length_edges": "Edit Mode > Mesh > Clean Up > Merge by Distance"}


def _as_finding(item):
    """A detect.check_mesh problem {code, message, elements} as a finding (without the element
    lists, which can be long; the message names the first)."""
    code = item.get("code", "mesh")
    return finding(code, item.get("message", str(item)), _FIXES.get(code, ""),
                   _SEVERITY.get(code, "warning"))


def needs_mouth_cut(findings):
    return any(f["code"] == "no_mouth_opening" for f in findings)
