"""Separate parts (eyeballs, teeth, tongue) in both bake modes: their own shape keys from the SVD
of their per-frame solved positions, to the same error bound as the skin. A rigid motion about a
fixed centre is exactly a mix of at most 12 displacement fields (the 9 rotation entries and the 3
translation components act linearly on the rest positions), so rigid parts cost a few keys and
non-rigid ones (a dilating pupil, a rolling tongue) are covered by the same path."""

import numpy as np

from ..core import _core
from . import rig_store
from .bake_exact import Displacements, svd_keys


def collect(obj, frames, rig_output_names):
    """{part name: (Object, Displacements)} for the rig's mesh parts the core evaluates."""
    out = {}
    for name, ob in rig_store.rig_parts(obj).items():
        if ob.type != "MESH" or name not in rig_output_names:
            continue
        neutral = rig_store.local_to_face(obj, rig_store.neutral_positions(ob), ob)
        out[name] = (ob, Displacements(frames, neutral))
    return out


def keysets(parts, bound, max_shapes):
    """{part name: (Object, KeySet, stats)}; a part that never moves gets no keys. stats also
    hold rigid_residual: the largest vertex distance a rigid motion (Kabsch) leaves in any
    frame, so the report says whether the part moved as a rigid body."""
    out = {}
    for name, (ob, disp) in parts.items():
        ks, stats = svd_keys(disp, bound, max_shapes)
        if len(disp.neutral) >= 3:
            fit = _core.rigid_fit(disp.neutral, disp.neutral + disp.data.astype(np.float64))
            stats["rigid_residual"] = float(fit["max_residual"].max(initial=0.0))
        out[name] = (ob, ks, stats)
    return out
