"""The face's pieces on the object (`obj.fapmuscle.parts`): its loose parts and the part objects,
each with a kind and a confidence, found by geometry and reassignable by the user. The part slots
(eyeball_l, ..., tongue) name the part objects the core moves: an object that is wholly one of
those parts moves only while it is in that slot (clearing the slot takes the part off the rig)."""

from collections import Counter

import numpy as np

from .. import parts as face_parts
from ..parts.kinds import KINDS, PART_NAMES, STILL, motion
from ..parts.layout import Layout, object_key
from . import properties, rig_store

HEAD_PAD = 0.05  # a part object's centre lies within the face's bounding box grown by this


# ---------------------------------------------------------------- what the face is made of
def part_objects(obj):
    """The other objects of the face, slot objects first, each once."""
    rig = obj.fapmuscle
    out = [getattr(rig, n) for n in PART_NAMES if getattr(rig, n) is not None]
    out += [p.object for p in rig.parts if p.object is not None]
    seen = set()
    return [o for o in out if o.type == "MESH" and o != obj and not (o in seen or seen.add(o))]


def face_meshes(obj, objects):
    """{object name: (neutral vertices (n,3) face axes, polygons)} of obj and `objects`."""
    return {ob.name: (rig_store.local_to_face(obj, rig_store.neutral_positions(ob), ob),
                      rig_store.mesh_polygons(ob.data)) for ob in [obj, *objects]}


def points_face(obj):
    """{fdp: (x, y, z)} face axes of the stored feature points."""
    m = rig_store.face_matrix(obj)
    return {fp.fdp: rig_store.transform([fp.co], m)[0] for fp in obj.fapmuscle.feature_points}


def pieces_and_kinds(obj):
    """(pieces, kinds, meshes) of the face: kinds as stored; pieces without an entry are
    classified now; a slot object's pieces take the slot's kind."""
    meshes = face_meshes(obj, part_objects(obj))
    pieces, found = face_parts.find(meshes, points_face(obj))
    stored = {(_owner(obj, p), p.first): p.kind for p in obj.fapmuscle.parts}
    slot_of = {getattr(obj.fapmuscle, n).name: n for n in PART_NAMES
               if getattr(obj.fapmuscle, n) is not None}
    kinds = [slot_of.get(p.source, stored.get((p.source, p.first), kind))
             for p, (kind, _) in zip(pieces, found)]
    whole = _whole_objects(pieces, kinds, obj.name)
    kinds = [STILL if p.source in whole and p.source not in slot_of else k
             for p, k in zip(pieces, kinds)]
    return pieces, kinds, meshes


def layout(obj, crop=True):
    """The parts.layout.Layout of the face as stored; `crop`: a skin that goes on below the
    head is cropped to the head (from the feature points)."""
    pieces, kinds, meshes = pieces_and_kinds(obj)
    return Layout(obj.name, pieces, kinds, {k: v for k, (v, _) in meshes.items()},
                  points_face(obj) if crop else None)


def rig_outputs(obj):
    """{evaluate() key: Object} of the part objects that move: slot objects by slot name, other
    objects as 'object:<name>'."""
    rig = obj.fapmuscle
    out = {n: getattr(rig, n) for n in PART_NAMES if getattr(rig, n) is not None}
    slotted = set(out.values())
    kinds = {}
    for p in rig.parts:
        if p.object is not None and p.object not in slotted:
            kinds.setdefault(p.object, set()).add(p.kind)
    for ob, ks in kinds.items():
        whole = len(ks) == 1 and next(iter(ks)) in PART_NAMES
        if not whole and any(motion(k) != STILL for k in ks):
            out[object_key(ob.name)] = ob
    return out


def _owner(obj, entry):
    """The name of the object the entry's piece is in; None once that object is gone."""
    if entry.of_face:
        return obj.name
    return entry.object.name if entry.object is not None else None


# ---------------------------------------------------------------- finding and storing
def near_head(obj, candidates):
    """The mesh objects among `candidates` whose centre lies within the face's bounding box."""
    m = np.array(obj.matrix_world, dtype=np.float64)
    box = rig_store.transform(np.array([c[:] for c in obj.bound_box]), m)
    lo, hi = box.min(0), box.max(0)
    pad = HEAD_PAD * (hi - lo)
    out = []
    for ob in candidates:
        if ob == obj or ob.type != "MESH" or not len(ob.data.polygons):
            continue
        centre = rig_store.transform(rig_store.neutral_positions(ob),
                                     np.array(ob.matrix_world, dtype=np.float64)).mean(0)
        if np.all(centre >= lo - pad) and np.all(centre <= hi + pad):
            out.append(ob)
    return out


def find(obj, candidates):
    """Classify the face's loose parts and the objects near it, and store them (replacing the
    stored parts and filling the slots). Returns [{name, object, kind, confidence, vertices}]."""
    objects = near_head(obj, candidates)
    pieces, found = face_parts.find(face_meshes(obj, objects), points_face(obj))
    by_name = {ob.name: ob for ob in objects}
    rig = obj.fapmuscle
    for name, kind in _whole_objects(pieces, [k for k, _ in found], obj.name).items():
        if getattr(rig, kind) is None or getattr(rig, kind).name not in by_name:
            setattr(rig, kind, by_name[name])
    counts, seen = Counter(p.source for p in pieces), Counter()
    properties._quiet[0] += 1  # the slots are set above, not by each kind's update
    try:
        rig.parts.clear()
        for piece, (kind, conf) in zip(pieces, found):
            e = rig.parts.add()
            e.object = by_name.get(piece.source)
            e.of_face = piece.source == obj.name
            e.first, e.count, e.kind, e.confidence = piece.first, len(piece), kind, conf
            k = seen[piece.source]
            seen[piece.source] += 1
            own = f"#{k}"  # a loose part, numbered in its object
            e.name = own if e.of_face else piece.source if counts[piece.source] == 1 \
                else f"{piece.source} {own}"
    finally:
        properties._quiet[0] -= 1
    rig_store.touch(obj)
    return summary(obj)


def _whole_objects(pieces, kinds, face):
    """{object name: core part name} of the part objects whose every piece is that one part."""
    by_object = {}
    for piece, kind in zip(pieces, kinds):
        if piece.source != face:
            by_object.setdefault(piece.source, set()).add(kind)
    return {o: next(iter(k)) for o, k in by_object.items()
            if len(k) == 1 and next(iter(k)) in PART_NAMES}


def kind_changed(entry, obj):
    """After the user reassigns a part object's piece: a core kind puts the object in that slot,
    and a slot whose object no longer has a piece of its kind is cleared."""
    rig = obj.fapmuscle
    ob = entry.object
    if ob is None:
        return
    if entry.kind in PART_NAMES:
        setattr(rig, entry.kind, ob)
    for name in PART_NAMES:
        if getattr(rig, name) == ob and not any(p.object == ob and p.kind == name
                                                for p in rig.parts):
            setattr(rig, name, None)


def summary(obj):
    """[{name, object, loose_part, kind, label, confidence, vertices}] of the stored parts:
    loose_part is the piece's lowest vertex in its object, None for a part object of one piece."""
    entries = [p for p in obj.fapmuscle.parts if _owner(obj, p) is not None]
    pieces = Counter(_owner(obj, p) for p in entries)
    out = []
    for p in entries:
        owner = _owner(obj, p)
        whole = not p.of_face and pieces[owner] == 1
        out.append({"name": f"{obj.name} {p.name}" if p.of_face else p.name,
                    "object": owner, "loose_part": None if whole else p.first, "kind": p.kind,
                    "label": KINDS[p.kind][0], "confidence": round(p.confidence, 3),
                    "vertices": p.count})
    return out
