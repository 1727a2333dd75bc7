"""The benchmark's run: rig ICT's head with its true feature points, pose it with the FAP values
coded from each captured shape, and score it and the thin-plate baseline over the face area."""

import dataclasses
import statistics

import numpy as np

from ..errors import FapmuscleError
from .baseline import back_anchors, thin_plate_warp
from .capture import FACE_VERTICES, load_capture
from .coding import coded_faps, fap_values, point_displacements
from .identities import warped

CODINGS = ("rig", "given")  # the FAPs coded from all the rig's skin points, or the kit's only
CODING = "rig"
LIP_SIDES = frozenset({"2.6", "2.7", "2.8", "2.9", "8.5", "8.6", "8.7", "8.8"})


def relative_error(model, capture):
    """||model - capture|| / ||capture|| over all the given vertices' displacements."""
    model, capture = np.asarray(model, float), np.asarray(capture, float)
    if model.shape != capture.shape:
        raise FapmuscleError(f"displacements of shape {model.shape} and {capture.shape} differ")
    norm = np.linalg.norm(capture)
    if not norm > 0:
        raise FapmuscleError("the captured displacement is zero: no relative error to measure")
    return float(np.linalg.norm(model - capture) / norm)


def rig_points(capture):
    """FDP id -> skin vertex or (x, y, z): the kit's points kept, the others fitted around them."""
    from ..detect import detect_feature_points

    given = capture.point_positions(capture.vertices)
    found = detect_feature_points(capture.vertices, capture.polygons, fixed=given)
    points = {}
    for fdp, p in found["points"].items():
        if len(capture.points.get(fdp, ())) == 1:
            points[fdp] = capture.points[fdp][0]  # the kit's own vertex
        elif p["object"] == "skin":
            points[fdp] = int(p["vertex"]) if p["vertex"] >= 0 else tuple(p["co"])
    return points


def coding_points(capture, points, coding=CODING):
    """FDP id -> [skin vertices] the FAPs are coded from: with "given" the kit's own points;
    with "rig" also every point the rig found on a skin vertex (cheeks, nose, lids' sides, chin,
    ears...), but the lips' sides, which the fit cannot place reliably where the lips touch in
    the neutral (coded from them, jawOpen and the pucker got worse on every identity)."""
    if coding not in CODINGS:
        raise FapmuscleError(f"coding {coding!r}: use one of {', '.join(CODINGS)}")
    out = {fdp: list(ids) for fdp, ids in capture.points.items()}
    if coding == "rig":
        for fdp, v in points.items():
            if fdp not in out and isinstance(v, int) and fdp not in LIP_SIDES:
                out[fdp] = [v]
    return out


def model_displacement(rig, capture, values):
    """(FACE_VERTICES, 3): the face area's displacement posed by `values` from the neutral."""
    V = capture.vertices
    rig.evaluate(np.zeros(len(values)))  # every shape is solved from the neutral face
    return rig.evaluate(values, copy=True)["skin"][:FACE_VERTICES] - V[:FACE_VERTICES]


def _score_shape(rig, capture, faps, fapu, anchors, displacement):
    V = capture.vertices
    captured = displacement[:FACE_VERTICES]
    values = fap_values(faps, capture.point_positions(displacement), fapu)
    model = model_displacement(rig, capture, values)
    moved = point_displacements(faps, values, fapu)
    sources = capture.point_positions(V)
    warp = thin_plate_warp(np.array([sources[p] for p in moved]), np.array(list(moved.values())),
                           V[anchors], V[:FACE_VERTICES])
    return {"model": relative_error(model, captured), "baseline": relative_error(warp, captured),
            "faps": {int(i + 1): round(float(v), 1) for i, v in enumerate(values) if v}}


def rigged_capture(data_dir, identity=0, coding=CODING):
    """(capture, rig, coded FAPs, FAPU): ICT's head (warped to another identity, identities.py)
    rigged with its true feature points; the capture's points are those the FAPs are coded
    from (coding_points)."""
    from ..core import _core
    from ..rigging import build_rig

    capture = warped(load_capture(data_dir), identity)
    points = rig_points(capture)
    positions = {k: capture.vertices[v] if isinstance(v, int) else v for k, v in points.items()}
    fapu = dict(_core.fapu_from_points(positions))
    rig = build_rig(capture.vertices, capture.polygons, points)
    capture = dataclasses.replace(capture, points=coding_points(capture, points, coding))
    faps = coded_faps(_core.fap_table(), capture.points)
    return capture, rig, faps, fapu


def run_benchmark(data_dir, identity=0, coding=CODING):
    """The report: per-shape and median relative errors of the model and the baseline, on the
    kit's head (identity 0) or another identity of it."""
    capture, rig, faps, fapu = rigged_capture(data_dir, identity, coding)
    anchors = back_anchors(capture.vertices)
    shapes = []
    for name, disp in zip(capture.names, capture.displacements):
        shapes.append({"name": name, **_score_shape(rig, capture, faps, fapu, anchors, disp)})
    model = [s["model"] for s in shapes]
    baseline = [s["baseline"] for s in shapes]
    return {
        "data": str(data_dir),
        "identity": identity,
        "coding": coding,
        "face_vertices": FACE_VERTICES,
        "feature_points": sorted(capture.points),
        "coded_faps": [f[0] for f in faps],
        "anchors": int(len(anchors)),
        "fapu": fapu,
        "shapes": shapes,
        "median": {"model": statistics.median(model), "baseline": statistics.median(baseline)},
        "model_better": sum(m < b for m, b in zip(model, baseline)),
    }
