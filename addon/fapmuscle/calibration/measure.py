"""The measure a fit minimises and reports: relative RMS error of the face area's displacement,
the realism benchmark's (realism.relative_error), with the target's displacement as the scale."""

import numpy as np

from ..realism import relative_error

__all__ = ["relative_error", "scaled_residual"]


def scaled_residual(model, target):
    """(3 F,) (model - target) / ||target||: its norm is the relative error, and stacking
    targets' residuals weighs each target equally."""
    return (np.asarray(model) - target).ravel() / np.linalg.norm(target)
