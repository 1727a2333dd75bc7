"""Cheeks (5.1-5.4), ears (10.1, 10.2) and the head's rotation centre (7.1)."""

import numpy as np

from .depthmap import DepthMap
from .profile import convexity


def _bump(view, x0, x1, z0, z1, radius=0.08):
    """Most convex front vertex in a window (x0 < x < x1, z0 < z < z1, not far behind the
    nose tip), or None; radius: one or a tuple of radii (convexities summed)."""
    Q = view.Q
    lo, hi = min(x0, x1), max(x0, x1)
    m = view.front & (Q[:, 1] < 0.35) & (Q[:, 0] > lo) & (Q[:, 0] < hi)
    m &= (Q[:, 2] > z0) & (Q[:, 2] < z1)
    idx = np.flatnonzero(m)
    if not len(idx):
        return None
    if len(idx) > 400:
        idx = idx[:: int(np.ceil(len(idx) / 400))]
    s = view.surf
    radii = radius if isinstance(radius, tuple) else (radius,)
    cv = sum(convexity(s.V[idx], s.normals[idx], s.V, s.areas, r * view.w) for r in radii)
    return int(idx[np.argmax(cv)])


# the cheekbone's convexity summed over three radii: one radius's maximum wanders by a grid
# step or two on a coarse mesh, the three scales together hold it on the prominence
BONE_RADII = (0.1, 0.13, 0.16)


def cheeks(view, mouth_corner, eye):
    """mouth_corner: {side: inner lip corner (2.4, 2.5)}. 5.1/5.2 cheeks: beside the mouth
    corner, a little above it (see below); 5.3/5.4 cheekbones: the most convex
    point below the eye, between its centre and a little beyond its outer corner, measured
    at large radii (0.1-0.16 head widths) so the zygoma's broad prominence wins
    over the small lid folds."""
    pts = {}
    for side, (cheek, bone) in ((1, ("5.1", "5.3")), (-1, ("5.2", "5.4"))):
        mc = mouth_corner[side]
        # the cheek beside the mouth has no landmark of its own (its convexity maximum drifts
        # with the face's fullness): an eighth of the head width lateral to the (inner) lip
        # corner, a little above it (Candide-3 puts it level, MPEG-4 drawings slightly above)
        q, v = view.surface(mc[0] + side * 0.125, mc[2] + 0.04)
        pts[cheek] = (q, v, 0.3)
        _, centre, outer, _ = eye[side]
        # the zygoma's top lies 0.1-0.25 head widths under the outer eye corner (Candide-3:
        # 0.23, the sample head: 0.1); above it are the lid folds, below it the cheek's own
        # fullness, which can be more convex on a full face
        v = _bump(view, centre[0], outer[0] + side * 0.12, outer[2] - 0.26, outer[2] - 0.08,
                  radius=BONE_RADII)
        if v is None:
            q, v = view.surface(0.5 * (centre[0] + outer[0]), 0.4 * centre[2])
            pts[bone] = (q, v, 0.2)
        else:
            pts[bone] = (view.Q[v].copy(), v, 0.4)
    return pts


def _blur(a, sigma):
    """Gaussian blur of a 2-D map with holes (inf), holes left out of the average."""
    fin = np.isfinite(a)
    v, m = np.where(fin, a, 0.0), fin.astype(np.float64)
    r = int(np.ceil(3 * sigma))
    k = np.exp(-0.5 * (np.arange(-r, r + 1) / sigma) ** 2)
    for axis in (0, 1):
        v = np.apply_along_axis(np.convolve, axis, v, k, "same")
        m = np.apply_along_axis(np.convolve, axis, m, k, "same")
    return np.where(m > 1e-6, v / np.maximum(m, 1e-12), np.inf)


def ears(view, eye_outer=None):
    """10.1/10.2 (top of the ear): seen from the side, an ear is the one big flap sticking out
    of the head behind the face; its top is the highest point of that flap. A face mask has
    no such flap, and gets no ear points. eye_outer {side: outer eye corner} keeps the search
    well behind the eye: the ear starts ~0.4 head widths behind the lateral canthus, so a
    wide cheekbone or temple (which can stick out of a narrow skull as much) is not taken."""
    Q = view.Q
    pts = {}
    for side, name in ((1, "10.1"), (-1, "10.2")):
        y0 = 0.15 if eye_outer is None else max(0.15, float(eye_outer[side][1]) + 0.2)
        # look at the head from this side: horizontal = y, vertical = z, depth = -side * x
        S = np.column_stack([Q[:, 1], -side * Q[:, 0], Q[:, 2]])
        facing = (view.surf.normals @ view.R.T)[view.tris].sum(axis=1)[:, 0] * side > 0
        D = DepthMap(S, view.tris[facing], cell=0.006, x_range=(y0, 1.2), z_range=(-0.5, 0.6))
        smooth = _blur(D.depth, 0.08 / D.cell)
        seen = np.isfinite(D.depth) & np.isfinite(smooth)
        hp = np.full(D.depth.shape, -np.inf)
        hp[seen] = smooth[seen] - D.depth[seen]  # > 0 where something sticks out
        j, i = np.unravel_index(int(np.argmax(hp)), hp.shape)
        if not np.isfinite(hp[j, i]) or hp[j, i] < 0.03:
            continue
        flap = _component(hp > 0.3 * hp[j, i], j, i)
        # the top above the flap's middle column (the top row alone can be a stray corner
        # of the rim on a coarse mesh)
        jj, ii = np.nonzero(flap)
        col = int(round(ii.mean()))
        top = jj[np.abs(ii - col) <= 1].max()
        y = D.x0 + col * D.cell
        z = D.z0 + top * D.cell
        v = D.vertex_at(y, z)
        if v < 0:
            continue
        pts[name] = (Q[v].copy(), int(v), 0.5)
    return pts


def _component(mask, j, i):
    """The 4-connected region of mask containing (j, i)."""
    out = np.zeros_like(mask)
    stack = [(j, i)]
    while stack:
        a, b = stack.pop()
        if a < 0 or b < 0 or a >= mask.shape[0] or b >= mask.shape[1] or out[a, b] or not mask[a, b]:
            continue
        out[a, b] = True
        stack.extend(((a + 1, b), (a - 1, b), (a, b + 1), (a, b - 1)))
    return out


def head_centre(view, pupil_z, ears_pts):
    """7.1, off the surface, on the midline: a third of a head width below the pupils (the top
    of the spine, behind the jaw), as deep as the ears or, for a mask, 0.65 widths behind the
    nose tip."""
    y = 0.65
    conf = 0.2
    if "10.1" in ears_pts and "10.2" in ears_pts:
        y = 0.5 * (ears_pts["10.1"][0][1] + ears_pts["10.2"][0][1]) + 0.02
        conf = 0.4
    return np.array([0.0, y, pupil_z - 0.33]), -1, conf
