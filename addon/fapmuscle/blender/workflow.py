"""The rig workflow as plain functions on a face object (the operators and the `rig` job call
these): detect feature points, build the rig, reset to neutral, remove the rig. Each computes
first and writes to the scene only when nothing can fail any more."""

import json

import numpy as np

from ..core import _core
from ..errors import FapmuscleError
from . import mesh_check, parts_store, properties, rig_store
from .properties import PIVOT_NAMES

# A point at confidence 1 was given or placed by the user (properties.py); below
# LOW_CONFIDENCE detection was unsure and says so.
PLACED_CONFIDENCE = 1.0
LOW_CONFIDENCE = 0.4  # measured on the test faces: none at or above it is off by 6% or more
_NOOP = lambda f: None  # noqa: E731  progress callback taking 0..1


def face_rotation_for(obj, forward, frame=None):
    """(3,3) world -> face rotation: from the user's axis, else from the stored feature points'
    eyes and mouth, else the frame detected on the skin."""
    from ..detect.frame import find_face_frame
    from ..parts.anchors import rotation

    if frame is None and forward == "AUTO":
        world = rig_store.feature_points_world(obj)
        if rotation(world) is not None:
            return rotation(world)
    if frame is None:
        _, verts, polys, _ = skin_world(obj)
        frame = find_face_frame(verts, polys, None if forward == "AUTO" else forward)
    return np.asarray(frame["R"], dtype=np.float64)


def skin_world(obj):
    """(skin vertex indices of obj, world vertices, polygons numbered within the skin, {core
    part: (world vertices, polygons)}): the face's skin and parts for detection."""
    layout = parts_store.layout(obj, crop=False)
    to_world = np.linalg.inv(rig_store.world_matrix(obj))
    parts = {n: (rig_store.transform(v, to_world), p) for n, (v, p) in layout.core_parts().items()}
    return (layout.skin_index, rig_store.transform(layout.skin_rest, to_world),
            layout.skin_polygons, parts)


def detect(obj, forward="AUTO", progress=_NOOP, fixed=None):
    """Detect the feature points on `obj` and store them (local space) with the face frame.
    fixed: {fdp: world (x, y, z)} points to keep (the fit moves the others to match). Returns the
    detection result (frame, points, warnings, fit; coordinates in world axes)."""
    from ..detect import detect_feature_points

    mesh_check.require_face(obj)
    skin, verts, polys, parts = skin_world(obj)
    progress(0.1)
    try:
        res = detect_feature_points(verts, polys, forward=None if forward == "AUTO" else forward,
                                    parts=parts or None, fixed=fixed or None)
    except FapmuscleError as exc:
        raise FapmuscleError(f"'{obj.name}': {exc}") from exc
    progress(0.9)
    points = {k: dict(v, vertex=int(skin[v["vertex"]]) if v.get("vertex", -1) >= 0 else -1)
              for k, v in res["points"].items()}
    if not points:
        raise FapmuscleError(f"no feature points were found on '{obj.name}'")
    store_points(obj, {k: dict(v, object=v.get("object", "skin")) for k, v in points.items()},
                 world=True)
    rig_store.set_face_rotation(obj, res["frame"]["R"])
    obj.fapmuscle.forward = forward
    obj.fapmuscle.fit_report = json.dumps(res.get("fit") or {})
    rig_store.touch(obj)
    progress(1.0)
    return res


def placed_points(obj):
    """{fdp: world (x, y, z)} of the skin points the user gave or placed (confidence 1)."""
    world = np.array(obj.matrix_world, dtype=np.float64)
    return {fp.fdp: tuple(rig_store.transform([fp.co], world)[0])
            for fp in obj.fapmuscle.feature_points
            if fp.object == "skin" and fp.confidence >= PLACED_CONFIDENCE}


def refit(obj, progress=_NOOP):
    """Fit the feature points again around the ones the user placed, which stay."""
    fixed = placed_points(obj)
    if not fixed:
        raise FapmuscleError(f"'{obj.name}' has no placed feature points: drag or snap the "
                             "wrong ones first (Drag, To Selected), then Re-fit")
    return detect(obj, obj.fapmuscle.forward, progress, fixed)


def low_confidence(obj):
    """The stored points detection was unsure of, by FDP id."""
    return sorted((fp.fdp for fp in obj.fapmuscle.feature_points
                   if fp.confidence < LOW_CONFIDENCE), key=_fdp_key)


def store_points(obj, points, world=False):
    """Replace the stored feature points: {fdp: {"vertex", "co", "confidence"?, "object"?,
    "local"?}}. `co` in world axes when `world` (unless the point says "local"), else local;
    missing co is taken from the vertex."""
    n = len(obj.data.vertices)
    neutral = rig_store.neutral_positions(obj)
    inv = np.linalg.inv(np.array(obj.matrix_world, dtype=np.float64))
    rows = []
    for fdp, p in sorted(points.items(), key=lambda kv: _fdp_key(kv[0])):
        v = int(p.get("vertex", -1) if p.get("vertex") is not None else -1)
        obj_name = p.get("object", "skin") or "skin"
        if v >= n and obj_name == "skin":  # a part's point numbers the part's vertices
            raise FapmuscleError(f"feature point {fdp}: vertex {v} is out of range "
                                 f"('{obj.name}' has {n} vertices)")
        if p.get("co") is not None:
            co = np.asarray(p["co"], dtype=np.float64)
            co = rig_store.transform([co], inv)[0] if world and not p.get("local") else co
        elif v >= 0 and obj_name == "skin":
            co = neutral[v]
        else:
            raise FapmuscleError(f"feature point {fdp}: neither a vertex nor a position is given")
        if v < 0 and obj_name == "skin" and n:
            v = _vertex_at(neutral, co)
        rows.append((fdp, v, co, float(p.get("confidence", 1.0)), obj_name))
    fps = obj.fapmuscle.feature_points
    fps.clear()
    for fdp, v, co, conf, obj_name in rows:
        fp = fps.add()
        fp.name = fp.fdp = fdp
        fp.vertex, fp.co, fp.confidence, fp.object = v, co, conf, obj_name


def _vertex_at(neutral, co):
    """The skin vertex at `co` (within 1e-5 of the mesh's size), or -1: a position given for a
    point that sits on a vertex pins that vertex."""
    d = np.linalg.norm(neutral - co, axis=1)
    k = int(np.argmin(d))
    return k if d[k] <= 1e-5 * float(np.ptp(neutral, axis=0).max()) else -1


def _fdp_key(fdp):
    try:
        return tuple(int(x) for x in fdp.split("."))
    except ValueError:
        return (999, fdp)


def set_point(obj, fdp, vertex):
    """Move (or add) one feature point onto skin vertex `vertex`."""
    n = len(obj.data.vertices)
    if not 0 <= vertex < n:
        raise FapmuscleError(f"vertex {vertex} is out of range ('{obj.name}' has {n} vertices)")
    fps = obj.fapmuscle.feature_points
    fp = fps.get(fdp)
    if fp is None:
        fp = fps.add()
        fp.name = fp.fdp = fdp
    fp.vertex, fp.object, fp.confidence = vertex, "skin", 1.0
    fp.co = rig_store.neutral_positions(obj)[vertex]
    rig_store.touch(obj)


def fapu(obj):
    """The FAPU of the current feature points (face axes), or {} when points are missing."""
    pts = {}
    m = rig_store.face_matrix(obj)
    for fp in obj.fapmuscle.feature_points:
        pts[fp.fdp] = tuple(rig_store.transform([fp.co], m)[0])
    try:
        return dict(_core.fapu_from_points(pts))
    except (ValueError, KeyError, RuntimeError, AttributeError):
        return {}


# ---------------------------------------------------------------- build
def build(obj, forward=None, reset_regions=False, progress=_NOOP):
    """Build the rig from the stored feature points: store settings, region vertex groups,
    muscles, pivot empties and the preview shape key. Returns the FaceRig."""
    import bpy

    mesh_check.require_face(obj)
    rig = obj.fapmuscle
    if len(rig.feature_points) == 0:
        raise FapmuscleError(f"'{obj.name}' has no feature points: detect or import them first")
    fresh = not rig.is_rig
    saved = (tuple(rig.face_rotation), tuple(rig.rig_matrix), rig.rig_matrix_set, rig.forward)
    try:
        if forward is not None and forward != rig.forward:
            rig_store.set_face_rotation(obj, face_rotation_for(obj, forward))
            rig.forward = forward
        elif not rig.rig_matrix_set:
            rig_store.set_face_rotation(obj, rig_store.face_rotation(obj))
        progress(0.1)
        face = rig_store.make_rig(obj, **({"regions": None} if reset_regions else {}))
    except (FapmuscleError, ValueError, RuntimeError, KeyError, TypeError) as exc:
        # leave the object as it was
        rig.face_rotation, rig.rig_matrix, rig.rig_matrix_set, rig.forward = saved
        rig_store.forget(obj)
        if isinstance(exc, FapmuscleError):
            raise
        raise FapmuscleError(f"the rig of '{obj.name}' could not be built: {exc}") from exc
    progress(0.7)
    # nothing below can fail on bad input: write the rig into the scene
    if fresh:
        rig.had_shape_keys = obj.data.shape_keys is not None
    owned = json.loads(rig.owned_objects or "{}")
    keys = set(owned.get("part_keys", []))
    keys |= {p.name for p in rig_store.rig_parts(obj).values()
             if p.type == "MESH" and p.data.shape_keys is None}
    owned["part_keys"] = sorted(keys)  # parts whose Basis the rig adds (and remove() drops)
    rig.owned_objects = json.dumps(owned)
    if not rig.regions:
        rig_store.store_settings(obj, _core.RigSettings())
    if (reset_regions or not rig_store.has_region_groups(obj)) and hasattr(face, "regions"):
        rig_store.write_region_groups(obj, np.asarray(face.regions))
    store_muscles(obj, face.muscles)
    _ensure_pivots(obj, face, bpy)
    rig.vertex_count = len(obj.data.vertices)
    rig.is_rig = True
    if not rig.parts:  # list the face's own pieces as the rig took them
        parts_store.find(obj, [])
    rig_store.touch(obj)
    rig_store.remember(obj, face)
    for ob in [obj] + [p for p in rig_store.rig_parts(obj).values() if p.type == "MESH"]:
        rig_store.ensure_preview_key(ob)
    rig_store.reset_preview(obj)
    progress(1.0)
    return face


def store_muscles(obj, muscles):
    """Store the core's muscle list, keeping the user's edited muscles (same index and FAP)."""
    coll = obj.fapmuscle.muscles
    edited = {i: m for i, m in enumerate(coll) if m.edited}
    kept = {i: dict(v1=tuple(m.v1), v2=tuple(m.v2), phi=m.phi, rs=m.rs, rf=m.rf, gain=m.gain)
            for i, m in edited.items()}
    kept_fap = {i: m.fap for i, m in edited.items()}
    properties._quiet[0] += 1
    try:
        _fill_muscles(coll, muscles, kept, kept_fap)
    finally:
        properties._quiet[0] -= 1


def _fill_muscles(coll, muscles, kept, kept_fap):
    coll.clear()
    for i, d in enumerate(muscles):
        m = coll.add()
        m.name = f"FAP {d['fap']} #{i}"
        m.fap = int(d["fap"])
        src = kept[i] if kept_fap.get(i) == m.fap else d
        m.v1, m.v2 = tuple(src["v1"]), tuple(src["v2"])
        m.phi, m.rs, m.rf = (float(src[k]) for k in ("phi", "rs", "rf"))
        m.gain = float(src.get("gain", 1.0))
        m.k = float(d.get("k", 0.0))
        m.edited = i in kept and kept_fap.get(i) == m.fap


def _ensure_pivots(obj, face, bpy):
    """Empties for the jaw pivot and the eye centres (parented to the face) where unset."""
    from mathutils import Matrix

    rig = obj.fapmuscle
    owned = json.loads(rig.owned_objects or "{}")
    eyes = dict(face.eye_centers)  # by part name, where eyeballs are given
    places = {"jaw_pivot": face.jaw_pivot if rig_store.has_jaw(face) else None,
              "eye_center_l": eyes.get("eyeball_l"),
              "eye_center_r": eyes.get("eyeball_r")}
    coll = obj.users_collection[0] if obj.users_collection else bpy.context.scene.collection
    for name in PIVOT_NAMES:
        if getattr(rig, name) is not None or places[name] is None:
            continue
        empty = bpy.data.objects.new(f"{obj.name} {name.replace('_', ' ')}", None)
        empty.empty_display_type = "SPHERE" if name.startswith("eye") else "PLAIN_AXES"
        empty.empty_display_size = max(obj.dimensions) * 0.03 or 0.01
        coll.objects.link(empty)
        world = rig_store.face_to_world(obj, [np.asarray(places[name], dtype=np.float64)])[0]
        empty.parent = obj  # follows the head; matrix_world set after parenting keeps the spot
        empty.matrix_world = Matrix.Translation(tuple(world))
        setattr(rig, name, empty)
        owned.setdefault("empties", []).append(empty.name)
    rig.owned_objects = json.dumps(owned)


# ---------------------------------------------------------------- reset / remove
def reset(obj):
    """All FAPs to 0 and the preview keys back to the exact neutral positions."""
    if not rig_store.is_rigged(obj):
        raise FapmuscleError(f"'{obj.name}' has no FAP Muscle rig")
    preview_on = obj.fapmuscle.preview
    obj.fapmuscle.preview = False  # no evaluation per cleared slider
    try:
        rig_store.clear_faps(obj)
    finally:
        obj.fapmuscle["preview"] = preview_on  # without the update callback
    rig_store.reset_preview(obj)


def remove(obj):
    """Remove the rig: preview keys (and a Basis the rig added), region groups, pivot empties and
    every stored property, leaving the mesh exactly as it was before rigging."""
    import bpy

    rig = obj.fapmuscle
    if not rig.is_rig and len(rig.feature_points) == 0:
        raise FapmuscleError(f"'{obj.name}' has no FAP Muscle rig")
    owned = json.loads(rig.owned_objects or "{}")
    if rig.is_rig:
        rig_store.remove_preview_key(obj, rig.had_shape_keys)
        for part in rig_store.rig_parts(obj).values():
            if part.type == "MESH":
                rig_store.remove_preview_key(part, part.name not in owned.get("part_keys", []))
    for vg in list(obj.vertex_groups):
        if vg.name.startswith(rig_store.REGION_GROUP_PREFIX):
            obj.vertex_groups.remove(vg)
    for name in owned.get("empties", []):
        ob = bpy.data.objects.get(name)
        if ob is not None and ob.type == "EMPTY":
            bpy.data.objects.remove(ob)
    rig_store.forget(obj)
    obj.property_unset("fapmuscle")


def find_and_set_parts(obj, candidates):
    """Classify the face's loose parts and the objects among `candidates` near it, and store
    them; returns parts_store.summary."""
    mesh_check.require_face(obj)
    return parts_store.find(obj, candidates)
