"""detect_feature_points: the MPEG-4 feature points the FAPs need, found on any face mesh.

Order of work (normalised face frame, see view.py): openings -> midline profile -> lips ->
nose -> eyes -> brows, cheeks, hairline, ears, head centre; each point keeps a confidence
that says how it was found (an opening's vertex ~0.9, a profile extremum ~0.6, a proportion
~0.2-0.4). Points go back to the input's coordinates at the end."""

from functools import lru_cache

import numpy as np

from ..errors import FapmuscleError

from . import brows, eyes, mesh, midline, mouth, nose, openings, sides, sockets, tongue
from .frame import Surface, frame_of
from .symmetric import symmetrize
from .view import FaceView


def _nose_tip_in(surf, R):
    """Nose tip for a user-given orientation: most forward vertex near the midline."""
    Q = (surf.V - surf.V[surf.used].mean(0)) @ R.T
    width = np.ptp(Q[surf.used, 0])
    mid = np.median(Q[surf.used, 0])
    near = surf.used & (np.abs(Q[:, 0] - mid) < 0.03 * width)
    if not near.any():
        near = surf.used
    idx = np.flatnonzero(near)
    return surf.V[idx[np.argmin(Q[idx, 1])]]


def _eye_summary(pts, side):
    n = eyes._SIDE[side]
    centre = pts[n["pupil"]][0]
    return (pts[n["inner"]][0], centre, pts[n["outer"]][0], pts[n["up"]][0])


def detect_in_view(view, parts=None):
    """All points in the normalised frame: {fdp: (q, vertex, confidence)}, warnings, extras."""
    warnings = []
    on_part = {}
    ops = openings.classify(view.Q, view.surf.loops)
    pts = {}
    # lips
    mouth_z = None
    if ops["mouth"] is not None:
        inner, lipline = mouth.from_loop(view, ops["mouth"])
        mouth_z = 0.5 * (inner["2.2"][0][2] + inner["2.3"][0][2])
    prof = midline.profile_landmarks(view, mouth_z)
    if not prof:
        raise_msg = "the midline profile under the nose is missing: is the face whole?"
        warnings.append(raise_msg)
        return pts, warnings, {}
    if ops["mouth"] is None:
        warnings.append("no mouth opening: the lips are joined; lip points follow the lip "
                        "crease (lower confidence) - use cut_mouth to open the mouth")
        inner, lipline = mouth.from_crease(view, prof["lipline"][0])
    pts.update(inner)
    pts.update(mouth.outer_lips(view, inner, prof, ops["mouth"] if ops["mouth"] is not None else ()))
    # midline landmarks
    for fdp, key in (("2.10", "chin"), ("2.1", "chin_bottom"), ("9.15", "subnasale")):
        if key in prof:
            z, c = prof[key][0], prof[key][2]
            if len(prof[key]) > 3:  # a vertex found off the front surface (under the chin)
                pts[fdp] = view.vertex(prof[key][3]) + (c,)
            else:
                pts[fdp] = view.surface(0.0, z) + (c,)
    pts["9.3"] = nose.tip(view)
    pts.update(nose.nostrils(view, pts["9.15"][0][2] if "9.15" in pts else -0.07))
    # eyes
    half_mouth = 0.5 * (pts["8.3"][0][0] - pts["8.4"][0][0])
    if ops["eye_l"] is not None:
        pts.update(eyes.from_loop(view, ops["eye_l"], 1))
        pts.update(eyes.from_loop(view, ops["eye_r"], -1))
    else:
        warnings.append("no eye openings (closed eyes): eye points come from proportions and "
                        "the eyelid crease (low confidence)")
        zl = eyes._crease_height(view, 1.27 * half_mouth)
        zr = eyes._crease_height(view, -1.27 * half_mouth)
        zc = None if zl is None or zr is None else 0.5 * (zl + zr)
        pts.update(eyes.closed(view, 1, half_mouth, zc))
        pts.update(eyes.closed(view, -1, half_mouth, zc))
    for side, fdp, name in ((1, "3.5", "eyeball_l"), (-1, "3.6", "eyeball_r")):
        if parts and name in parts:
            verts = mesh.part_vertices(parts[name])
            q, k = eyes.pupil_from_part(view, verts, side)
            pts[fdp] = (q, -1, 0.9)
            on_part[fdp] = (name, k)
    if parts and "tongue" in parts:
        tv = mesh.part_vertices(parts["tongue"])
        for fdp, (q, k) in tongue.tongue_points(view, tv).items():
            pts[fdp] = (q, -1, 0.8)
            on_part[fdp] = ("tongue", k)
    if not parts or "eyeball_l" not in parts:
        warnings.append("no eyeball parts given: pupils (3.5, 3.6) are estimated behind the eye "
                        "openings")
    eye = {s: _eye_summary(pts, s) for s in (1, -1)}
    pts.update(brows.brows(view, eye))
    brow_z = max(pts["4.3"][0][2], pts["4.4"][0][2])
    pts.update(brows.hairline(view, brow_z, pts["4.5"][0][0]))
    # cheeks, ears, head centre
    pts.update(sides.cheeks(view, {1: pts["2.4"][0], -1: pts["2.5"][0]}, eye))
    ear = sides.ears(view, {s: eye[s][2] for s in (1, -1)})
    pts.update(ear)
    if not ear:
        warnings.append("no ears found (10.1, 10.2 left out)")
    pts["7.1"] = sides.head_centre(view, 0.5 * (pts["3.5"][0][2] + pts["3.6"][0][2]), ear)
    for loop in ops["other"]:
        warnings.append(f"unexpected hole: a boundary loop of {len(loop)} edges around vertex "
                        f"{loop[0]} (not mouth, eyes or the outer rim)")
    return pts, warnings, {"openings": ops, "lipline": lipline, "profile": prof,
                           "on_part": on_part}


# A point the rules found (on an opening's rim, the midline profile, a crease) is taken over the
# fit's when the two agree within CROSS_CHECK of the face's width: the rules land on the exact
# feature where they find it, the fit decides where they are lost. Where they disagree by more,
# the fit's point is kept and its confidence scaled by DISAGREE_FACTOR (one of the two is wrong).
CROSS_CHECK = 0.05
# Within NEAR_CHECK the surer of the two is taken.
NEAR_CHECK = 0.1
# A rule point this sure (an opening's own vertex) is taken even where the fit disagrees.
RULE_TRUST = 0.8
DISAGREE_FACTOR = 0.6
# The rules alone (no fit to cross-check them) are this much less sure.
UNCHECKED_FACTOR = 0.9
# With MIN_CUES points agreed within CUE_AGREEMENT, the fit runs again guided by them.
MIN_CUES = 4
CUE_AGREEMENT = 0.03
# Points the rules mark by another feature than the standard's: the brows' rule finds the brow
# ridge, below the brow's upper edge where MPEG-4 (and faces' landmarks) put them. Where a fit
# runs, it alone places them.
FIT_ONLY = frozenset({"4.1", "4.2", "4.3", "4.4", "4.5", "4.6"})
# The rules found the ridge (rather than falling back on proportions) at this confidence: the
# ridge then guides the fit, matched to the template's own ridge.
RIDGE_FOUND = 0.5
EYE_OPENINGS = ("3.1", "3.2", "3.7", "3.8", "3.11", "3.12")
PUPIL_LIDS = {"3.5": ("3.1", "3.3"), "3.6": ("3.2", "3.4")}  # pupil: its upper, lower lid


METHODS = ("auto", "rules", "fit")
LOW_POLY = 1500


def detect_feature_points(vertices, polygons, forward=None, parts=None, fixed=None,
                          method="auto"):
    """Place the MPEG-4 feature points the FAPs need on a face mesh.

    method "rules": the geometric rules (openings, midline profile, proportions); "fit": the
    template fitted to the face, cross-checked by the rules; "auto": the fit, except on a
    low-poly mask (fewer than LOW_POLY polygons, coarser than the template) where the rules read
    its few vertices exactly, unless they cannot or points are fixed.

    vertices (N,3) in any axes and scale, polygons (list of index lists); forward ("-Y",
    "+Z", ...) overrides the detected orientation; parts {"eyeball_l": (verts, polys), ...}
    gives the pupils and the tongue's points; fixed {fdp: (x, y, z)} are points the user placed
    (kept; the fit moves the others to match). Returns {"frame": find_face_frame's dict,
    "points": {fdp: {"vertex": skin vertex or -1 (off the skin), "co": [x, y, z] in the input's
    coordinates, "confidence": 0..1, "object": "skin" or the part it lies on (then also
    "part_vertex")}}, "warnings": [plain-word strings], "fit": {"residual", "relative_residual",
    "face_width", "accepted", "iterations", "fixed"}}; JSON-ready (lists, not arrays)."""
    from .fit import Head
    from .fitted_points import fitted_points

    if method not in METHODS:
        raise FapmuscleError(f"detection method {method!r}: use one of {', '.join(METHODS)}")
    low_poly = len(polygons) < LOW_POLY
    if method == "rules" or (method == "auto" and not fixed and low_poly):
        rules = _rules_alone(vertices, polygons, forward, parts)
        if rules is not None or method == "rules":
            if rules is None:
                raise FapmuscleError("the rules could not read this face: try the fit")
            for p in rules["points"].values():  # nothing checked them: less sure
                p["confidence"] = round(p["confidence"] * UNCHECKED_FACTOR, 3)
            _pupils_between_lids(rules["points"], rules["frame"]["R"], fixed)
            return rules
    head = Head(vertices, polygons, forward, sockets.eyeballs(parts))
    frame = head.frame
    points, warnings, fit = fitted_points(vertices, head, parts, fixed)
    rules = rule_points(head.surf, frame, head.tip, head.idx, parts)
    if rules is not None:
        agreed = {fdp: rules["points"][fdp]["co"]
                  for fdp in _agreeing(points, rules, fit, fixed, CUE_AGREEMENT)}
        ridges = _ridges(rules, fixed)
        if len(agreed) >= MIN_CUES or ridges:  # fit again, guided by the points both found
            points, warnings, fit = fitted_points(vertices, head, parts, fixed, agreed, ridges)
    conf = frame_conf(frame)
    for p in points.values():
        if p["confidence"] < 1.0:
            p["confidence"] = round(p["confidence"] * conf, 3)
    if rules is not None:
        warnings = rules["warnings"] + [w for w in warnings if w not in rules["warnings"]]
        agree = _agreeing(points, rules, fit, fixed, CROSS_CHECK)
        near = _agreeing(points, rules, fit, fixed, NEAR_CHECK)
        for fdp, r in rules["points"].items():
            p = points.get(fdp)
            if p is None or fdp in (fixed or {}) or fdp in FIT_ONLY or p["object"] != "skin":
                continue
            surer = fdp in near and r["confidence"] > p["confidence"]
            if fdp in agree or surer or r["confidence"] >= RULE_TRUST:
                points[fdp] = dict(r, confidence=max(r["confidence"], p["confidence"]))
            else:
                p["confidence"] = round(p["confidence"] * DISAGREE_FACTOR, 3)
    _pupils_between_lids(points, frame["R"], fixed)
    return {"frame": _plain(frame), "points": points, "warnings": warnings, "fit": fit}


def _pupils_between_lids(points, R, fixed):
    """Each pupil on no eyeball part and not fixed, midway between its lids (eyes.py)."""
    for fdp, (up, lo) in PUPIL_LIDS.items():
        p = points.get(fdp)
        if p and p["object"] == "skin" and fdp not in (fixed or {}) and up in points \
                and lo in points:
            p["co"] = eyes.pupil_between_lids(R, p["co"], points[up]["co"], points[lo]["co"])


def _ridges(rules, fixed):
    """[(template vertex, target point)]: the brow ridge where the rules found it on the face
    (not a fallback), matched to where the same rules find it on the template. Only on a face
    whose eyes the rules read off its openings: the ridge is looked for above them."""
    if any(rules["points"].get(k, {}).get("confidence", 0.0) < RULE_TRUST for k in EYE_OPENINGS):
        return []
    on_template = _template_rules()
    out = []
    for fdp in FIT_ONLY:
        r, t = rules["points"].get(fdp), on_template.get(fdp)
        if r and t and fdp not in (fixed or {}) and r["confidence"] >= RIDGE_FOUND and \
                t["confidence"] >= RIDGE_FOUND and t["vertex"] >= 0:
            out.append((t["vertex"], r["co"]))
    return out


@lru_cache(maxsize=1)
def _template_rules():
    """The rules' points on the template itself."""
    from .fit import Head
    from .template import template

    tpl = template()
    head = Head(tpl.vertices, tpl.polygons)
    return rule_points(head.surf, head.frame, head.tip, head.idx)["points"]


def _agreeing(points, rules, fit, fixed, within):
    """The skin points the rules and the fit put within `within` (of the width) of each other."""
    width = fit["face_width"]
    out = set()
    for fdp, r in rules["points"].items():
        p = points.get(fdp)
        if p is not None and p["object"] == "skin" and fdp not in (fixed or {}) \
                and fdp not in FIT_ONLY:
            if np.linalg.norm(np.asarray(r["co"]) - np.asarray(p["co"])) <= within * width:
                out.add(fdp)
    return out


def _rules_alone(vertices, polygons, forward, parts):
    try:
        surf = Surface(vertices, polygons)
        frame, tip = frame_of(surf, forward)
    except (ValueError, IndexError, TypeError, KeyError):
        return None
    if tip is None:
        tip = _nose_tip_in(surf, frame["R"])
    return rule_points(surf, frame, tip, np.arange(len(surf.V)), parts)


def rule_points(surf, frame, tip, index, parts=None):
    """The rule-based points on a prepared skin (surf, its frame and nose tip; `index` maps its
    vertices to the input's): {"frame", "points", "warnings"}, or None where the rules lose
    their way on this face."""
    try:
        view = FaceView(surf, frame, tip)
        pts, warnings, extra = detect_in_view(view, parts)
        symmetrize(view, pts)
    except (ValueError, IndexError, TypeError, KeyError):
        return None  # a face the rules were not written for: the fit stands alone
    out = {}
    for fdp, (q, v, c) in pts.items():
        on_skin = v is not None and v >= 0
        co = surf.V[v] if on_skin else view.to_input(q)
        out[fdp] = {"vertex": int(index[v]) if on_skin else -1, "co": [float(t) for t in co],
                    "confidence": round(float(c) * frame_conf(frame), 3), "object": "skin"}
        if fdp in extra.get("on_part", {}):
            name, k = extra["on_part"][fdp]
            out[fdp]["object"], out[fdp]["part_vertex"] = name, int(k)
    return {"frame": _plain(frame), "points": out, "warnings": warnings}


def frame_conf(frame):
    """A doubtful orientation makes every point doubtful: scale confidences by it (gently)."""
    return 0.5 + 0.5 * float(frame["confidence"])


def _plain(frame):
    return {"R": np.asarray(frame["R"]).tolist(), "origin": [float(t) for t in frame["origin"]],
            "scale": float(frame["scale"]), "forward": frame["forward"],
            "confidence": float(frame["confidence"])}
