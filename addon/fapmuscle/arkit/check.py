"""The ARKit table against captured shapes (no bpy): ICT-FaceKit's head, rigged with the kit's
feature points, posed by each table shape that has a captured counterpart, scored with the
realism measure (relative RMS error over the face area). Beside it, the rig posed by the FAP
values coded from the capture itself (the realism benchmark's model): what this rig reaches
when the FAPs are read off the capture, so the table's part of the error shows."""

import statistics

import numpy as np

from ..realism.benchmark import relative_error, rig_points
from ..realism.capture import FACE_VERTICES, load_capture
from ..realism.coding import coded_faps, fap_values
from . import table

# ARKit shape -> the kit's shapes whose displacements sum to it. The kit splits browInnerUp into
# its two halves; its shapes are linear, so the whole is their sum. Its _L is the face's left.
CAPTURED = {
    "jawOpen": ("jawOpen",),
    "mouthSmileLeft": ("mouthSmile_L",),
    "mouthSmileRight": ("mouthSmile_R",),
    "mouthPucker": ("mouthPucker",),
    "mouthFunnel": ("mouthFunnel",),
    "eyeBlinkLeft": ("eyeBlink_L",),
    "eyeBlinkRight": ("eyeBlink_R",),
    "browInnerUp": ("browInnerUp_L", "browInnerUp_R"),
}


class Checker:
    """ICT's head rigged once; `error(shape, faps)` scores a (68,) FAP vector against the
    capture of `shape` (an ARKit name in CAPTURED)."""

    def __init__(self, data_dir):
        from ..core import _core
        from ..rigging import build_rig

        self.capture = cap = load_capture(data_dir)
        points = rig_points(cap)
        positions = {k: cap.vertices[v] if isinstance(v, int) else v for k, v in points.items()}
        self.fapu = dict(_core.fapu_from_points(positions))
        self.rig = build_rig(cap.vertices, cap.polygons, points)
        self.coded = coded_faps(_core.fap_table(), cap.points)
        index = {n: i for i, n in enumerate(cap.names)}
        self.target = {a: sum(cap.displacements[index[k]] for k in kit)
                       for a, kit in CAPTURED.items() if all(k in index for k in kit)}

    def error(self, shape, faps):
        V = self.capture.vertices[:FACE_VERTICES]
        self.rig.evaluate(np.zeros(len(faps)))  # every shape is solved from the neutral face
        model = self.rig.evaluate(np.asarray(faps, float))["skin"][:FACE_VERTICES] - V
        return relative_error(model, self.target[shape][:FACE_VERTICES])

    def coded_values(self, shape):
        """(68,) the FAP values read off the capture's feature points."""
        return fap_values(self.coded, self.capture.point_positions(self.target[shape]), self.fapu)


def check_table(data_dir):
    """The report: per shape the table's error and the coded reference's, and their medians."""
    checker = Checker(data_dir)
    shapes = []
    for name in CAPTURED:
        if name not in checker.target:
            continue
        shapes.append({"name": name, "captured": list(CAPTURED[name]),
                       "table": checker.error(name, table.fap_vector(name)),
                       "coded": checker.error(name, checker.coded_values(name))})
    return {
        "data": str(data_dir),
        "face_vertices": FACE_VERTICES,
        "fapu": checker.fapu,
        "shapes": shapes,
        "median": {k: statistics.median(s[k] for s in shapes) for k in ("table", "coded")},
    }
