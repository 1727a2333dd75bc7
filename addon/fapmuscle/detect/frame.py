"""find_face_frame: the rotation taking a face mesh into Blender's face frame (numpy only).

Blender's face frame: the face looks along -Y, +Z is up, the face's own left is at +X.
Found from the mesh: symmetry plane (PCA + reflection ICP) gives X up to sign; the nose tip
(the most convex point of the midline profile) gives forward; up comes from votes (eye and
mouth openings, eye sockets, the nose's long dorsum above its short underside, the neck
opening), then the pitch is levelled so the forehead-chin line is vertical."""

import numpy as np

from ..errors import FapmuscleError
from . import mesh
from .profile import convexity, slice_plane
from .symmetry import symmetry_plane

# forward axis named by the user -> (forward, up) in the input's coordinates; Y-up formats
# (OBJ, glTF) face +Z, Z-up ones face -Y, as Blender's importers assume.
_AXES = {"X": 0, "Y": 1, "Z": 2}
_UP_FOR = {"X": "Z", "Y": "Z", "Z": "Y"}


def axis_vector(name):
    """'-Y' -> (0, -1, 0); raises FapmuscleError on anything else."""
    s = str(name).strip().upper()
    if len(s) == 1:
        s = "+" + s
    if len(s) != 2 or s[0] not in "+-" or s[1] not in _AXES:
        raise FapmuscleError(f"forward axis {name!r}: use one of +X -X +Y -Y +Z -Z")
    v = np.zeros(3)
    v[_AXES[s[1]]] = 1.0 if s[0] == "+" else -1.0
    return v, s


def axis_name(v):
    """Nearest signed axis name of a direction, e.g. '-Y'."""
    k = int(np.argmax(np.abs(v)))
    return ("+" if v[k] > 0 else "-") + "XYZ"[k]


def rotation_from(forward, up):
    """Rows X, Y, Z of the face frame in input coordinates: Y = -forward, Z = up, X = Y x Z."""
    f = forward / np.linalg.norm(forward)
    u = up - (up @ f) * f
    u /= np.linalg.norm(u)
    y = -f
    x = np.cross(y, u)
    return np.vstack([x, y, u])


class Surface:
    """The mesh with what every detection step shares: oriented normals, areas, loops."""

    def __init__(self, vertices, polygons):
        self.V, self.polys = mesh.as_arrays(vertices, polygons)
        if len(self.polys) == 0:
            raise FapmuscleError("the mesh has no polygons")
        self.polys = mesh.orient_polygons(self.polys)
        self.normals = mesh.outward_normals(self.V, self.polys, oriented=True)
        self.areas = mesh.vertex_areas(self.V, self.polys)
        used = np.zeros(len(self.V), dtype=bool)
        for p in self.polys:
            used[p] = True
        self.used = used
        self.loops = mesh.boundary_loops(self.polys)


def _nose_tip(surf, n, d, width):
    """Most convex midline point: (point, mean normal of the profile around it, convexity,
    slice points, slice normals). The normal is averaged over the nose tip's cap because the
    normal at one profile point swings by tens of degrees with the mesh's sampling."""
    pts, _, _, nrm = slice_plane(surf.V, surf.polys, n, d, surf.normals)
    if len(pts) < 5:
        raise FapmuscleError("the mesh does not cross its symmetry plane: is it a whole face?")
    # candidates spread along the profile (slice points come in edge order, which can
    # alternate between the face and the back of the head): unique points ordered by angle
    _, first = np.unique(np.round(pts / (1e-6 * width)), axis=0, return_index=True)
    u = np.cross(n, [0.0, 0.0, 1.0] if abs(n[2]) < 0.9 else [1.0, 0.0, 0.0])
    u /= np.linalg.norm(u)
    rel = pts[first] - pts.mean(0)
    cand = first[np.argsort(np.arctan2(rel @ np.cross(n, u), rel @ u))]
    if len(cand) > 600:
        cand = cand[:: int(np.ceil(len(cand) / 600))]
    probe = surf.V[surf.used][:: max(1, int(np.count_nonzero(surf.used) // 4000))]

    def score(idx):
        conv = convexity(pts[idx], nrm[idx], surf.V, surf.areas, 0.15 * width)
        # the tip is on the outside: little of the mesh lies further along its normal (the
        # tip's own slopes reach ~0.2 widths); this rules out bumps inside the head (a mouth
        # cavity's end, an inner cap), which have the whole face in front of them
        reach = np.max(nrm[idx] @ probe.T, axis=1) - np.einsum("ij,ij->i", nrm[idx], pts[idx])
        return np.where(reach < 0.3 * width, conv, -np.inf)

    conv = score(cand)
    if not np.isfinite(conv).any():
        raise FapmuscleError("no nose tip found: nothing sticks out of the midline profile")
    # refine around the best few: the sparse pass can step over a sharp tip
    top = cand[np.argsort(-conv)[:5]]
    near = np.flatnonzero(np.min(np.linalg.norm(pts[first][:, None] - pts[top][None], axis=2),
                                 axis=1) < 0.05 * width)
    near = np.union1d(first[near], top)
    fine = score(near)
    k = int(near[np.argmax(fine)])
    best = float(fine.max())
    cap = np.linalg.norm(pts - pts[k], axis=1) < 0.06 * width
    cap &= nrm @ nrm[k] > 0.3  # the same side of the surface
    mean_n = nrm[cap].sum(0)
    mean_n /= np.linalg.norm(mean_n)
    return pts[k], mean_n, best, pts, nrm


def _loop_stats(surf, n, d, width):
    """Per boundary loop: centroid, lateral offset from the plane / width, size / width."""
    out = []
    for loop in surf.loops:
        P = surf.V[loop]
        c = P.mean(0)
        seg = np.linalg.norm(P - np.roll(P, 1, axis=0), axis=1).sum()
        out.append({"loop": loop, "c": c, "side": float((c - 0) @ n - d) / width,
                    "span": float(np.ptp(P @ n)) / width, "perimeter": seg / width})
    return out


def _up_votes(surf, n, d, width, tip, f, up0, prof):
    """Signed votes for +up0 (positive) or -up0; returns (score, total weight)."""
    votes = []
    stats = _loop_stats(surf, n, d, width)
    outer = max(stats, key=lambda s: s["perimeter"]) if stats else None
    rel = lambda p: float((p - tip) @ up0) / width
    # an eye pair: two mirrored loops off the plane, not the outer border
    eyes = [s for s in stats if s is not outer and 0.08 < abs(s["side"]) < 0.45
            and s["span"] < 0.4]
    for a in eyes:
        for b in eyes:
            if a["side"] > 0 > b["side"] and abs(a["side"] + b["side"]) < 0.05:
                votes.append((3.0, np.sign(rel(0.5 * (a["c"] + b["c"]))), "eye openings"))
    # a mouth: a loop across the plane, in front, close to the nose: it lies below the tip
    for s in stats:
        if s is outer or abs(s["side"]) > 0.05 or s["span"] < 0.15:
            continue
        if float((s["c"] - tip) @ f) > -0.4 * width and abs(rel(s["c"])) < 0.45:
            votes.append((2.0, -np.sign(rel(s["c"])), "mouth opening"))
    # a neck/back opening well away from the centre lies below
    if outer is not None and outer["perimeter"] > 0.5:
        cen = (surf.V * surf.areas[:, None]).sum(0) / surf.areas.sum()
        off = float((outer["c"] - cen) @ up0) / width
        if abs(off) > 0.25:
            votes.append((1.5, -np.sign(off), "neck opening"))
    # nose profile: long gentle dorsum above the tip, short steep underside below
    along = (prof - tip) @ up0 / width
    depth = (tip - prof) @ f / width
    near = (np.abs((prof - tip) @ n) < 0.05) & (np.abs(along) < 0.35)
    ups, dns = near & (along > 0.02), near & (along < -0.02)
    if ups.sum() >= 2 and dns.sum() >= 2:
        slope_up = np.median(depth[ups] / along[ups])
        slope_dn = np.median(depth[dns] / -along[dns])
        if max(slope_up, slope_dn) > 0 and abs(slope_up - slope_dn) > 0.15 * max(slope_up, slope_dn):
            votes.append((0.75, 1.0 if slope_up < slope_dn else -1.0, "nose profile"))
    # eye sockets (when there are no eye openings): the deepest pits off the midline in
    # front lie above the nose tip
    if any(v[2] == "eye openings" for v in votes):
        return _tally(votes)
    front = surf.used & (((surf.V - tip) @ f) > -0.45 * width)
    side = np.abs(surf.V @ n - d) / width
    cand = np.flatnonzero(front & (side > 0.1) & (side < 0.4))
    if len(cand) > 800:
        cand = cand[:: int(np.ceil(len(cand) / 800))]
    if len(cand) > 20:
        conv = convexity(surf.V[cand], surf.normals[cand], surf.V, surf.areas, 0.08 * width)
        pits = cand[np.argsort(conv)[: max(4, len(cand) // 20)]]
        h = np.median((surf.V[pits] - tip) @ up0) / width
        if abs(h) > 0.05:
            votes.append((1.5, np.sign(h), "eye sockets"))
    return _tally(votes)


def _tally(votes):
    score = sum(w * s for w, s, _ in votes)
    total = sum(w for w, _, _ in votes)
    return score, total, votes


def _forward_guess(V, w, n, tip, tip_n):
    """Forward direction in the symmetry plane: the minor axis of the area-weighted spread of
    the mesh projected onto the plane (a head with its neck, or a face mask, is taller than it
    is deep), signed toward the nose tip. The nose's own normal is a poor guide: it swings by
    tens of degrees with the nose's shape and the mesh's sampling."""
    c = (V * w[:, None]).sum(0) / w.sum()
    X = V - c
    X = X - np.outer(X @ n, n)
    C = (X * w[:, None]).T @ X / w.sum()
    vals, vecs = np.linalg.eigh(C)
    f = vecs[:, 1]  # eigenvalues ascending: 0 ~ across the plane, 1 minor, 2 major in-plane
    if vals[2] < 1.3 * vals[1]:  # no clear long axis: fall back on the nose's normal
        f = tip_n - (tip_n @ n) * n
    f = f - (f @ n) * n
    f /= np.linalg.norm(f)
    return f if (tip - c) @ f > 0 else -f


def _level_pitch(prof, tip, f, u, n, width):
    """Forward turned about X so the forehead-chin line (the two most forward profile points
    well above and well below the nose tip) is vertical; unchanged if either is missing."""
    along = (prof - tip) @ u / width
    fwd = (prof - tip) @ f / width
    hi = (along > 0.3) & (along < 0.7)
    lo = (along < -0.33) & (along > -0.6)
    if hi.sum() < 2 or lo.sum() < 2:
        return f, u
    a = prof[hi][np.argmax(fwd[hi])]
    b = prof[lo][np.argmax(fwd[lo])]
    up = a - b
    up -= (up @ n) * n
    up /= np.linalg.norm(up)
    if up @ u < np.cos(np.radians(40)):
        return f, u
    newf = np.cross(up, n) if np.cross(up, n) @ f > 0 else -np.cross(up, n)
    return newf / np.linalg.norm(newf), up


def frame_of(surf, forward=None):
    """find_face_frame on a prepared Surface; also returns the nose tip (input coordinates)."""
    V = surf.V[surf.used]
    if forward is not None:
        f, name = axis_vector(forward)
        u, _ = axis_vector("+" + _UP_FOR[name[1]])
        R = rotation_from(f, u)
        q = (V - V.mean(0)) @ R.T
        width = float(np.ptp(q[:, 0]))
        return {"R": R, "origin": V.mean(0), "scale": width, "forward": name,
                "confidence": 1.0}, None
    n, d, err, _ = symmetry_plane(V, surf.areas[surf.used], surf.normals[surf.used])
    width = float(np.ptp(V @ n))
    if width <= 0:
        raise FapmuscleError("the mesh is flat across its symmetry plane")
    tip, tip_n, prominence, prof, _ = _nose_tip(surf, n, d, width)
    f = _forward_guess(V, surf.areas[surf.used], n, tip, tip_n)
    up0 = np.cross(n, f)
    score, total, votes = _up_votes(surf, n, d, width, tip, f, up0, prof)
    u = up0 if score >= 0 else -up0
    f, u = _level_pitch(prof, tip, f, u, n, width)
    R = rotation_from(f, u)
    origin = V.mean(0)
    origin = origin - (origin @ n - d) * n
    # confidence: symmetry error, how clearly the nose sticks out, how clear the up vote was
    c_sym = float(np.clip(1.0 - err / 0.01, 0.0, 1.0))
    c_nose = float(np.clip(prominence / 0.2, 0.0, 1.0))
    c_up = float(abs(score) / total) if total > 0 else 0.3
    conf = round(c_sym * (0.5 + 0.5 * c_nose) * (0.4 + 0.6 * c_up), 3)
    return {"R": R, "origin": origin, "scale": width, "forward": axis_name(f),
            "confidence": conf}, tip


def find_face_frame(vertices, polygons, forward=None):
    """The rotation taking the mesh into Blender's face frame, found from the mesh itself.

    vertices (N,3), polygons (list of index lists). `forward` ("-Y", "+Z", ...) names the axis
    the face looks along in the input and overrides detection (up is then +Z, or +Y when the
    face looks along +-Z, as Y-up formats are written).
    Returns {"R": (3,3) rows = the face's X (its left), Y (back), Z (up) in input coordinates,
    so q = R @ (p - origin) is p in the face frame; "origin": (3,) a point on the symmetry
    plane; "scale": the head's width (mesh units); "forward": nearest axis name of the face's
    forward direction in the input; "confidence": 0..1}."""
    frame, _ = frame_of(Surface(vertices, polygons), forward)
    return frame
