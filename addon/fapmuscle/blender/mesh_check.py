"""Step 1: what is wrong with a face object, in plain words with a fix, and its parts (eyeballs,
teeth, tongue) found by name and position. Plain functions (no operators), raising FapmuscleError."""

import re

import numpy as np

from ..errors import FapmuscleError
from . import rig_store
from .properties import PART_NAMES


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
    for item in check_mesh(verts, polys):
        if item["code"] == "orientation" and forward != "AUTO":
            continue  # the user named the axis
        out.append(_as_finding(item))
    frame = None
    if forward != "AUTO":  # check_mesh found the frame by itself; validate the user's axis
        try:
            frame = find_face_frame(verts, polys, forward)
        except FapmuscleError as exc:
            out.append(finding("no_face", f"no face found looking along {forward}: {exc}",
                               "set 'Face looks along' to Auto or to another axis", "error"))
    return out, frame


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


# ---------------------------------------------------------------- parts by name and position
_PATTERNS = {
    "eyeball": re.compile(r"eye(ball)?|pupil|iris|cornea", re.I),
    "teeth": re.compile(r"teeth|tooth|dent", re.I),
    "tongue": re.compile(r"tongue", re.I),
}
_LEFT = re.compile(r"(^|[._\- ])(l|left)([._\- ]|$)|left", re.I)
_RIGHT = re.compile(r"(^|[._\- ])(r|right)([._\- ]|$)|right", re.I)
_UPPER = re.compile(r"up|top|upper|sup", re.I)
_LOWER = re.compile(r"low|bot|bottom|lower|inf", re.I)


def find_parts(obj, candidates):
    """{part name: Object} among `candidates` (mesh objects), by name first, then by position in
    the face frame (left/right by x, upper/lower by z); only objects whose centre lies inside
    the face object's bounding box count."""
    m = np.array(obj.matrix_world, dtype=np.float64)
    box = rig_store.transform(np.array([c[:] for c in obj.bound_box]), m)
    lo, hi = box.min(0), box.max(0)
    pad = 0.05 * (hi - lo)
    found = {}
    groups = {"eyeball": [], "teeth": [], "tongue": []}
    unnamed = []
    for ob in candidates:
        if ob == obj or ob.type != "MESH" or len(ob.data.vertices) == 0:
            continue
        centre = rig_store.transform(rig_store.neutral_positions(ob),
                                     np.array(ob.matrix_world)).mean(0)
        if np.any(centre < lo - pad) or np.any(centre > hi + pad):
            continue
        face_c = rig_store.world_to_face(obj, [centre])[0]
        kind = next((k for k, pat in _PATTERNS.items() if pat.search(ob.name)), None)
        (groups[kind] if kind else unnamed).append((ob, face_c))
    found.update(_split(groups["eyeball"], "eyeball_l", "eyeball_r", 0, _LEFT, _RIGHT))
    found.update(_split(groups["teeth"], "teeth_upper", "teeth_lower", 2, _UPPER, _LOWER))
    if groups["tongue"]:
        found["tongue"] = groups["tongue"][0][0]
    for name, ob in _by_position(obj, unnamed).items():
        found.setdefault(name, ob)
    return {k: v for k, v in found.items() if k in PART_NAMES}


def _site(pts, *options):
    """The first available feature point position, or the mean of a pair."""
    for opt in options:
        keys = opt if isinstance(opt, tuple) else (opt,)
        if all(k in pts for k in keys):
            return np.mean([pts[k] for k in keys], axis=0)
    return None


def _by_position(obj, items):
    """Unnamed objects placed by the feature points (face axes): an object centred at an eye is
    that eyeball; near the mouth, above it the upper teeth, below it the lower teeth and, the
    farthest back, the tongue."""
    pts = {}
    m = rig_store.face_matrix(obj)
    for fp in obj.fapmuscle.feature_points:
        pts[fp.fdp] = rig_store.transform([fp.co], m)[0]
    eye_l = _site(pts, "3.5", ("3.7", "3.11"))
    eye_r = _site(pts, "3.6", ("3.8", "3.12"))
    mouth = _site(pts, ("2.2", "2.3"), ("8.1", "8.2"))
    if eye_l is None or eye_r is None or not items:
        return {}
    es = float(np.linalg.norm(eye_l - eye_r))
    out, below = {}, []
    for ob, c in items:
        for name, eye in (("eyeball_l", eye_l), ("eyeball_r", eye_r)):
            if name not in out and np.linalg.norm((c - eye)[[0, 2]]) < 0.35 * es:
                out[name] = ob
                break
        else:
            if mouth is not None and np.linalg.norm((c - mouth)[[0, 2]]) < 0.8 * es:
                if c[2] > mouth[2] and "teeth_upper" not in out:
                    out["teeth_upper"] = ob
                elif c[2] <= mouth[2]:
                    below.append((ob, c))
    below.sort(key=lambda t: t[1][1])  # +y is toward the back of the head
    if below:
        out["teeth_lower"] = below[0][0]
    if len(below) > 1:
        out["tongue"] = below[-1][0]
    return out


def _split(items, high_name, low_name, axis, high_pat, low_pat):
    """Two parts told apart by name (left/upper) or else by the coordinate on `axis` (face's
    left is +x, up is +z)."""
    out = {}
    for ob, _ in items:
        if high_pat.search(ob.name) and not low_pat.search(ob.name):
            out.setdefault(high_name, ob)
        elif low_pat.search(ob.name) and not high_pat.search(ob.name):
            out.setdefault(low_name, ob)
    rest = [(ob, c) for ob, c in items if ob not in out.values()]
    rest.sort(key=lambda t: -t[1][axis])
    for ob, _ in rest:
        name = high_name if high_name not in out else low_name if low_name not in out else None
        if name:
            out[name] = ob
    return out
