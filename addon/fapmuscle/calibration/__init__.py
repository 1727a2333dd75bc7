"""Fit to Shapes (no bpy): the FAP values and the per-region constants (bounds.BOUNDS) with which
a rig reproduces target shapes best. `Calibration(RigModel, targets).run()` does it; `ict_model`
gives ICT-FaceKit's head and dev shapes as a model and targets."""

from .bounds import BOUNDS
from .calibrate import Calibration
from .ict import ict_model
from .rig_model import RigModel

__all__ = ["BOUNDS", "Calibration", "RigModel", "ict_model"]
