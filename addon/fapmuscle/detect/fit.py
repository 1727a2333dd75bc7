"""Feature points by fitting: the template (the sample head, which knows every point) is
registered onto the target's skin in the native core, and the points are read off the fitted
template. numpy only; the heavy work is _core.NonrigidFit.

Order: head region (a full body keeps its head) -> face frame and nose tip (frame.py) -> a few
starting scales, each aligned by a similarity ICP, the best kept -> non-rigid fit with the nose
tip and the user's fixed points as landmarks -> points snapped to the target's surface."""

import numpy as np

from ..errors import FapmuscleError
from . import mesh, openings, sockets
from .frame import Surface, frame_of
from .template import template

# Starting scales tried around the estimate from the widths (shoulders widen a bust, a face
# mask lacks the ears).
_SCALE_TRIES = (0.55, 0.7, 0.85, 1.0, 1.2, 1.45)
# Landmark weights: the nose tip and other cues ease off over the fit; a user's point holds.
NOSE_WEIGHT = 20.0
FIXED_WEIGHT = 20.0
CUE_WEIGHT = 10.0
# A point snaps to the nearest target vertex facing its way within this fraction of the head's
# size (so an upper-lip point stays on the upper lip where the lips touch).
_SNAP_RADIUS = 0.03
_SNAP_COS = 0.3
# The fit's target is split until its edges are at most this many template spacings, with at
# most this many splits (each quadruples the triangles).
_DENSE_RATIO = 2.0
_DENSE_MAX_SPLITS = 4
# A body is cut into slices to find its head (at most _HEAD_SHARE of its height): a slice this much narrower than the head is the
# neck; below it, one this much wider than the head is the shoulders.
_SLICES = 200
_NECK_DROP = 0.6
_SLICE_MIN_POINTS = 3  # fewer say nothing of the width
_HEAD_SHARE = 0.4
_NECK_RATIO = 0.75
_SHOULDER_RATIO = 1.3


def head_region(V, polygons):
    """Vertex mask of the head. A body keeps what is above its shoulders, found in slices from
    the top of its longest axis: the head's widest, then a narrower neck, then the first slice
    much wider than the head, with the head a small part of the height. Heads, busts and face
    masks keep everything (the template's face ignores a bust's shoulders)."""
    up = int(np.argmax(np.ptp(V, axis=0)))
    z = V[:, up]
    # Triangle corners and centroids: a coarse mesh's rows of vertices leave slices between
    # them nearly empty, which would read as a neck.
    tris, _ = mesh.triangulate(polygons)
    S = np.vstack([V, V[tris].mean(axis=1), 0.5 * (V[tris[:, 0]] + V[tris[:, 1]])])
    edges = np.linspace(z.max(), z.min(), _SLICES + 1)
    slice_of = np.clip(((z.max() - S[:, up]) / (z.max() - z.min()) * _SLICES).astype(int), 0,
                       _SLICES - 1)
    other = [a for a in range(3) if a != up]
    width = np.full(_SLICES, np.nan)
    for k in range(_SLICES):
        band = S[slice_of == k]
        if len(band) >= _SLICE_MIN_POINTS:
            width[k] = max(np.ptp(band[:, other[0]]), np.ptp(band[:, other[1]]))
    head, neck = 0.0, False
    for k in range(_SLICES):
        if np.isnan(width[k]):
            continue
        if not neck:
            head = max(head, width[k])
            # a neck lies below a head about as tall as wide (not a face mask's ragged top)
            neck = width[k] < _NECK_RATIO * head and z.max() - edges[k] > _NECK_DROP * head
        elif width[k] > _SHOULDER_RATIO * head:
            if z.max() - edges[k] < _HEAD_SHARE * (z.max() - z.min()):
                return z > edges[k]
            break
    return np.ones(len(V), dtype=bool)


def _sub_mesh(V, polys, keep):
    idx = np.flatnonzero(keep)
    remap = np.full(len(V), -1, dtype=np.int64)
    remap[idx] = np.arange(len(idx))
    sub = [[int(remap[v]) for v in p] for p in polys if keep[p].all()]
    return V[idx], sub, idx


def _to_target(T, R, scale, tip_t, tip):
    """Template (Blender face axes) -> target coordinates: a scaled rotation about the nose tip."""
    return (scale * (T - tip_t)) @ R + tip


class FitResult:
    def __init__(self, X, report, idx, scale):
        self.X, self.report, self.idx, self.scale = X, report, idx, scale


class Head:
    """The target prepared once for the fits and the rules: the head's skin (the largest part,
    a body cropped to its head, without the lining of the eyeballs' sockets) as a Surface, its
    face frame and nose tip, and `idx`, its vertices' indices in the input. eyeballs:
    [(centre, radius)] (sockets.eyeballs)."""

    def __init__(self, vertices, polygons, forward=None, eyeballs=()):
        V = np.asarray(vertices, dtype=np.float64)
        used = np.zeros(len(V), dtype=bool)
        for p in polygons:
            used[p] = True
        keep = head_region(V, polygons) & used & mesh.largest_part(len(V), polygons)
        inside = [p for p in polygons if keep[p].all()]
        lining = sockets.lining(V, inside, eyeballs)
        if lining.any():  # the sockets' backs come off with the lining: keep the face's part
            inside = [p for p in inside if not lining[p].any()]
            keep &= ~lining & mesh.largest_part(len(V), inside)
        Vh, Ph, self.idx = _sub_mesh(V, polygons, keep)
        if len(Ph) == 0:
            raise FapmuscleError("the mesh has no polygons in its head region")
        self.surf = Surface(Vh, Ph)
        self.frame, tip = frame_of(self.surf, forward)
        if tip is None:
            from .points import _nose_tip_in

            tip = _nose_tip_in(self.surf, self.frame["R"])
        self.tip = np.asarray(tip, dtype=np.float64)
        self.R = np.asarray(self.frame["R"], dtype=np.float64)
        self.fit, self.start_scale = None, None  # set by the first fit_template


def fit_template(head, fixed=None, cues=None, ridges=()):
    """Register the template on the head (a Head). fixed: {fdp: (x, y, z)} the user placed
    (input coordinates), held; cues: {fdp: (x, y, z)} points found otherwise, easing off like
    the nose; ridges: [(template vertex, (x, y, z))] features the rules found on both (the brow
    ridge), easing off the same way. Returns a FitResult."""
    from ..core import _core

    tpl = template()
    R, tip, surf = head.R, head.tip, head.surf
    tip_t = tpl.vertices[tpl.vertex("9.3")]
    estimate = float(head.frame["scale"]) / float(np.ptp(tpl.vertices[:, 0]))
    landmarks = [(tpl.vertex("9.3"), tuple(map(float, tip)), NOSE_WEIGHT, False)]
    for fdp, co in (cues or {}).items():
        if tpl.vertex(fdp) >= 0 and fdp not in (fixed or {}):
            landmarks.append((tpl.vertex(fdp), tuple(map(float, co)), CUE_WEIGHT, False))
    for v, co in ridges:
        landmarks.append((int(v), tuple(map(float, co)), CUE_WEIGHT, False))
    for fdp, co in (fixed or {}).items():
        if tpl.vertex(fdp) >= 0:
            landmarks.append((tpl.vertex(fdp), tuple(map(float, co)), FIXED_WEIGHT, True))
    if head.fit is None:  # the target's search structures, once for every fit of this head
        spacing = _template_spacing(tpl) * estimate
        Vd, Td = dense_target(surf.V, surf.polys, surf.normals, spacing)
        head.fit = _core.NonrigidFit(_to_target(tpl.vertices, R, estimate, tip_t, tip),
                                     tpl.polygons, Vd, Td.tolist(), _data_mask(tpl, head).tolist())
    best = None
    # a later fit (guided by cues) starts from the scale the first one chose
    for k in _SCALE_TRIES if head.start_scale is None else (head.start_scale,):
        start = _to_target(tpl.vertices, R, k * estimate, tip_t, tip)
        rep = head.fit.align(landmarks, start)
        score = rep["accepted"] * rep["coverage"]  # matched both ways: not too small, nor too big
        if best is None or score > best[0]:
            best = (score, k, start)
    _, k, start = best
    head.start_scale = k
    rep = head.fit.solve(landmarks, start)
    X = np.asarray(rep.pop("vertices"))
    return FitResult(X, rep, head.idx, k * estimate * rep["similarity_scale"])


def _data_mask(tpl, head):
    """The template's vertices that look for a match: its openings' rims only where the head has
    that opening (a rim finds only rims, so a mouth's rim on a head whose lips touch would be
    drawn to the eyes' rims)."""
    Q = (head.surf.V - head.tip) @ head.R.T / float(head.frame["scale"])
    found = openings.classify(Q, head.surf.loops)
    mask = tpl.data_mask.copy()
    if found["mouth"] is None:
        mask[tpl.rims["mouth"]] = False
    if found["eye_l"] is None:
        mask[tpl.rims["eyes"]] = False
    return mask


def _template_spacing(tpl):
    e = np.asarray([(p[0], p[1]) for p in tpl.polygons])
    return float(np.median(np.linalg.norm(tpl.vertices[e[:, 0]] - tpl.vertices[e[:, 1]], axis=1)))


def dense_target(V, polys, normals, spacing):
    """The target as outward-wound triangles (normals: the outward vertex normals) no coarser
    than _DENSE_RATIO times the template's spacing: a
    coarse face (Candide-3's 113 vertices) would leave most template vertices without a near
    target vertex to match."""
    tris, _ = mesh.triangulate(polys)
    wound = mesh.vertex_normals(V, tris)
    if np.sum(wound * normals) < 0:  # the core reads normals from the winding: make it outward
        tris = tris[:, ::-1]
    for _ in range(_DENSE_MAX_SPLITS):
        e = np.linalg.norm(V[tris[:, 0]] - V[tris[:, 1]], axis=1)
        if np.median(e) <= _DENSE_RATIO * spacing:
            break
        V, tris = mesh.subdivide(V, tris)
    return V, tris


def snap(points_xyz, normals, Vt, Nt, size):
    """Each fitted point onto the nearest target vertex facing its way within _SNAP_RADIUS of
    the size, else the nearest one (sub-mesh indices)."""
    from ..core import _core

    nearest, _ = _core.nearest_vertices(Vt, points_xyz)
    out = []
    for q, n, k0 in zip(points_xyz, normals, nearest):
        d = np.linalg.norm(Vt - q, axis=1)
        cand = np.flatnonzero((d < _SNAP_RADIUS * size) & (Nt @ n > _SNAP_COS))
        out.append(int(cand[np.argmin(d[cand])]) if len(cand) else int(k0))
    return np.asarray(out, dtype=np.int64)
