"""Feature points by fitting: the template (the sample head, which knows every point) is
registered onto the target's skin in the native core, and the points are read off the fitted
template. numpy only; the heavy work is _core.NonrigidFit.

Order: head region (a full body keeps its head) -> face frame and nose tip (frame.py) -> a few
starting scales, each aligned by a similarity ICP, the best kept -> non-rigid fit with the nose
tip and the user's fixed points as landmarks -> points snapped to the target's surface."""

import numpy as np

from ..errors import FapmuscleError
from . import mesh
from .frame import Surface, frame_of
from .template import template

# Starting scales tried around the estimate from the widths (shoulders widen a bust, a face
# mask lacks the ears).
_SCALE_TRIES = (0.55, 0.7, 0.85, 1.0, 1.2, 1.45)
# Landmark weights: the nose tip cue eases off over the fit; a user's point holds.
NOSE_WEIGHT = 20.0
FIXED_WEIGHT = 200.0
# A point snaps to the nearest target vertex facing its way within this fraction of the head's
# size (so an upper-lip point stays on the upper lip where the lips touch).
_SNAP_RADIUS = 0.03
_SNAP_COS = 0.3
# A mesh this many times taller than deep is a body; it is cut into slices to find its head: a slice this much narrower than the head is the
# neck; below it, one this much wider than the head is the shoulders.
_SLICES = 200
_BODY_RATIO = 2.5
_NECK_RATIO = 0.75
_SHOULDER_RATIO = 1.3


def head_region(V):
    """Vertex mask of the head. A standing body (its height several times its depth)
    keeps what is above its shoulders, found in slices from the top of that axis: the head's
    widest, then a narrower neck, then the first slice much wider than the head. Heads and busts
    keep everything (the template's face ignores a bust's shoulders)."""
    extent = np.ptp(V, axis=0)
    up = int(np.argmax(extent))
    if extent[up] < _BODY_RATIO * extent.min():
        return np.ones(len(V), dtype=bool)
    z = V[:, up]
    edges = np.linspace(z.max(), z.min(), _SLICES + 1)
    other = [a for a in range(3) if a != up]
    head = 0.0
    neck = False
    for k in range(_SLICES):
        band = (z <= edges[k]) & (z > edges[k + 1])
        if band.sum() < 3:
            continue
        w = float(max(np.ptp(V[band, other[0]]), np.ptp(V[band, other[1]])))
        if not neck:
            head = max(head, w)
            neck = w < _NECK_RATIO * head
        elif w > _SHOULDER_RATIO * head:
            return z > edges[k]
    return np.ones(len(V), dtype=bool)


def _largest_part(n, polygons):
    """Mask of the largest connected part: the skin, not lashes, shells or eyeballs beside it."""
    labels, count = mesh.components(n, polygons)
    if count <= 1:
        return labels >= 0
    return labels == int(np.argmax(np.bincount(labels[labels >= 0])))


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


def fit_template(vertices, polygons, forward=None, fixed=None):
    """Register the template on the target. fixed: {fdp: (x, y, z)} the user placed (input
    coordinates). Returns (FitResult, target sub-mesh (V, polys, idx), frame)."""
    from ..core import _core

    V = np.asarray(vertices, dtype=np.float64)
    keep = head_region(V)
    used = np.zeros(len(V), dtype=bool)
    for p in polygons:
        used[p] = True
    Vh, Ph, idx = _sub_mesh(V, polygons, keep & used & _largest_part(len(V), polygons))
    if len(Ph) == 0:
        raise FapmuscleError("the mesh has no polygons in its head region")
    surf = Surface(Vh, Ph)
    frame, tip = frame_of(surf, forward)
    if tip is None:
        from .points import _nose_tip_in

        tip = _nose_tip_in(surf, frame["R"])
    tpl = template()
    R = np.asarray(frame["R"], dtype=np.float64)
    tip_t = tpl.vertices[tpl.vertex("9.3")]
    estimate = float(frame["scale"]) / float(np.ptp(tpl.vertices[:, 0]))
    landmarks = [(tpl.vertex("9.3"), tuple(map(float, tip)), NOSE_WEIGHT, False)]
    for fdp, co in (fixed or {}).items():
        if tpl.vertex(fdp) >= 0:
            landmarks.append((tpl.vertex(fdp), tuple(map(float, co)), FIXED_WEIGHT, True))
    best = None
    polys_t = tpl.polygons
    for k in _SCALE_TRIES:
        start = _to_target(tpl.vertices, R, k * estimate, tip_t, tip)
        fit = _core.NonrigidFit(start, polys_t, surf.V, surf.polys, tpl.data_mask.tolist())
        rep = fit.align(landmarks)
        score = rep["accepted"]
        if best is None or score > best[0]:
            best = (score, k, fit)
    _, k, fit = best
    rep = fit.solve(landmarks)
    X = np.asarray(rep.pop("vertices"))
    return FitResult(X, rep, idx, k * estimate * rep["similarity_scale"]), (surf.V, surf.polys, idx), frame


def snap(points_xyz, normals, Vt, Nt, size):
    """Each fitted point onto the nearest target vertex facing its way (sub-mesh indices)."""
    out = []
    near, _ = mesh.nearest(Vt, points_xyz)
    for q, n, k0 in zip(points_xyz, normals, near):
        d = np.linalg.norm(Vt - q, axis=1)
        cand = np.flatnonzero((d < _SNAP_RADIUS * size) & (Nt @ n > _SNAP_COS))
        out.append(int(cand[np.argmin(d[cand])]) if len(cand) else int(k0))
    return np.asarray(out, dtype=np.int64)
