"""Cut a joined mouth open (MediaPipe's canonical face has no lip slit): the lip line found by
detect.cut_mouth is split into two edge chains, an ordinary mesh edit through bmesh that undo
reverses. Refuses on a rigged face (the rig's vertex indices would no longer match)."""

import bmesh
from ..errors import FapmuscleError
from . import mesh_check


def cut(obj, forward="AUTO"):
    """Split `obj` along its lip line (from detect.cut_mouth); returns how many vertices the cut
    added (one copy per interior vertex of the line; the corners stay joined)."""
    from ..detect import cut_mouth, detect_feature_points

    mesh_check.require_face(obj)
    if obj.fapmuscle.is_rig:
        raise FapmuscleError(f"'{obj.name}' is rigged: remove the rig before cutting the mouth")
    if obj.data.shape_keys is not None:
        raise FapmuscleError(f"'{obj.name}' has shape keys: a cut would have to split them too; "
                             "apply or remove them first")
    verts, polys = mesh_check.world_mesh(obj)
    try:
        points = detect_feature_points(verts, polys, forward=None if forward == "AUTO" else forward)
        _, _, info = cut_mouth(verts, polys, points)
    except FapmuscleError as exc:
        raise FapmuscleError(f"'{obj.name}': {exc}") from exc
    if info["already_open"]:
        raise FapmuscleError(f"the mouth of '{obj.name}' is already open: nothing to cut")
    line = info["line"]
    pairs = {tuple(sorted(p)) for p in zip(line[:-1], line[1:])}
    n_before = len(obj.data.vertices)
    bm = bmesh.new()
    try:
        bm.from_mesh(obj.data)
        edges = [e for e in bm.edges if tuple(sorted(v.index for v in e.verts)) in pairs]
        if len(edges) != len(pairs):
            raise FapmuscleError(f"the lip line of '{obj.name}' names {len(pairs) - len(edges)} "
                                 "edges the mesh does not have")
        bmesh.ops.split_edges(bm, edges=edges)
        added = len(bm.verts) - n_before
        if added != len(info["copies"]):
            raise FapmuscleError(f"cutting the mouth of '{obj.name}' would add {added} vertices, "
                                 f"expected {len(info['copies'])}: the mesh was left as it was")
        bm.to_mesh(obj.data)  # existing vertices keep their indices; the copies come last
    finally:
        bm.free()
    obj.data.update()
    return added
