"""check_mesh: what is wrong with a face mesh for rigging, in plain words (numpy only)."""

import numpy as np

from ..errors import FapmuscleError
from . import mesh, openings
from .frame import Surface, frame_of


def _problem(code, message, elements):
    return {"code": code, "message": message, "elements": elements}


def _edges_with(polys, counts_wanted):
    e, counts = mesh.undirected_edges(polys)
    return e[counts_wanted(counts)]


def check_mesh(vertices, polygons, skin=None):
    """List of problems {"code", "message", "elements"}, one per code; empty when the mesh is fine.
    skin: the vertex indices of the skin when the loose parts are known (eyeballs, teeth, ...):
    then loose parts are no problem and the openings are looked for on the skin alone.

    codes and their elements: "loose_parts" (vertices of every part but the largest),
    "unused_vertices" (vertices), "non_manifold_edges" and "zero_length_edges" ([a, b] vertex
    pairs), "degenerate_polygons" (polygon indices), "inconsistent_winding" (polygon indices
    flipped against their neighbours), "holes" (one vertex loop per hole that is not mouth,
    eyes or the outer rim), "no_mouth_opening" ([]: the lips are joined), "orientation" ([]:
    the face does not look along -Y), "no_face" ([]: orientation could not be found)."""
    V, polys = mesh.as_arrays(vertices, polygons)
    out = []
    if not polys:
        return [_problem("no_polygons", "the mesh has no polygons", [])]
    scale = float(np.ptp(V, axis=0).max()) or 1.0
    labels, count = mesh.components(len(V), polys)
    if count > 1 and skin is None:
        sizes = np.bincount(labels[labels >= 0])
        order = np.argsort(-sizes)
        listed = ", ".join(str(int(s)) for s in sizes[order][:8]) + (" ..." if count > 8 else "")
        small = np.flatnonzero((labels >= 0) & (labels != order[0]))
        out.append(_problem("loose_parts", f"the mesh has {count} loose parts ({listed} vertices); "
                            "separate eyeballs, teeth and tongue into their own objects",
                            small.tolist()))
    unused = np.flatnonzero(labels < 0)
    if len(unused):
        out.append(_problem("unused_vertices", f"{len(unused)} vertices belong to no polygon "
                            f"(first: {int(unused[0])}); delete loose vertices", unused.tolist()))
    nm = _edges_with(polys, lambda c: c > 2)
    if len(nm):
        out.append(_problem("non_manifold_edges", f"{len(nm)} edges are shared by more than two "
                            f"polygons (first: vertices {nm[0][0]}-{nm[0][1]})", nm.tolist()))
    e, _ = mesh.undirected_edges(polys)
    zl = e[np.linalg.norm(V[e[:, 0]] - V[e[:, 1]], axis=1) <= 1e-9 * scale]
    if len(zl):
        out.append(_problem("zero_length_edges", f"{len(zl)} edges have zero length (first: "
                            f"vertices {zl[0][0]}-{zl[0][1]}); merge by distance", zl.tolist()))
    area = mesh.polygon_areas(V, polys)
    degen = [i for i, p in enumerate(polys) if len(set(p)) < len(p) or area[i] <= 1e-12 * scale ** 2]
    if degen:
        out.append(_problem("degenerate_polygons", f"{len(degen)} polygons have no area or repeat "
                            f"a vertex (first: polygon {degen[0]})", degen))
    flipped = _flipped(polys, len(V))
    if flipped:
        out.append(_problem("inconsistent_winding", f"{len(flipped)} polygons face the other way "
                            f"from their neighbours (first: polygon {flipped[0]}); recalculate "
                            "normals", flipped))
    out.extend(_openings(V, polys) if skin is None else _skin_openings(V, polys, skin))
    return out


def _skin_openings(V, polys, skin):
    """_openings of the skin's own polygons, its vertices numbered as in the whole mesh."""
    skin = np.asarray(skin, dtype=np.int64)
    local = np.full(len(V), -1, dtype=np.int64)
    local[skin] = np.arange(len(skin))
    sub = [local[p].tolist() for p in map(np.asarray, polys) if (local[p] >= 0).all()]
    return _openings(V[skin], sub, skin)


def _flipped(polys, n):
    """Polygons whose winding orient_polygons would reverse (the smaller set per component)."""
    ch = mesh.winding_flips(polys)
    if not ch.any():
        return []
    labels, count = mesh.components(n, polys)
    poly_label = labels[np.fromiter((p[0] for p in polys), np.int64, len(polys))]
    flipped = np.bincount(poly_label, weights=ch, minlength=count)
    total = np.bincount(poly_label, minlength=count)
    minority = flipped <= total - flipped  # per component: are the flipped ones the fewer?
    return np.flatnonzero(ch == minority[poly_label]).tolist()


def _openings(V, polys, numbering=None):
    """Orientation, mouth and stray holes: needs the face frame. numbering: the mesh's number of
    each vertex of V, for the messages and elements."""
    num = np.arange(len(V)) if numbering is None else numbering
    try:
        surf = Surface(V, polys)
        frame, tip = frame_of(surf)
    except FapmuscleError as exc:
        return [_problem("no_face", f"could not find the face's orientation: {exc}", [])]
    out = []
    if frame["forward"] != "-Y":
        out.append(_problem("orientation", f"the face looks along {frame['forward']}, not -Y: set "
                            f"the orientation option to {frame['forward']} or rotate the mesh "
                            "(confidence %.2f)" % frame["confidence"], []))
    Q = (surf.V - tip) @ frame["R"].T / frame["scale"]
    ops = openings.classify(Q, surf.loops)
    if ops["mouth"] is None:
        out.append(_problem("no_mouth_opening", "the lips are joined (no mouth opening): the lips "
                            "cannot part; use the cut mouth step", []))
    loops = sorted(ops["other"], key=len, reverse=True)
    if loops:
        sizes = ", ".join(str(len(lp)) for lp in loops[:6]) + (" ..." if len(loops) > 6 else "")
        many = len(loops) > 1
        out.append(_problem("holes", f"{len(loops)} opening{'s' * many} of the skin ({sizes} "
                            f"edges; the largest near vertex {int(num[loops[0][0]])}) "
                            f"{'are' if many else 'is'} not the mouth, an eye or the outer rim: "
                            "the rig leaves their edges free", num[np.concatenate(loops)].tolist()))
    return out
