"""Between the rig stored on the object (properties.py) and the native FaceRig: builds the rig from
the NEUTRAL mesh, caches it per object, reads the FAP values of the current frame and writes the
core's positions back through the "FAP Preview" shape key (bulk foreach_set, no per-vertex loops).

Spaces: the core works in face axes (face looks along -Y, +Z up, face's left at +X). For an object,
face_matrix(obj) = R @ obj.matrix_world maps its local coordinates there, R being the stored
world->face rotation (identity for a face already looking along -Y in the world)."""

import json
import secrets

import numpy as np

from ..core import _core
from .. import fap_names
from ..errors import FapmuscleError
from ..parts.object_rig import ObjectRig, core_inputs
from . import compat
from .properties import LOW_LEVEL_FAPS, PIVOT_NAMES, REGION_KEYS

PREVIEW_KEY = "FAP Preview"
BASIS_KEY = "Basis"
REGION_GROUP_PREFIX = "FAP "
_FAP_INDEX = [(f["number"] - 1, f["name"]) for f in LOW_LEVEL_FAPS]
_cache = {}  # object name -> (key, FaceRig)


# ---------------------------------------------------------------- state
def is_rigged(obj):
    return obj is not None and obj.type == "MESH" and obj.fapmuscle.is_rig


def touch(obj):
    """Mark the stored rig as changed: the next face_rig(obj) rebuilds. A random token (not a
    counter) so that undo followed by a different change cannot match a stale cache entry."""
    if obj is None or not hasattr(obj, "fapmuscle"):
        return
    obj.fapmuscle.rig_token = secrets.token_hex(8)
    _cache.pop(obj.name_full, None)


def remember(obj, face):
    """Cache a FaceRig just built from the stored rig (saves building it twice)."""
    _cache[obj.name_full] = (_cache_key(obj), face)


def forget(obj):
    _cache.pop(obj.name_full, None)


def rig_parts(obj):
    """{evaluate() key: Object} of the part objects the rig moves: the slot objects by slot name
    (eyeball_l, ..., tongue), others (lashes, ...) as 'object:<name>'."""
    from . import parts_store

    return parts_store.rig_outputs(obj)


def rig_pivots(obj):
    rig = obj.fapmuscle
    return {n: getattr(rig, n) for n in PIVOT_NAMES if getattr(rig, n) is not None}


# ---------------------------------------------------------------- spaces
def face_rotation(obj):
    """(3,3) world -> face rotation found when the points were placed (rows: face x, y, z)."""
    return np.array(obj.fapmuscle.face_rotation, dtype=np.float64).reshape(3, 3)


def set_face_rotation(obj, rotation):
    """Store the world -> face rotation and fix the rig's frame to the object as it is now: the
    rig then works in the object's own space, so moving the object later moves the face with it
    without a rebuild."""
    rig = obj.fapmuscle
    rig.face_rotation = np.asarray(rotation, dtype=np.float64).ravel()
    r4 = np.eye(4)
    r4[:3, :3] = face_rotation(obj)
    rig.rig_matrix = (r4 @ np.array(obj.matrix_world, dtype=np.float64)).ravel()
    rig.rig_matrix_set = True


def rig_matrix(obj):
    """4x4 from the object's local coordinates to the rig's face axes."""
    rig = obj.fapmuscle
    if rig.rig_matrix_set:
        return np.array(rig.rig_matrix, dtype=np.float64).reshape(4, 4)
    r4 = np.eye(4)  # not fixed yet (points imported, no build): follow the object
    r4[:3, :3] = face_rotation(obj)
    return r4 @ np.array(obj.matrix_world, dtype=np.float64)


def world_matrix(obj):
    """4x4 from world coordinates to the rig's face axes (as the object stands now)."""
    return rig_matrix(obj) @ np.linalg.inv(np.array(obj.matrix_world, dtype=np.float64))


def face_matrix(obj, other=None):
    """4x4 mapping local coordinates of `other` (default obj) to the rig's face axes."""
    if other is None or other == obj:
        return rig_matrix(obj)
    return world_matrix(obj) @ np.array(other.matrix_world, dtype=np.float64)


def transform(points, m):
    return np.asarray(points, dtype=np.float64) @ m[:3, :3].T + m[:3, 3]


def local_to_face(obj, points, other=None):
    return transform(points, face_matrix(obj, other))


def face_to_local(obj, points, other=None):
    return transform(points, np.linalg.inv(face_matrix(obj, other)))


def world_to_face(obj, points):
    return transform(points, world_matrix(obj))


def face_to_world(obj, points):
    return transform(points, np.linalg.inv(world_matrix(obj)))


# ---------------------------------------------------------------- mesh arrays
def mesh_positions(mesh):
    co = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    return co.reshape(-1, 3).astype(np.float64)


def neutral_positions(obj):
    """(N, 3) float64 local positions of the neutral face: the Basis (reference) shape key, or the
    mesh itself when it has no shape keys."""
    mesh = obj.data
    keys = mesh.shape_keys
    if keys is None or keys.reference_key is None:
        return mesh_positions(mesh)
    co = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
    compat.shape_key_get_co(keys.reference_key, co)
    return co.reshape(-1, 3).astype(np.float64)


def mesh_polygons(mesh):
    """The polygons as a list of vertex-index lists."""
    n = len(mesh.polygons)
    totals = np.empty(n, dtype=np.int32)
    mesh.polygons.foreach_get("loop_total", totals)
    flat = np.empty(int(totals.sum()), dtype=np.int32)
    mesh.polygons.foreach_get("vertices", flat)
    return [a.tolist() for a in np.split(flat, np.cumsum(totals)[:-1])] if n else []


# ---------------------------------------------------------------- stored rig -> core inputs
def feature_points_for_core(obj):
    """FDP id -> face-object vertex index, or (x, y, z) in face axes for points off the skin."""
    out = {}
    m = face_matrix(obj)
    for fp in obj.fapmuscle.feature_points:
        if fp.object == "skin" and 0 <= fp.vertex < len(obj.data.vertices):
            out[fp.fdp] = int(fp.vertex)
        else:
            out[fp.fdp] = tuple(transform([fp.co], m)[0])
    return out


def feature_points_world(obj):
    """FDP id -> (x, y, z) in world axes (for reports)."""
    m = np.array(obj.matrix_world, dtype=np.float64)
    return {fp.fdp: tuple(transform([fp.co], m)[0]) for fp in obj.fapmuscle.feature_points}


def region_weights(obj):
    """(N,) int32 region ids from the vertex groups "FAP <region>" (largest weight wins), or None
    when the object has none. Runs at build time only (Blender has no bulk read for groups)."""
    names = list(_core.REGIONS)
    group_region = {}
    for vg in obj.vertex_groups:
        if vg.name.startswith(REGION_GROUP_PREFIX) and vg.name[len(REGION_GROUP_PREFIX):] in names:
            group_region[vg.index] = names.index(vg.name[len(REGION_GROUP_PREFIX):])
    if not group_region:
        return None
    ids = np.zeros(len(obj.data.vertices), dtype=np.int32)
    for v in obj.data.vertices:
        best = 0.0
        for g in v.groups:
            rid = group_region.get(g.group)
            if rid is not None and g.weight > best:
                best, ids[v.index] = g.weight, rid
    return ids


def has_region_groups(obj):
    return any(vg.name.startswith(REGION_GROUP_PREFIX) for vg in obj.vertex_groups)


def write_region_groups(obj, ids):
    """Vertex groups "FAP <region>" from (N,) region ids (weight 1), replacing earlier ones."""
    for vg in list(obj.vertex_groups):
        if vg.name.startswith(REGION_GROUP_PREFIX):
            obj.vertex_groups.remove(vg)
    ids = np.asarray(ids)
    for rid, name in enumerate(_core.REGIONS):
        members = np.nonzero(ids == rid)[0]
        if name == "other" or not len(members):
            continue
        vg = obj.vertex_groups.new(name=REGION_GROUP_PREFIX + name)
        vg.add(members.tolist(), 1.0, "REPLACE")


def rig_settings(obj):
    """_core.RigSettings from the stored solver settings and per-region values."""
    rig = obj.fapmuscle
    settings = _core.RigSettings()
    if rig.solver_json:
        d = _merge_known(settings.to_dict(), json.loads(rig.solver_json))
        settings = _core.RigSettings.from_dict(d)
    for r in rig.regions:
        if r.name in _core.REGIONS:
            settings.set_region(r.name, **{k: getattr(r, k) for k in REGION_KEYS})
    settings.faps_from_neutral = rig.faps_from_neutral  # the panel's switch, not the JSON's
    return settings


def _merge_known(defaults, stored):
    """`defaults` updated with the values of `stored` whose keys it knows (recursively), so a
    .blend saved by another version of the core still opens: unknown settings are dropped."""
    out = dict(defaults)
    for k, v in stored.items():
        if k not in defaults:
            continue
        out[k] = _merge_known(defaults[k], v) if isinstance(defaults[k], dict) and \
            isinstance(v, dict) else v
    return out


def store_settings(obj, settings):
    """Copy a RigSettings into the stored rig (regions collection + solver JSON)."""
    rig = obj.fapmuscle
    d = settings.to_dict()
    regions = d.pop("regions", {})
    rig.faps_from_neutral = d.pop("faps_from_neutral")
    rig.solver_json = json.dumps(d, sort_keys=True)
    rig.regions.clear()
    for name in _core.REGIONS:
        r = rig.regions.add()
        r.name = name
        vals = regions.get(name) or {}
        for k in REGION_KEYS:
            if k in vals:
                setattr(r, k, vals[k])


def build_inputs(obj):
    """(FaceRig's arguments, the face's parts.layout.Layout) from the stored rig and the neutral
    meshes: the skin pieces (cropped to the head) are the core's skin."""
    from . import parts_store

    layout = parts_store.layout(obj)
    kw = core_inputs(layout, feature_points_for_core(obj), region_weights(obj))
    kw["settings"] = rig_settings(obj)
    return kw, layout


def make_rig(obj, inputs=None, **overrides):
    """A new rig from the stored rig (keyword arguments replace FaceRig's arguments), with the
    user's muscle edits applied: an ObjectRig, answering for every vertex of the objects.
    `inputs`: build_inputs(obj) made before, for a caller building many rigs of one face."""
    kw, layout = inputs or build_inputs(obj)
    kw = {**kw, **overrides}
    face = ObjectRig(_core.FaceRig(**kw), layout)
    apply_muscle_overrides(face, muscle_overrides(obj))
    pivot = obj.fapmuscle.jaw_pivot
    if pivot is not None and has_jaw(face):
        face.set_jaw_pivot(tuple(world_to_face(obj, [tuple(pivot.matrix_world.translation)])[0]))
    eyes = dict(face.eye_centers)
    for empty_name, part in (("eye_center_l", "eyeball_l"), ("eye_center_r", "eyeball_r")):
        empty = getattr(obj.fapmuscle, empty_name)
        if empty is not None and part in eyes:
            centre = world_to_face(obj, [tuple(empty.matrix_world.translation)])[0]
            face.set_eye_center(part, tuple(centre))
    return face


def has_jaw(face):
    """Whether the rig moves a jaw (open_jaw, FAP 3, needs the jaw's feature points)."""
    return fap_names.NUMBER["open_jaw"] not in dict(face.unsupported_faps)


def apply_muscle_overrides(face, overrides):
    if not overrides:
        return
    muscles = [dict(m) for m in face.muscles]
    for i, d in overrides:
        if i < len(muscles) and muscles[i]["fap"] == d["fap"]:
            muscles[i].update(d)
    face.set_muscles(muscles)


def muscle_overrides(obj):
    """[(index, {fap, phi, rs, rf, gain, v1, v2})] of the muscles the user edited."""
    return [(i, dict(fap=m.fap, phi=m.phi, rs=m.rs, rf=m.rf, gain=m.gain, v1=tuple(m.v1),
                     v2=tuple(m.v2)))
            for i, m in enumerate(obj.fapmuscle.muscles) if m.edited]


def _cache_key(obj):
    """What the built rig depends on besides the stored data: parts and pivots relative to the
    face object (moving the whole head changes nothing)."""
    inv = np.linalg.inv(np.array(obj.matrix_world, dtype=np.float64))
    others = list(rig_parts(obj).values()) + list(rig_pivots(obj).values())
    rel = np.array([inv @ np.array(o.matrix_world, dtype=np.float64) for o in others])
    return (obj.fapmuscle.rig_token, len(obj.data.vertices), tuple(o.name for o in others)), rel


def _same_key(a, b):
    """Equal stored state, and relative transforms equal up to float32 noise."""
    return a[0] == b[0] and a[1].shape == b[1].shape and np.allclose(a[1], b[1], rtol=0,
                                                                      atol=1e-5)


def face_rig(obj):
    """The object's _core.FaceRig, built from the stored rig and the neutral mesh and cached until
    the rig's settings, parts, pivots or transforms change."""
    if not is_rigged(obj):
        raise FapmuscleError(f"'{obj.name}' has no FAP Muscle rig: build one first")
    key = _cache_key(obj)
    hit = _cache.get(obj.name_full)
    if hit is not None and _same_key(hit[0], key):
        return hit[1]
    try:
        rig = make_rig(obj)
    except (ValueError, RuntimeError, KeyError, TypeError) as exc:
        raise FapmuscleError(f"the rig of '{obj.name}' could not be built: {exc}") from exc
    _cache[obj.name_full] = (key, rig)
    return rig


# ---------------------------------------------------------------- frame values
def frame_values(obj):
    """(faps (68,), viseme (3,), expression (4,)) float64 from obj.fapmuscle.faps."""
    p = obj.fapmuscle.faps
    faps = fap_names.zeros()
    for i, name in _FAP_INDEX:
        faps[i] = getattr(p, name)
    viseme = np.array([p.viseme_select1, p.viseme_select2, p.viseme_blend], dtype=np.float64)
    expression = np.array([p.expression_select1, p.expression_intensity1, p.expression_select2,
                           p.expression_intensity2], dtype=np.float64)
    return faps, viseme, expression


def clear_faps(obj):
    p = obj.fapmuscle.faps
    for _, name in _FAP_INDEX:
        setattr(p, name, 0.0)
    for name in ("viseme_select1", "viseme_select2", "expression_select1", "expression_select2"):
        setattr(p, name, 0)
    for name in ("viseme_blend", "expression_intensity1", "expression_intensity2"):
        setattr(p, name, 0.0)


# ---------------------------------------------------------------- writing positions
def ensure_preview_key(ob):
    """The "FAP Preview" shape key of `ob` (value 1), creating Basis first when needed."""
    if ob.data.shape_keys is None:
        ob.shape_key_add(name=BASIS_KEY, from_mix=False)
    kb = ob.data.shape_keys.key_blocks.get(PREVIEW_KEY)
    if kb is None:
        kb = ob.shape_key_add(name=PREVIEW_KEY, from_mix=False)
    kb.value = 1.0
    return kb


def write_key(ob, local_positions):
    kb = ensure_preview_key(ob)
    flat = np.ascontiguousarray(local_positions, dtype=np.float32).ravel()
    if flat.size != len(kb.data) * 3:
        raise FapmuscleError(f"'{ob.name}' has {len(kb.data)} vertices, the rig gave "
                             f"{flat.size // 3}: rebuild the rig after editing the mesh")
    compat.shape_key_set_co(kb, flat)
    ob.data.shape_keys.update_tag()
    ob.data.update_tag()


def apply_positions(obj, positions):
    """Write FaceRig.evaluate() output (face axes; 'skin' and parts) into the preview shape keys
    of the face object and its part objects, as displacements from the neutral: a vertex the rig
    leaves where it was keeps its neutral coordinates exactly."""
    parts = rig_parts(obj)
    for name, pos in positions.items():
        ob = obj if name == "skin" else parts.get(name)
        if ob is None or ob.type != "MESH":
            continue
        local = neutral_positions(ob)
        d = np.asarray(pos) - local_to_face(obj, local, ob)
        write_key(ob, local + d @ np.linalg.inv(face_matrix(obj, ob)[:3, :3]).T)


def reset_preview(obj):
    """Preview keys back to the exact neutral positions (copied from Basis, not evaluated)."""
    for ob in [obj] + list(rig_parts(obj).values()):
        keys = ob.data.shape_keys if ob.type == "MESH" else None
        if keys is None or keys.key_blocks.get(PREVIEW_KEY) is None:
            continue
        write_key(ob, neutral_positions(ob))


def remove_preview_key(ob, had_keys):
    """Delete the preview key (and the Basis when the rig created it), leaving the mesh as it was."""
    keys = ob.data.shape_keys
    if keys is None:
        return
    kb = keys.key_blocks.get(PREVIEW_KEY)
    if kb is not None:
        ob.shape_key_remove(kb)
    keys = ob.data.shape_keys
    if not had_keys and keys is not None and len(keys.key_blocks) == 1:
        ob.shape_key_remove(keys.key_blocks[0])
