"""The head region of a skin that goes on below it (a bust, a full body): what the rig deforms.
Everything above a cut under the chin and near the head is kept; the motion fades to nothing
toward the cut, so the cut's edge and everything beyond it stay exactly still."""

import numpy as np

from ..detect import mesh
from .anchors import anchors

NECK = 0.5         # the cut lies this far below the chin (face heights: eyes to chin)
FADE = 0.35        # the motion fades in over this band above the cut (face heights)
HEAD_REACH = 1.6   # kept skin lies within this of the head's centre (face heights)
CHIN_DROP = (0.3, 1.0, 0.6)  # the chin lies this far below the mouth (least, most, typical), in
#                              mouth-to-eyes heights (0.60 on ICT's head, 0.58 on MakeHuman's)


def head_region(vertices, polygons, points):
    """(kept vertex indices, motion weight (k,) 0..1 per kept vertex) of a skin, or None when the
    skin is the head already (or the points do not say where the head is)."""
    a = anchors(points)
    if a["eye_l"] is None or a["eye_r"] is None:
        return None
    V = np.asarray(vertices, dtype=np.float64)
    eyes = 0.5 * (a["eye_l"] + a["eye_r"])
    chin = _chin(a, eyes)
    if chin is None or not eyes[2] > chin:
        return None
    height = float(eyes[2] - chin)
    cut = chin - NECK * height
    centre = eyes + np.array([0.0, 0.5 * height, 0.0])  # the head's centre lies behind the eyes
    reach = np.linalg.norm(V - centre, axis=1) / height
    inside = (V[:, 2] > cut) & (reach < HEAD_REACH)
    if inside.all():
        return None
    keep = _face_piece(len(V), polygons, inside)
    kept = np.zeros(len(V), dtype=bool)
    kept[keep] = True
    edge = np.zeros(len(V), dtype=bool)  # kept vertices of polygons the crop cuts through
    for p in polygons:
        if kept[p].any() and not kept[p].all():
            edge[p] = True
    edge &= kept
    low = edge & (V[:, 2] < cut + FADE * height)  # the edge along the cut under the chin
    if low.any():  # the fade starts at that edge, not at the cut plane below it
        cut = float(V[low, 2].max())
    weight = np.minimum((V[keep, 2] - cut) / (FADE * height), (HEAD_REACH - reach[keep]) / FADE)
    weight[edge[keep]] = 0.0
    return keep, np.clip(weight, 0.0, 1.0)


def _chin(a, eyes):
    """The chin's height: the chin point's where it lies plausibly below the mouth, else the
    typical drop below the mouth; None without chin and mouth."""
    if a["mouth"] is None:
        return None if a["chin"] is None else float(a["chin"][2])
    mouth = float(a["mouth"][2])
    lo, hi, typical = (mouth - f * (eyes[2] - mouth) for f in CHIN_DROP)
    if a["chin"] is not None and hi <= a["chin"][2] <= lo:
        return float(a["chin"][2])
    return typical


def _face_piece(n, polygons, inside):
    """The largest connected piece of the polygons whose corners are all inside."""
    polys = [p for p in polygons if inside[p].all()]
    labels, count = mesh.components(n, polys)
    if count == 0:
        return np.zeros(0, dtype=np.int64)
    largest = np.argmax(np.bincount(labels[labels >= 0]))
    return np.flatnonzero(labels == largest)
