"""Lip feature points: inner lip (2.2-2.9) and outer lip (8.1-8.8) in the normalised frame.

An open mouth is a boundary loop: corners are its lateral extremes, inner mid points its
midline crossings. Joined lips (no slit) are traced as the deepest crease of the front depth
map, outwards from the midline until the crease fades (the corners)."""

import numpy as np

from .openings import split_chains
from .view import smooth1d


def _nearest_x(Q, chain, x):
    P = Q[chain]
    return chain[int(np.argmin(np.abs(P[:, 0] - x)))]


def from_loop(view, loop):
    """Points (name -> (frame point, vertex, confidence)) and the lip line from a mouth loop.

    A plain slit's loop is the two lip margins between the corners. A mouth with a cavity
    may have only one lip margin on the loop, the other chain being a free edge inside the
    mouth (behind and beyond that lip); the other lip's margin is then found in the front
    depth map, across the slit's gap."""
    Q = view.Q
    P = Q[loop]
    i, j = int(np.argmax(P[:, 0])), int(np.argmin(P[:, 0]))
    a, b = split_chains(Q, loop, i, j)
    cl, cr = loop[i], loop[j]
    pts = {"2.4": (Q[cl], cl, 0.9), "2.5": (Q[cr], cr, 0.9)}
    inner = lambda c: Q[c[1:-1]] if len(c) > 2 else Q[c]
    dy = inner(a)[:, 1].mean() - inner(b)[:, 1].mean()
    dz = _side_height(view, a) - _side_height(view, b)
    halves = (0.0, 0.5 * Q[cl, 0], 0.5 * Q[cr, 0])
    names = {+1: ("2.2", "2.6", "2.7"), -1: ("2.3", "2.8", "2.9")}
    if abs(dy) > abs(dz):  # one lip margin and a free edge behind it
        front, back = (b, a) if dy > 0 else (a, b)
        lip = 1 if inner(front)[:, 2].mean() < inner(back)[:, 2].mean() else -1
        for name, x in zip(names[lip], halves):
            v = _nearest_x(Q, front, x)
            pts[name] = (Q[v], v, 0.85)
        for name, x in zip(names[-lip], halves):
            m = pts[names[lip][halves.index(x)]][0]
            q, v = across_gap(view, m, -lip)
            pts[name] = (q, v, 0.75 if v >= 0 else 0.3)
        chain = front
    else:
        up, lo = (a, b) if dz >= 0 else (b, a)
        for lip, chain_ in ((1, up), (-1, lo)):
            for name, x in zip(names[lip], halves):
                v = _nearest_x(Q, chain_, x)
                pts[name] = (Q[v], v, 0.85)
        chain = up
    return pts, np.array([Q[v] for v in chain])


def _side_height(view, chain):
    """Mean height of the polygons on a loop chain's inner vertices: tells the upper lip's
    margin from the lower's even where the two coincide (a freshly cut mouth)."""
    inner = set(chain[1:-1] if len(chain) > 2 else chain)
    zs = [view.Q[p, 2].mean() for p in view.surf.polys if inner.intersection(p)]
    return float(np.mean(zs)) if zs else float(view.Q[chain, 2].mean())


def across_gap(view, margin, direction, reach=0.1):
    """The other lip's margin facing `margin` across the open slit: going from the margin's
    height in `direction` (+1 up, -1 down) along its column, the first front surface back at
    about the lip's depth after the gap (deeper or empty cells)."""
    x, y0, z0 = margin
    zs, ys = view.D.column(x)
    order = np.argsort(direction * zs)
    zs, ys = zs[order], ys[order]
    m = (direction * (zs - z0) > 0) & (direction * (zs - z0) < reach)
    zs, ys = zs[m], ys[m]
    deep = ~np.isfinite(ys) | (ys > y0 + 0.015)
    seen_gap = False
    for z, y, d in zip(zs, ys, deep):
        if d:
            seen_gap = True
        elif seen_gap:
            q, v = view.surface(x, z)
            return q, v
    q, v = view.surface(x, z0 + direction * 0.005)  # no gap in reach: lips touch here
    return q, v


def trace_crease(view, z0, step=None, max_x=0.4):
    """Follow the lip crease from (0, z0) outwards on both sides.

    Returns {+1: [(x, z, strength)...], -1: [...]}; each list ends where the crease's depth
    behind the lips on both sides falls under a quarter of its depth at the midline."""
    D = view.D
    step = step or D.cell
    out = {}
    for side in (1, -1):
        trail = []
        z = z0
        ref = None
        x = 0.0
        while abs(x) <= max_x:
            zs, ys = view.column(x, z - 0.07, z + 0.07, half=0)
            if len(zs) < 8:
                break
            ys = smooth1d(ys, 1.0)
            near = np.flatnonzero(np.abs(zs - z) <= 0.012)
            if not len(near):
                break
            k = near[np.argmax(ys[near])]
            zc, yc = zs[k], ys[k]
            up = ys[(zs > zc + 0.004)]
            dn = ys[(zs < zc - 0.004)]
            if not len(up) or not len(dn):
                break
            strength = yc - max(up.min(), dn.min())
            if ref is None:
                ref = max(strength, 1e-6)
            if strength < 0.25 * ref:
                break
            trail.append((x, zc, strength))
            z = zc
            x += side * step
        out[side] = trail
    return out


def from_crease(view, z_line):
    """Inner lip points and the lip line (frame points) for joined lips."""
    tr = trace_crease(view, z_line)
    pts = {}
    line = {}
    for side, name in ((1, "2.4"), (-1, "2.5")):
        trail = tr[side]
        if len(trail) < 3:
            x, z = side * 0.14, z_line  # no crease to follow: a typical mouth half-width
            conf = 0.2
        else:
            x, z, _ = trail[-1]
            conf = 0.5
        q, v = view.surface(x, z)
        pts[name] = (q, v, conf)
        line[side] = trail
    # inner mid points: the crease itself (upper and lower lip meet there)
    for name, x_of, lip in (("2.2", 0.0, +1), ("2.3", 0.0, -1),
                            ("2.6", 0.5 * pts["2.4"][0][0], +1), ("2.7", 0.5 * pts["2.5"][0][0], +1),
                            ("2.8", 0.5 * pts["2.4"][0][0], -1), ("2.9", 0.5 * pts["2.5"][0][0], -1)):
        side = 1 if x_of >= 0 else -1
        trail = line[side] or [(0.0, z_line, 0.0)]
        xs = np.array([t[0] for t in trail])
        zz = np.array([t[1] for t in trail])
        z = float(zz[np.argmin(np.abs(xs - x_of))])
        q, v = view.surface(x_of, z)
        v = _lip_side_vertex(view, q, v, lip)
        pts[name] = (view.Q[v] if v >= 0 else q, v, 0.45)
    left = [(x, z) for x, z, _ in line[1]]
    right = [(x, z) for x, z, _ in line[-1]][1:]
    poly = right[::-1] + left
    line_pts = np.array([view.surface(x, z)[0] for x, z in poly]) if poly else np.zeros((0, 3))
    return pts, line_pts


def _lip_side_vertex(view, q, v, lip):
    """Of the vertices close to q, the nearest one on the upper (lip=+1) or lower (-1) side of
    the crease, so 2.2 and 2.3 land on different lips where the mesh allows it."""
    Q = view.Q
    r = 0.05
    d = np.linalg.norm(Q - q, axis=1)
    cand = np.flatnonzero(view.front & (d < r) & (lip * (Q[:, 2] - q[2]) >= -1e-9))
    if not len(cand):
        return v
    # prefer the vertex nearest in x (stay on this column), then nearest to the crease
    score = np.abs(Q[cand, 0] - q[0]) * 3.0 + np.abs(Q[cand, 2] - q[2])
    return int(cand[np.argmin(score)])


def _off_opening(view, q, v, opening):
    """The vertex for an outer lip point: the nearest one to q that is not on the mouth
    opening (the outer contour is never the slit's edge; on a coarse mesh the nearest vertex
    to a border a third of an edge above the slit can be the slit's own)."""
    if v < 0 or v not in opening:
        return v
    cand = np.flatnonzero(view.front)
    cand = cand[~np.isin(cand, list(opening))]
    if not len(cand):
        return v
    return int(cand[np.argmin(np.linalg.norm(view.Q[cand] - q, axis=1))])


def outer_lips(view, inner, prof, opening=()):
    """Outer lip points 8.1-8.8 from the inner corners and the midline profile; opening: the
    mouth loop's vertices, which the outer contour's points stay off."""
    pts = {}
    opening = set(int(v) for v in opening)
    for name, key in (("8.1", "upper_lip"), ("8.2", "lower_lip")):
        if key in prof:
            z, _, c = prof[key]
            q, v = view.surface(0.0, z)
            v = _off_opening(view, q, v, opening)
            pts[name] = (q, v, c)
    for name, src, side in (("8.3", "2.4", 1), ("8.4", "2.5", -1)):
        q0 = inner[src][0]
        # the outer corner sits on or just outside the inner one on the skin
        q, v = view.surface(q0[0] + side * 0.015, q0[2])
        pts[name] = (q, v, inner[src][2] * 0.9)
    if "8.1" in pts and "8.2" in pts:
        # level with the mid points as reported (their vertices), so a coarse mesh keeps
        # the contour on one row of vertices
        z81, z82 = (view.Q[pts[k][1], 2] if pts[k][1] >= 0 else pts[k][0][2] for k in ("8.1", "8.2"))
        # the outer contour half way to the corners: level with its mid points
        for name, corner, z in (("8.5", "2.4", z81), ("8.6", "2.5", z81),
                                ("8.7", "2.4", z82), ("8.8", "2.5", z82)):
            x = 0.5 * inner[corner][0][0]
            q, v = view.surface(x, z)
            pts[name] = (q, _off_opening(view, q, v, opening), 0.45)
    return pts
