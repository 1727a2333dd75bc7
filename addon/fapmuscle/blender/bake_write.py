"""Writes a BakeResult into the scene as one all-or-nothing step: new shape keys under temporary
names and new actions are built first (removed again if anything fails), then the previous bake's
keys are removed, the new ones renamed and the actions swapped in. Bulk writes only."""

import json

import numpy as np

from . import bake_fcurves, rig_store

PREFIX = "fap:"  # every shape key a bake makes
TEMP = "fap~new:"  # while a bake is being written
RECORD = "fapmuscle_bake"  # custom property on the rig object: the last bake's report (JSON)


def is_bake_key(name):
    return name.startswith(PREFIX)


def _is_bake_curve(path):
    return path.startswith('key_blocks["' + PREFIX)


def _local_shapes(obj, ob, keyset):
    """Shape-key coordinates (K, N*3) float32 in ob's local space from face-axis displacements."""
    inv = np.linalg.inv(rig_store.face_matrix(obj, ob)[:3, :3])
    base = rig_store.neutral_positions(ob)
    return [np.ascontiguousarray(base + d @ inv.T, dtype=np.float32).ravel()
            for d in keyset.shapes]


class _Target:
    """One mesh object's part of the write: its new keys, new action and what to undo."""

    def __init__(self, ob, keyset):
        self.ob, self.keyset = ob, keyset
        self.created_basis = False
        self.new_keys = []
        self.action = None

    def build(self, obj, frames):
        ob, ks = self.ob, self.keyset
        if not ks.names:
            return 0, 0  # nothing moves: no keys, no action (commit still clears an old bake)
        if ob.data.shape_keys is None:
            ob.shape_key_add(name=rig_store.BASIS_KEY, from_mix=False)
            self.created_basis = True
        for name, co, w in zip(ks.names, _local_shapes(obj, ob, ks), ks.weights.T):
            kb = ob.shape_key_add(name=TEMP + name[len(PREFIX):], from_mix=False)
            self.new_keys.append(kb.name)
            kb.data.foreach_set("co", co)
            kb.slider_min = max(-10.0, min(0.0, float(np.floor(w.min()))))
            kb.slider_max = min(10.0, max(1.0, float(np.ceil(w.max()))))
            kb.value = 0.0
        key = ob.data.shape_keys
        self.action = bake_fcurves.new_action(f"{ob.name} FAP bake", key, drop=_is_bake_curve)
        fcurves = bake_fcurves.compat.action_fcurves(self.action, key)
        for name, w in zip(ks.names, ks.weights.T):
            bake_fcurves.write_curve(fcurves, f'key_blocks["{name}"].value', frames, w,
                                     group="FAP bake")
        return len(ks.names), len(ks.names) * len(frames)

    def rollback(self):
        keys = self.ob.data.shape_keys
        if keys is not None:
            for name in self.new_keys:
                kb = keys.key_blocks.get(name)
                if kb is not None:
                    self.ob.shape_key_remove(kb)
            if self.created_basis and self.ob.data.shape_keys is not None:
                self.ob.shape_key_clear()
        bake_fcurves.discard_action(self.action)

    def commit(self):
        ob = self.ob
        if self.action is None:
            _remove_from(ob)
            return
        remove_keys(ob)
        blocks = ob.data.shape_keys.key_blocks
        for temp in self.new_keys:
            blocks[temp].name = PREFIX + temp[len(TEMP):]
        bake_fcurves.swap_action(ob.data.shape_keys, self.action)


def remove_keys(ob):
    """Remove every bake shape key of `ob` (the curves go with the action that replaces them)."""
    keys = ob.data.shape_keys if ob.type == "MESH" else None
    if keys is None:
        return 0
    old = [kb for kb in keys.key_blocks if is_bake_key(kb.name)]
    for kb in old:
        ob.shape_key_remove(kb)
    return len(old)


def write(obj, result):
    """Write the result; returns (shape keys, F-curves, keyframes) written."""
    frames = result.frames.astype(np.float64)
    targets = [_Target(obj, result.skin)]
    targets += [_Target(ob, ks) for ob, ks, _ in result.parts.values()]
    counts = np.zeros(2, dtype=np.int64)
    try:
        for t in targets:
            counts += t.build(obj, frames)
    except BaseException:
        for t in reversed(targets):
            t.rollback()
        raise
    for t in targets:
        t.commit()
    # the baked keys now carry the animation: the live preview would add it a second time
    if obj.fapmuscle.preview:
        obj.fapmuscle.preview = False
    rig_store.reset_preview(obj)
    n_keys = int(counts[0])
    return n_keys, n_keys, int(counts[1])


def _remove_from(ob):
    """Remove ob's bake keys and their F-curves in place; returns the number of keys."""
    if ob.type != "MESH" or ob.data.shape_keys is None:
        return 0
    key = ob.data.shape_keys
    ad = key.animation_data
    if ad is not None and ad.action is not None:
        fcurves = bake_fcurves.compat.action_fcurves(ad.action, key)
        for fc in [fc for fc in fcurves if _is_bake_curve(fc.data_path)]:
            fcurves.remove(fc)
    return remove_keys(ob)


def remove(obj):
    """Remove the bake from the rig and its parts: keys, their F-curves, the record. Returns the
    number of shape keys removed."""
    n = 0
    for ob in [obj] + list(rig_store.rig_parts(obj).values()):
        n += _remove_from(ob)
    if RECORD in obj:
        del obj[RECORD]
    return n


def store_record(obj, report):
    obj[RECORD] = json.dumps(report, sort_keys=True)


def record(obj):
    raw = obj.get(RECORD)
    return json.loads(raw) if raw else None


