"""Separate parts (eyeballs, teeth, tongue) in both bake modes: their own shape keys from the
streaming basis of their per-frame solved positions, to the same error bound as the skin. A rigid
motion about a fixed centre is exactly a mix of at most 12 displacement fields (the 9 rotation
entries and the 3 translation components act linearly on the rest positions), so rigid parts cost
a few keys and non-rigid ones (a dilating pupil, a rolling tongue) are covered by the same path."""

from ..core import _core
from . import rig_store
from .bake_exact import ExactShapes


class PartBake:
    """One part's exact basis, and the largest vertex distance a rigid motion (Kabsch) leaves in
    any frame, so the report says whether the part moved as a rigid body."""

    def __init__(self, obj, neutral, bound, max_shapes):
        self.obj = obj
        self.shapes = ExactShapes(neutral, bound, max_shapes)
        self.rigid_residual = 0.0

    def put(self, positions):
        """The next frames' solved positions (k, M, 3)."""
        self.shapes.put(positions)
        if len(self.shapes.neutral) >= 3:
            fit = _core.rigid_fit(self.shapes.neutral, positions)
            self.rigid_residual = max(self.rigid_residual, float(fit["max_residual"].max()))


def collect(obj, rig_output_names, bound, max_shapes):
    """{part name: PartBake} for the rig's mesh parts the core evaluates."""
    out = {}
    for name, ob in rig_store.rig_parts(obj).items():
        if ob.type != "MESH" or name not in rig_output_names:
            continue
        neutral = rig_store.local_to_face(obj, rig_store.neutral_positions(ob), ob)
        out[name] = PartBake(ob, neutral, bound, max_shapes)
    return out


def keysets(parts):
    """{part name: (Object, KeySet, stats)}; a part that never moves gets no keys."""
    out = {}
    for name, part in parts.items():
        ks, stats = part.shapes.keys()
        stats["rigid_residual"] = part.rigid_residual
        out[name] = (part.obj, ks, stats)
    return out
