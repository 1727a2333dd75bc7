"""Cut a joined mouth open (MediaPipe's canonical face has no lip slit): the lip line found by
detect.cut_mouth is split into two edge chains, an ordinary mesh edit through bmesh that undo
reverses. Refuses on a rigged face (the rig's vertex indices would no longer match)."""

import bmesh
import numpy as np

from ..errors import FapmuscleError
from . import mesh_check


def cut(obj, forward="AUTO"):
    """Split the lip-line edges of `obj`; returns how many edges were split."""
    from ..detect import cut_mouth

    mesh_check.require_face(obj)
    if obj.fapmuscle.is_rig:
        raise FapmuscleError(f"'{obj.name}' is rigged: remove the rig before cutting the mouth")
    if obj.data.shape_keys is not None:
        raise FapmuscleError(f"'{obj.name}' has shape keys: a cut would have to split them too; "
                             "apply or remove them first")
    verts, polys = mesh_check.world_mesh(obj)
    res = cut_mouth(verts, polys, forward=None if forward == "AUTO" else forward)
    pairs = {tuple(sorted(map(int, e))) for e in res["edges"]}
    if not pairs:
        raise FapmuscleError(f"no lip line found on '{obj.name}': is the mouth already open?")
    bm = bmesh.new()
    try:
        bm.from_mesh(obj.data)
        bm.verts.ensure_lookup_table()
        edges = [e for e in bm.edges if tuple(sorted((e.verts[0].index, e.verts[1].index))) in pairs]
        if len(edges) != len(pairs):
            raise FapmuscleError(f"the lip line of '{obj.name}' names {len(pairs) - len(edges)} "
                                 "edges the mesh does not have")
        bmesh.ops.split_edges(bm, edges=edges)
        bm.to_mesh(obj.data)
    finally:
        bm.free()
    obj.data.update()
    return len(edges)
