"""The shared real heads for the tests (bpy-free): ICT's reference points as a feature-point file,
and rough points for MakeHuman's character (it has no reference points), placed from its eyes and
teeth so that its head can be rigged while detection cannot place them yet."""

import json
from pathlib import Path

import numpy as np

from fapmuscle.io.obj import ObjFile

ICT = Path("faces/ict/generic_neutral_mesh.obj")
ICT_POINTS = Path("faces/ict/fp_reference.json")
MAKEHUMAN = Path("faces/makehuman/makehuman_base.obj")
WINDOW = 0.06  # half-width of the search window for a skin point (eye separations)
# MakeHuman's points: fdp -> (x, z) from the eyes' midpoint, in eye separations; "mouth" is the
# height between the teeth rows; the front-most skin vertex there is taken
MAKEHUMAN_SITES = {"3.1": (0.5, 0.09), "3.2": (-0.5, 0.09), "3.3": (0.5, -0.09),
                   "3.4": (-0.5, -0.09), "9.3": (0.0, -0.62), "9.15": (0.0, -0.8),
                   "2.2": (0.0, "mouth"), "2.3": (0.0, "mouth"), "8.3": (0.36, "mouth"),
                   "8.4": (-0.36, "mouth"), "2.1": (0.0, -1.6)}


def blender_axes(v):
    v = np.asarray(v, dtype=np.float64)
    return np.column_stack([v[:, 0], -v[:, 2], v[:, 1]])


def write_ict_points(shared, path):
    """ICT's 24 reference points as a feature-point JSON ("blender" axes; a point on one OBJ
    vertex keeps it, the means of two lid landmarks are positions)."""
    ref = json.loads((shared / ICT_POINTS).read_text())["feature_points"]
    points = {k: dict({"co": p["co"]}, **({"vertex": p["vertices"][0]}
                                          if len(p["vertices"]) == 1 else {}))
              for k, p in ref.items()}
    Path(path).write_text(json.dumps({"axes": "blender", "feature_points": points}))
    return points


def write_makehuman_points(shared, path):
    """Rough MakeHuman points as a feature-point JSON (co in Blender axes; pupils on the eyes)."""
    obj = ObjFile(shared / MAKEHUMAN)
    V = blender_axes(obj.vertices)
    used = lambda name: np.unique(np.concatenate(obj.objects[name]))  # noqa: E731
    eyes = {s: V[used(f"eye_{s}")] for s in "lr"}
    centre = {s: e.mean(0) for s, e in eyes.items()}
    es = float(np.linalg.norm(centre["l"] - centre["r"]))
    mid = 0.5 * (centre["l"] + centre["r"])
    mouth = 0.5 * (V[used("teeth_upper")][:, 2].min() + V[used("teeth_lower")][:, 2].max())
    body = used("body")
    points = {"3.5": _front(eyes["l"]), "3.6": _front(eyes["r"])}
    for fdp, (x, z) in MAKEHUMAN_SITES.items():
        z = mouth if z == "mouth" else mid[2] + z * es
        points[fdp] = _front(V[body], (mid[0] + x * es, z), WINDOW * es)
    Path(path).write_text(json.dumps({"axes": "blender", "feature_points": {
        k: {"co": v.tolist()} for k, v in points.items()}}))
    return points, mid, es


def _front(V, at=None, window=None):
    """The front-most (lowest y) of V, within `window` of (x, z) = `at` when given."""
    if at is not None:
        near = (np.abs(V[:, 0] - at[0]) < window) & (np.abs(V[:, 2] - at[1]) < window)
        V = V[near]
    return V[np.argmin(V[:, 1])]
