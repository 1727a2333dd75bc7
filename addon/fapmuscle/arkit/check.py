"""The ARKit table against captured shapes (no bpy): ICT-FaceKit's head, rigged with the kit's
feature points, posed by each table shape that has a captured counterpart, scored with the
realism measure (relative RMS error over the face area). Beside it, the rig posed by the FAP
values coded from the capture itself (the realism benchmark's model): what this rig reaches
when the FAPs are read off the capture, so the table's part of the error shows."""

import statistics

import numpy as np

from ..errors import FapmuscleError
from ..realism.benchmark import model_displacement, relative_error, rigged_capture
from ..realism.capture import FACE_VERTICES
from ..realism.coding import fap_values
from . import table

KIT_SIDES = {"Left": "_L", "Right": "_R"}  # the kit's suffixes; its _L is the face's left


def captured(kit_names):
    """{ARKit shape: the kit's shapes whose displacements sum to it}: the same name, or the
    name's side as the kit's suffix (mouthSmileLeft <- mouthSmile_L). A shape ARKit gives whole
    that the kit splits in halves (browInnerUp <- browInnerUp_L + browInnerUp_R) is their sum:
    the kit's shapes are linear."""
    kit = set(kit_names)
    out = {}
    for name in table.NAMES:
        side = next((s for s in KIT_SIDES if name.endswith(s)), None)
        base = name[:-len(side)] if side else name
        if name in kit:
            out[name] = (name,)
        elif side and base + KIT_SIDES[side] in kit:
            out[name] = (base + KIT_SIDES[side],)
        elif not side and all(base + s in kit for s in KIT_SIDES.values()):
            out[name] = tuple(base + s for s in KIT_SIDES.values())
    return out


class Checker:
    """ICT's head rigged once; `error(shape, faps)` scores a (68,) FAP vector against the
    capture of `shape` (an ARKit name in `sources`)."""

    def __init__(self, data_dir):
        self.capture, self.rig, self.coded, self.fapu = rigged_capture(data_dir)
        cap = self.capture
        index = {n: i for i, n in enumerate(cap.names)}
        self.sources = captured(cap.names)
        if not self.sources:
            raise FapmuscleError(f"{data_dir}: none of the captured shapes ({', '.join(cap.names)})"
                                 " is an ARKit shape (ARKit's names, or with the kit's _L/_R)")
        self.target = {a: sum(cap.displacements[index[k]] for k in kit)
                       for a, kit in self.sources.items()}

    def error(self, shape, faps):
        model = model_displacement(self.rig, self.capture, np.asarray(faps, float))
        return relative_error(model, self.target[shape][:FACE_VERTICES])

    def coded_values(self, shape):
        """(68,) the FAP values read off the capture's feature points."""
        return fap_values(self.coded, self.capture.point_positions(self.target[shape]), self.fapu)


def check_table(data_dir):
    """The report: per shape the table's error and the coded reference's, and their medians."""
    checker = Checker(data_dir)
    shapes = []
    for name, kit in checker.sources.items():
        shapes.append({"name": name, "captured": list(kit),
                       "table": checker.error(name, table.fap_vector(name)),
                       "coded": checker.error(name, checker.coded_values(name))})
    return {
        "data": str(data_dir),
        "face_vertices": FACE_VERTICES,
        "fapu": checker.fapu,
        "shapes": shapes,
        "median": {k: statistics.median(s[k] for s in shapes) for k in ("table", "coded")},
    }
