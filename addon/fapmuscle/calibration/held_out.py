"""Leave-one-out on a set of targets: fitted on all but one, is the one left out reproduced at
least as well as with the constants the fit started from? Measured both ways a rig is driven:
the standard's coding of the target's feature-point motion (the realism benchmark), and FAP
values fitted to the target."""

from ..realism import relative_error
from .calibrate import Calibration
from .fap_fit import FapFit, coded_start
from .least_squares import drive


def held_out_errors(model, regions, target):
    """{"coded": error, "fitted": error} of one target on the rig with `regions`."""
    rig = model.build(regions)
    coded = coded_start(model, rig, target)
    faps = drive(FapFit(model, rig, target).run(coded))
    return {"coded": relative_error(model.displacement(rig, coded), target),
            "fitted": relative_error(model.displacement(rig, faps), target)}


def fold(model, targets, i, guard=True):
    """Target i left out: {name, defaults: {coded, fitted}, fitted: {coded, fitted}, regions}."""
    name, target = targets[i]
    cal = Calibration(model, targets[:i] + targets[i + 1:], guard=guard)
    drive(iter(cal.run()))
    regions = cal.result["regions"]
    return {"name": name, "defaults": held_out_errors(model, model.regions, target),
            "fitted": held_out_errors(model, regions, target), "regions": regions,
            "seconds": cal.result["seconds"]}
