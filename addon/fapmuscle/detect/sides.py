"""Cheeks (5.1-5.4), ears (10.1, 10.2) and the head's rotation centre (7.1)."""

import numpy as np

from .profile import convexity


def _bump(view, x0, x1, z0, z1, radius=0.08):
    """Most convex front vertex in a window (x0 < x < x1, z0 < z < z1, not far behind the
    nose tip), or None."""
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
    cv = convexity(s.V[idx], s.normals[idx], s.V, s.areas, radius * view.w)
    return int(idx[np.argmax(cv)])


def cheeks(view, mouth_corner, eye):
    """5.1/5.2 cheeks: the most convex point of the cheek beside the mouth corner, at about
    its height (as Candide-3 places them for MPEG-4); 5.3/5.4 cheekbones: the most convex
    point below the eye, between its centre and a little beyond its outer corner."""
    pts = {}
    for side, (cheek, bone) in ((1, ("5.1", "5.3")), (-1, ("5.2", "5.4"))):
        mc = mouth_corner[side]
        v = _bump(view, mc[0] + side * 0.06, mc[0] + side * 0.22, mc[2] - 0.03, mc[2] + 0.08)
        if v is None:
            q, v = view.surface(mc[0] + side * 0.12, mc[2])
            pts[cheek] = (q, v, 0.2)
        else:
            pts[cheek] = (view.Q[v].copy(), v, 0.4)
        _, centre, outer, _ = eye[side]
        v = _bump(view, centre[0], outer[0] + side * 0.12, -0.05, 0.6 * centre[2])
        if v is None:
            q, v = view.surface(0.5 * (centre[0] + outer[0]), 0.4 * centre[2])
            pts[bone] = (q, v, 0.2)
        else:
            pts[bone] = (view.Q[v].copy(), v, 0.4)
    return pts


def ears(view, outer_loop):
    """10.1/10.2 (upper ear): the top of a lateral protrusion behind the face that is not the
    mesh's rim; nothing for a face mask."""
    Q = view.Q
    rim = np.zeros(len(Q), dtype=bool)
    if outer_loop is not None:
        rim[outer_loop] = True
    pts = {}
    for side, name in ((1, "10.1"), (-1, "10.2")):
        band = view.surf.used & (Q[:, 2] > -0.35) & (Q[:, 2] < 0.45) & (Q[:, 1] > 0.3)
        idx = np.flatnonzero(band & (side * Q[:, 0] > 0))
        if not len(idx):
            continue
        k = idx[np.argmax(side * Q[idx, 0])]
        if rim[k]:
            continue
        # the ear: everything within 0.06 of the outermost extent near k
        near = idx[(side * Q[idx, 0] > side * Q[k, 0] - 0.06)
                   & (np.linalg.norm(Q[idx] - Q[k], axis=1) < 0.25)]
        # an ear sticks out of the skull: the head is much narrower just above and below it
        above = idx[(Q[idx, 2] > Q[near, 2].max() + 0.05) & (Q[idx, 2] < Q[near, 2].max() + 0.12)]
        if len(above) and np.max(side * Q[above, 0]) > side * Q[k, 0] - 0.03:
            continue
        top = int(near[np.argmax(Q[near, 2])])
        pts[name] = (Q[top].copy(), top, 0.5)
    return pts


def head_centre(view, pupil_z, ears_pts):
    """7.1, off the surface, on the midline: a third of a head width below the pupils (the top
    of the spine, behind the jaw), as deep as the ears or, for a mask, 0.65 widths behind the
    nose tip."""
    y = 0.65
    conf = 0.2
    if "10.1" in ears_pts and "10.2" in ears_pts:
        y = 0.5 * (ears_pts["10.1"][0][1] + ears_pts["10.2"][0][1]) + 0.05
        conf = 0.4
    return np.array([0.0, y, pupil_z - 0.33]), -1, conf
