"""The feature points read off the fitted template (fit.py): points on the template's skin snap
to the target's surface, points off it (head centre, pupils without eyeballs) move with the
fitted skin around them, and points on parts (pupils, tongue) come from the parts themselves.

Each point's confidence is its kind's base (how well the skin's shape fixes it: an eye corner
more than an ear) times how closely the fitted template lies on the target around it."""

import numpy as np

from . import mesh, tongue
from .fit import fit_template, snap
from .template import template

# How well a face's shape fixes a point of each FDP group (the surface decides lips, eyes and
# nose; proportions decide cheeks, ears and the hairline).
GROUP_BASE = {2: 0.95, 3: 0.95, 4: 0.85, 5: 0.6, 7: 0.4, 8: 0.95, 9: 0.9, 10: 0.5, 11: 0.45}
# The chin and the jaw's corners sit where a bust's neck or a beard can mislead the surface.
POINT_BASE = {"2.1": 0.75, "2.13": 0.6, "2.14": 0.6, "9.15": 0.9}
# The fit around a point is judged over this radius and distance (fractions of the face's
# width), within which the template should lie on the target.
_QUALITY_RADIUS = 0.06
_QUALITY_DISTANCE = 0.03
# Points not read off the skin: carried with the fitted skin (the head centre, the hairline's
# top), the cornea's apex of a given eyeball, a pupil guessed behind the lids, the tongue's.
CARRIED_FACTOR = 0.8
ON_PART = 0.9
PUPIL_GUESSED = 0.5
TONGUE_ON_PART = 0.8
# A given point this close to a vertex (fraction of the width) is that vertex.
_ON_VERTEX = 1e-5
_EYEBALLS = {"3.5": "eyeball_l", "3.6": "eyeball_r"}


class _PartView:
    """What the part readers (tongue.py) need of a face frame: the nose tip, R and the width."""

    def __init__(self, R, tip, width):
        self.R, self.tip, self.w = R, np.asarray(tip, dtype=np.float64), width

    def to_input(self, q):
        return self.tip + self.w * (self.R.T @ np.asarray(q, dtype=np.float64))


def _base(fdp):
    return POINT_BASE.get(fdp, GROUP_BASE.get(int(fdp.split(".")[0]), 0.5))


def _quality(X, Vt, width):
    """Per template vertex: 1 where the fitted template lies on the target, 0 far from it."""
    from ..core import _core

    reach = _QUALITY_DISTANCE * width
    _, dist = _core.nearest_vertices(Vt, X, reach)
    return np.clip(1.0 - dist / reach, 0.0, 1.0)


def fitted_points(vertices, head, parts=None, fixed=None, cues=None, ridges=()):
    """{fdp: {"vertex", "co", "confidence", "object", "part_vertex"?}}, warnings and the fit's
    report, on the input `vertices` prepared as `head` (fit.Head). fixed: {fdp: (x, y, z)}
    points the user placed: kept, the rest follow; cues: points found otherwise that guide the
    fit."""
    V = np.asarray(vertices, dtype=np.float64)
    res = fit_template(head, fixed, cues, ridges)
    Vt, Pt, idx, frame = head.surf.V, head.surf.polys, head.idx, head.frame
    tpl = template()
    width = float(res.scale * np.ptp(tpl.vertices[:, 0]))  # the face's width, target units
    R = np.asarray(frame["R"], dtype=np.float64)
    Nt = mesh.vertex_normals(Vt, Pt)
    Nx = mesh.vertex_normals(res.X, tpl.polygons)
    near = _quality(res.X, Vt, width)
    out, warnings = {}, []
    names = sorted(fdp for fdp in tpl.points if tpl.vertex(fdp) >= 0)
    at = np.array([_blend(res.X, tpl.reading(k)) for k in names])
    normals = np.array([_blend(Nx, tpl.reading(k)) for k in names])
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    snapped = snap(at, normals, Vt, Nt, width)
    for fdp, s, co in zip(names, snapped, at):
        around = np.linalg.norm(res.X - co, axis=1) < _QUALITY_RADIUS * width
        q = float(np.mean(near[around])) if around.any() else 0.0
        out[fdp] = {"vertex": int(idx[s]), "co": V[idx[s]].tolist(),
                    "confidence": round(_base(fdp) * q, 3), "object": "skin"}
    for fdp in ("7.1", "11.5"):
        if fdp in tpl.points:
            out[fdp] = {"vertex": -1, "co": _carried(tpl, res, R, tpl.points[fdp]["co"]).tolist(),
                        "confidence": round(_base(fdp) * CARRIED_FACTOR, 3), "object": "skin"}
    forward_dir = -R[1]
    for fdp, name in _EYEBALLS.items():
        if parts and name in parts:
            pv = np.asarray(mesh.part_vertices(parts[name]), dtype=np.float64)
            k = int(np.argmax(pv @ forward_dir))  # the cornea's apex looks forward
            out[fdp] = {"vertex": -1, "co": pv[k].tolist(), "confidence": ON_PART,
                        "object": name, "part_vertex": k}
        else:
            out[fdp] = {"vertex": -1, "co": _carried(tpl, res, R, tpl.points[fdp]["co"]).tolist(),
                        "confidence": PUPIL_GUESSED, "object": "skin"}
    if not parts or "eyeball_l" not in parts:
        warnings.append("no eyeball parts given: pupils (3.5, 3.6) are estimated behind the eye "
                        "openings")
    if parts and "tongue" in parts:
        tv = mesh.part_vertices(parts["tongue"])
        view = _PartView(R, out["9.3"]["co"], width)
        for fdp, (qf, k) in tongue.tongue_points(view, tv).items():
            out[fdp] = {"vertex": -1, "co": view.to_input(qf).tolist(), "confidence": TONGUE_ON_PART,
                        "object": "tongue", "part_vertex": int(k)}
    for fdp, co in (fixed or {}).items():  # kept where given; on a vertex only if one is there
        co = np.asarray(co, dtype=np.float64)
        d = np.linalg.norm(V - co, axis=1)
        k = int(np.argmin(d))
        on = d[k] <= _ON_VERTEX * width
        out[fdp] = {"vertex": k if on else -1, "co": (V[k] if on else co).tolist(),
                    "confidence": 1.0, "object": "skin"}
    fit = {"residual": float(res.report["residual"]), "relative_residual":
           float(res.report["residual"]) / width, "face_width": width,
           "accepted": float(res.report["accepted"]),
           "iterations": int(res.report["iterations"]), "fixed": sorted(fixed or {})}
    return out, warnings, fit


def _blend(X, reading):
    ids, w = reading
    return np.asarray(w) @ X[list(ids)]


def _carried(tpl, res, R, co):
    """A template point off the skin, moved with its nearest template skin vertex."""
    co = np.asarray(co, dtype=np.float64)
    k = int(np.argmin(np.linalg.norm(tpl.vertices - co, axis=1)))
    return res.X[k] + res.scale * ((co - tpl.vertices[k]) @ R)
