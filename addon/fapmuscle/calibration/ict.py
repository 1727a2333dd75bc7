"""ICT-FaceKit's captures as a fit's rig and targets: the realism benchmark's rig (the kit's
head, its feature points kept, the others fitted around them) and its dev shapes, measured over
the same face area, so a fit's "before" is the benchmark's figure."""

import numpy as np

from ..realism.benchmark import coding_points, rig_points
from ..realism.capture import FACE_VERTICES, load_capture
from ..rigging import build_rig
from .rig_model import RigModel


def default_regions():
    from ..core import _core

    return _core.RigSettings().to_dict()["regions"]


def ict_model(data_dir, regions=None):
    """(RigModel, [(shape name, (F, 3) displacement)]) of the kit's head and its dev shapes."""
    capture = load_capture(data_dir)
    points = rig_points(capture)
    V, polys = capture.vertices, capture.polygons

    def build(regs):
        return build_rig(V, polys, points, settings={"regions": regs})

    model = RigModel(rest=V, face=np.arange(FACE_VERTICES), points=coding_points(capture, points),
                     regions=regions or default_regions(), build=build)
    targets = [(name, d[:FACE_VERTICES]) for name, d in zip(capture.names, capture.displacements)]
    return model, targets
