"""The FAP values that reproduce a target: first the standard's coding of its feature points'
motion (realism.coding), then bounded least squares on the low-level FAP values over the face
area, and a sweep that sets FAPs to zero where that fits better.

A FAP at zero is not sent, and that differs from a small value: the rig scales the fields of
the FAPs sent together so that each of their feature points lands where commanded
(fap_coupling.h), so sending a FAP holds its point. The response jumps where a value leaves
zero, so the least squares moves only the FAPs sent (its Jacobian by finite differences, away
from zero), and the sweep tries not sending each."""

import numpy as np

from ..fap_names import TABLE
from ..realism.coding import coded_faps, fap_values
from .least_squares import minimise
from .measure import scaled_residual

SKIPPED_GROUPS = (1, 7)  # visemes/expressions (compositions of the rest) and head rotation
DIFF_FRACTION = 0.01  # finite-difference step: this fraction of the FAP range's larger end
ITERATIONS, ITERATIONS_AFTER_SWEEP = 3, 2
REL_TOL = 1e-3


def fitted_numbers(rig):
    """The low-level FAPs a fit may move: all the rig supports, but the head's rotation (a pose,
    not a deformation of the face)."""
    unsupported = set(dict(rig.unsupported_faps))
    return [f["number"] for f in TABLE
            if f["group"] not in SKIPPED_GROUPS and f["number"] not in unsupported]


def coded_start(model, rig, displacement):
    """(NUM_FAPS,) the standard's coding of the target's feature-point motion (unclipped: the
    realism benchmark's input)."""
    faps = coded_faps(TABLE, model.points)
    return fap_values(faps, model.point_motion(displacement), dict(rig.fapu))


def effective(model, rig, faps):
    """`faps` as the rig applies them: a FAP that would fold the skin stops at its fold limit
    (rig.fold_limit), where pushing it further changes nothing, so a fit starts there."""
    model.displacement(rig, faps)
    out = np.array(faps, float)
    for n in rig.last_report["saturated_faps"]:
        limit = rig.fold_limit(n, bool(out[n - 1] > 0))
        if limit is not None:
            out[n - 1] = limit
    return out


class FapFit:
    """One target's FAP fit on one rig; `run(start)` is a generator returning the FAP values,
    after which `jacobian` holds the residual's Jacobian in the FAPs sent (per FAP unit)."""

    def __init__(self, model, rig, displacement):
        self.model, self.rig, self.target = model, rig, displacement
        self.numbers = [n for n in fitted_numbers(rig)]
        self.jacobian = None

    def _cost(self, faps):
        yield
        return scaled_residual(self.model.displacement(self.rig, faps), self.target)

    def _refine(self, faps, iterations):
        sent = [n for n in self.numbers if faps[n - 1] != 0]
        if not sent:
            return faps, (yield from self._cost(faps))
        idx = np.array(sent) - 1
        lo = np.array([min(TABLE[n - 1]["range"][0], faps[n - 1]) for n in sent])
        hi = np.array([max(TABLE[n - 1]["range"][1], faps[n - 1]) for n in sent])
        step = DIFF_FRACTION * np.maximum(np.abs(lo), np.abs(hi))

        def values(x):
            f = faps.copy()
            f[idx] = x
            return f

        def cost(x):
            return (yield from self._cost(values(x)))

        def jacobian(x, r):
            cols = []
            for j in range(len(x)):
                h = step[j] if x[j] > 0 else -step[j]  # away from zero: the value stays sent
                if not lo[j] <= x[j] + h <= hi[j]:
                    h = -h
                xj = x.copy()
                xj[j] += h
                rj = yield from cost(xj)
                cols.append((rj - r) / h)
            self.jacobian = np.column_stack(cols)
            return self.jacobian

        x, r = yield from minimise(cost, jacobian, faps[idx], lo, hi, iterations, REL_TOL)
        return values(x), r

    def _sweep(self, faps, r):
        """Try not sending each FAP sent, the smallest first; keep what fits better."""
        for n in sorted((n for n in self.numbers if faps[n - 1] != 0),
                        key=lambda n: abs(faps[n - 1])):
            trial = faps.copy()
            trial[n - 1] = 0.0
            rt = yield from self._cost(trial)
            if rt @ rt < r @ r:
                faps, r = trial, rt
        return faps, r

    def run(self, start):
        """Generator: the FAP values fitted from `start`."""
        faps = effective(self.model, self.rig, start)
        faps, r = yield from self._refine(faps, ITERATIONS)
        faps, r = yield from self._sweep(faps, r)
        faps, _ = yield from self._refine(faps, ITERATIONS_AFTER_SWEEP)
        return faps
