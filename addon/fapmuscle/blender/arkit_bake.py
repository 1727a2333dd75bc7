"""Bake ARKit Shapes: the 52 ARKit blendshapes as shape keys named as Apple names them, each the
muscle rig's pose for that shape's FAP values (arkit/table.py). Separate part objects (eyeballs,
teeth, tongue, lashes) get a key of the same name for every shape that moves them. Every pose is
solved before the scene is touched; a re-bake rewrites the keys of the same names in place, so
their animation and drivers stay."""

import json
import time

import numpy as np

from ..arkit import table
from ..core import _core
from ..errors import FapmuscleError
from . import compat, rig_store

RECORD = "fapmuscle_arkit"  # custom property on the rig: the last ARKit bake's report (JSON)
MOVE_EPS = 1e-6  # relative to the head diagonal: a part moved less gets no key for that shape


def _targets(obj):
    """{evaluate() key: mesh object} the shapes are written to: the face and its part objects."""
    parts = {k: ob for k, ob in rig_store.rig_parts(obj).items() if ob.type == "MESH"}
    return {"skin": obj, **parts}


def _poses(obj, progress=None):
    """{shape: {evaluate() key: local coordinates (N, 3)}} and {shape: skin motion / diagonal}."""
    rig = rig_store.face_rig(obj)
    targets = _targets(obj)
    neutral = {k: rig_store.neutral_positions(ob) for k, ob in targets.items()}
    face = {k: rig_store.local_to_face(obj, neutral[k], ob) for k, ob in targets.items()}
    to_local = {k: np.linalg.inv(rig_store.face_matrix(obj, ob)[:3, :3]).T
                for k, ob in targets.items()}
    diag = float(np.linalg.norm(np.ptp(face["skin"], axis=0)))
    zero = np.zeros(_core.NUM_FAPS)
    poses, motion, saturated = {}, {}, {}
    for i, name in enumerate(table.NAMES):
        rig.evaluate(zero)  # each shape solved from the neutral face
        pos = rig.evaluate(table.fap_vector(name))
        sat = (rig.last_report or {}).get("saturated_faps") or []
        if sat:
            saturated[name] = [int(f) for f in sat]
        poses[name] = {}
        for k in targets:
            if k not in pos:
                continue
            d = np.asarray(pos[k], dtype=np.float64) - face[k]
            if k == "skin" or np.abs(d).max(initial=0.0) > MOVE_EPS * diag:
                poses[name][k] = neutral[k] + d @ to_local[k]
        skin_d = np.asarray(pos["skin"]) - face["skin"]
        motion[name] = float(np.linalg.norm(skin_d, axis=1).max(initial=0.0)) / diag
        if progress:
            progress((i + 1) / len(table.NAMES))
    return targets, poses, motion, saturated


def _write(ob, shapes):
    """Write {shape: local coordinates} as shape keys of `ob`; remove its ARKit keys not given."""
    if ob.data.shape_keys is None:
        ob.shape_key_add(name=rig_store.BASIS_KEY, from_mix=False)
    blocks = ob.data.shape_keys.key_blocks
    for name in table.NAMES:
        kb = blocks.get(name)
        if name not in shapes:
            if kb is not None:
                ob.shape_key_remove(kb)
            continue
        if kb is None:
            kb = ob.shape_key_add(name=name, from_mix=False)
            kb.value = 0.0
        compat.shape_key_set_co(kb, np.ascontiguousarray(shapes[name], dtype=np.float32).ravel())
    ob.data.shape_keys.update_tag()
    ob.data.update_tag()


def bake_shapes(obj, progress=None):
    """Bake the 52 shapes onto the rigged face `obj` and its parts; returns the report."""
    if not rig_store.is_rigged(obj):
        raise FapmuscleError(f"'{obj.name}' has no FAP Muscle rig: build one first")
    t0 = time.perf_counter()
    targets, poses, motion, saturated = _poses(obj, progress)
    counts = {}
    for k, ob in targets.items():
        shapes = {name: p[k] for name, p in poses.items() if k in p}
        if shapes or k == "skin":
            _write(ob, shapes)
            counts[ob.name] = len(shapes)
    still = [n for n, m in motion.items() if m <= MOVE_EPS and len(poses[n]) == 1]
    report = dict(shapes=len(table.NAMES), objects=counts, seconds=time.perf_counter() - t0,
                  skin_motion=motion, still=still, saturated=saturated)
    obj[RECORD] = json.dumps(report, sort_keys=True)
    return report


def summary(rep):
    line = (f"{rep['shapes']} ARKit shapes on " +
            ", ".join(f"{name} ({n})" for name, n in rep["objects"].items()) +
            f" in {rep['seconds']:.1f} s")
    if rep["still"]:
        line += f"; moving nothing on this rig: {', '.join(rep['still'])}"
    return line
