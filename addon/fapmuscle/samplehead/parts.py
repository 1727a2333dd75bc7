"""The separate parts: eyeballs (iris and pupil as latitude rings about the gaze), the upper and
lower teeth rows (a band swept along the dental arch) and the tongue."""

import numpy as np

SCLERA, IRIS, PUPIL = 0, 1, 2
LABEL_NAMES = ["sclera", "iris", "pupil"]


def orient_outward(verts, polys):
    """Reverse every polygon of a closed part whose signed volume comes out negative."""
    vol = 0.0
    sizes = {len(p) for p in polys}
    for k in sizes:
        a = np.array([p for p in polys if len(p) == k], np.int64)
        for j in range(1, k - 1):
            vol += np.einsum("ij,ij->", verts[a[:, 0]], np.cross(verts[a[:, j]], verts[a[:, j + 1]]))
    return polys if vol > 0 else [list(reversed(p)) for p in polys]


def pole_sphere(thetas, n_lon):
    """Unit sphere with poles on -Y (front, theta 0) and +Y: rings at the given latitudes
    (strictly between 0 and pi). Returns (verts, polys, theta per vertex)."""
    phi = np.arange(n_lon) * (2 * np.pi / n_lon)
    th = np.asarray(thetas, float)
    ring = np.stack([np.sin(th)[:, None] * np.cos(phi), -np.cos(th)[:, None] * np.ones_like(phi),
                     np.sin(th)[:, None] * np.sin(phi)], axis=-1).reshape(-1, 3)
    verts = np.vstack([[0, -1, 0], ring, [0, 1, 0]])
    theta = np.concatenate([[0.0], np.repeat(th, n_lon), [np.pi]])
    n_r = len(th)
    ids = 1 + np.arange(n_r * n_lon).reshape(n_r, n_lon)
    polys = [[0, ids[0, (j + 1) % n_lon], ids[0, j]] for j in range(n_lon)]
    a, b = ids[:-1], ids[1:]
    a1, b1 = np.roll(a, -1, axis=1), np.roll(b, -1, axis=1)
    polys += np.stack([a, a1, b1, b], axis=-1).reshape(-1, 4).tolist()
    last = len(verts) - 1
    polys += [[last, ids[-1, j], ids[-1, (j + 1) % n_lon]] for j in range(n_lon)]
    return verts, orient_outward(verts, polys), theta


def eyeball(center, P, n_lon):
    R = P.eye_radius
    tp = np.arcsin(P.pupil_radius / R)
    ti = np.arcsin(P.iris_radius / R)
    n_back = max(6, n_lon // 2 - 3)
    thetas = np.concatenate([np.linspace(0, tp, 3)[1:], np.linspace(tp, ti, 4)[1:],
                             np.linspace(ti, np.pi, n_back + 1)[1:-1]])
    unit, polys, theta = pole_sphere(thetas, n_lon)
    verts = np.asarray(center) + R * unit
    labels = np.where(theta <= tp + 1e-9, PUPIL, np.where(theta <= ti + 1e-9, IRIS, SCLERA))
    info = {"center": [float(c) for c in center], "radius": R, "iris_radius": P.iris_radius,
            "pupil_radius": P.pupil_radius, "gaze": [0.0, -1.0, 0.0], "pupil_vertex": 0,
            "label_names": LABEL_NAMES, "labels": labels.astype(int).tolist()}
    return verts, polys, info


def teeth_row(n_seg, front_y, half_width, depth, z_top, z_bottom, upper):
    """A band of teeth swept along a parabola-like arch; 4 vertices per cross-section
    (outer top, outer bottom, inner bottom, inner top). Segment n_seg // 2 is the midline."""
    tmax = 1.35
    t = np.linspace(-tmax, tmax, n_seg + 1)
    ax = half_width * np.sin(t)
    ay = front_y + depth * (1 - np.cos(t))
    nx, ny = depth * np.sin(t), -half_width * np.cos(t)
    n = np.hypot(nx, ny)
    nx, ny = nx / n, ny / n
    thick = 0.0055 + 0.0045 * (t / tmax) ** 2
    # back teeth show less; a slight scallop marks the front teeth
    shrink = 0.003 * (t / tmax) ** 2
    scallop = 0.0006 * np.abs(np.sin(t * half_width / 0.0085 * np.pi))
    if upper:
        top = z_top - 0.005 * (t / tmax) ** 2  # the arch follows the palate down at the back
        bot = z_bottom + shrink + scallop
    else:
        top = z_top - shrink - scallop
        bot = np.full_like(t, z_bottom)
    ix, iy = ax - nx * thick, ay - ny * thick
    sec = np.stack([np.stack([ax, ay, top], -1), np.stack([ax, ay, bot], -1),
                    np.stack([ix, iy, bot], -1), np.stack([ix, iy, top], -1)], axis=1)
    verts = sec.reshape(-1, 3)
    polys = []
    for s in range(n_seg):
        for k in range(4):
            k1 = (k + 1) % 4
            polys.append([4 * s + k, 4 * s + k1, 4 * (s + 1) + k1, 4 * (s + 1) + k])
    polys.append([0, 3, 2, 1])
    e = 4 * n_seg
    polys.append([e, e + 1, e + 2, e + 3])
    mid = 4 * (n_seg // 2)
    return verts, orient_outward(verts, polys), {"outer_top": mid, "outer_bottom": mid + 1}


def tongue(center, size, n_lon):
    n_lat = max(6, n_lon // 2)
    thetas = np.linspace(0, np.pi, n_lat + 1)[1:-1]
    unit, polys, _ = pole_sphere(thetas, n_lon)
    s = np.array(size, float)
    v = unit * s
    # flatter underneath, a groove along the top, the tip slightly thinner
    v[:, 2] = np.where(v[:, 2] < 0, v[:, 2] * 0.55, v[:, 2] * (1 - 0.35 * np.exp(-(unit[:, 0] / 0.3) ** 2)))
    v[:, 2] *= 0.75 + 0.25 * np.clip(unit[:, 1] + 1, 0, 1)
    verts = np.asarray(center) + v
    tip = 0
    top = int(np.argmax(np.where(np.abs(unit[:, 1]) < 0.35, v[:, 2] - 0.001 * np.abs(unit[:, 0]), -1)))
    left = int(np.argmax(np.where(np.abs(unit[:, 1]) < 0.3, v[:, 0], -1)))
    right = int(np.argmin(np.where(np.abs(unit[:, 1]) < 0.3, v[:, 0], 1)))
    return verts, polys, {"tip": tip, "body": top, "left": left, "right": right}
