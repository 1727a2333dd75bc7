"""Fit to Shapes: the FAP values of each target and the per-region constants that reproduce the
targets best. `Calibration(model, targets).run()` is a generator yielding progress (fraction
done, what it is doing) after every rig evaluation or build, so a caller can show it and stop
between any two; `.result` holds the report when it has run to the end.

Rounds: FAPs fitted with the rig's constants; then ROUNDS times the constants fitted with those
FAPs held (and, with OBJECTIVE "both", the standard's coding of each target too, so that the
constants also serve a rig driven by coded feature-point motion, as the realism benchmark
drives it), taken only as far as no target gets worse (target_guard), and the FAPs fitted again
with the new constants."""

import functools
import math
import time

from .. import realism
from ..errors import FapmuscleError
from .bounds import BOUNDS, KEYS, clip
from .constants_fit import ConstantsFit
from .fap_fit import FapFit, coded_start, fitted_numbers
from .parameters import Parameters
from .target_guard import SHARES, agreed

ROUNDS = 1  # each round fits the constants and every target's FAPs again: one keeps ICT to minutes
OBJECTIVES = ("fitted", "coded", "both")
OBJECTIVE = "both"
FAP_DIGITS = 1  # FAP values in the report, rounded


def _total(errors):
    return sum(e * e for e in errors)


def _clipped(regions):
    return {r: {k: clip(k, v[k]) for k in KEYS} for r, v in regions.items()}


class Calibration:
    """model: RigModel; targets: [(name, (F, 3) displacement of the face area)]; regions: the
    regions whose constants may change (default all the rig has); guard: take constants only as
    far as no target gets worse (else the fit may trade one target's error for the others')."""

    def __init__(self, model, targets, regions=None, objective=OBJECTIVE, rounds=ROUNDS,
                 guard=True):
        if not targets:
            raise FapmuscleError("no target shapes to fit")
        if objective not in OBJECTIVES:
            raise FapmuscleError(f"objective {objective!r}: use one of {', '.join(OBJECTIVES)}")
        names = [n for n, _ in targets]
        if len(set(names)) != len(names):
            raise FapmuscleError(f"target names repeat: {names}")
        self.model, self.targets = model, targets
        self.region_names = list(regions or model.regions)
        self.objective, self.rounds, self.guard = objective, rounds, guard
        self.result = None
        self._done, self._total, self._stage = 0, 1, ""

    # ------------------------------------------------------------ progress
    def _plan(self, faps):
        n, p = len(self.targets), len(self.region_names) * len(KEYS)
        fap_stage = 5 * n * faps  # per target up to five Jacobians and a sweep, most FAPs sent
        const_stage = 1 + len(KEYS) + p + 8 + len(SHARES)  # screenings, steps' trials, guard
        self._total = 2 * n + fap_stage * (self.rounds + 1) + const_stage * self.rounds

    def _run(self, stage, gen):
        """Drive the generator `gen`, yielding progress once per step it takes; its value."""
        self._stage = stage
        while True:
            try:
                next(gen)
            except StopIteration as stop:
                return stop.value
            self._done += 1
            yield min(self._done / self._total, 0.99), stage

    # ------------------------------------------------------------ the fit
    def _errors(self, rig, faps):
        return [realism.relative_error(self.model.displacement(rig, f), d)
                for (_, d), f in zip(self.targets, faps)]

    def _fap_fits(self, rig, starts, label=None):
        """Generator returning the FAP values of each target and their Jacobians; with a
        `label`, each target's fit is a stage of the progress shown."""
        faps, jacobians = [], []
        for (name, d), s in zip(self.targets, starts):
            fit = FapFit(self.model, rig, d)
            run = fit.run(s)
            if label:
                run = self._run(f"{label}: FAP values of {name}", run)
            faps.append((yield from run))
            jacobians.append(fit.jacobian)
        return faps, jacobians

    def run(self):
        t0 = time.perf_counter()
        model = self.model
        self._stage = "building the rig"
        rig = model.build(model.regions)
        self._plan(len(fitted_numbers(rig)))
        yield 0.0, self._stage
        coded = [coded_start(model, rig, d) for _, d in self.targets]
        before = self._errors(rig, coded)
        faps, jacobians = yield from self._fap_fits(rig, coded, "the rig's constants")
        faps_only = self._errors(rig, faps)
        regions, entries = _clipped(model.regions), [(r, k) for r in self.region_names
                                                      for k in KEYS]
        best = (_total(faps_only), model.regions, faps, faps_only, [], rig)
        shares = []
        for i in range(self.rounds):
            label = f"round {i + 1} of {self.rounds}"
            job = ConstantsFit(model, *self._objective_terms(coded, faps, jacobians),
                               agree=self.guard)
            proposed, fitted = yield from self._run(
                f"{label}: region constants", job.fit(Parameters(entries, regions), i == 0))
            if not fitted:
                break
            entries = fitted  # later rounds refit what the first one found to matter
            params = Parameters(fitted, regions)
            limits = (before, faps_only) if self.guard else ([math.inf] * len(before),) * 2
            accept = functools.partial(self._no_target_worse, coded, faps, *limits)
            regions, rig, share, found = yield from self._run(
                f"{label}: no target worse",
                agreed(model, params, params.vector(proposed), accept))
            shares.append(share)
            if not share:
                break
            faps, jacobians, after = found
            if _total(after) < best[0]:  # a round that fits worse is not kept
                best = (_total(after), regions, faps, after, fitted, rig)
        _, regions, faps, after, fitted, rig = best
        coded_after = self._errors(rig, coded)
        self.result = {
            "targets": [self._target_report(*row) for row in
                        zip(self.targets, before, faps_only, after, coded_after, faps)],
            "regions": regions,
            "fitted": sorted({f"{r}.{k}" for r, k in fitted}),
            "shares": shares,  # of each round's proposed change that every target agreed to
            "bounds": {k: list(v) for k, v in BOUNDS.items()},
            "objective": self.objective,
            "guard": self.guard,
            "seconds": round(time.perf_counter() - t0, 1),
        }
        yield 1.0, "done"

    def _no_target_worse(self, coded, faps, coded_limits, fitted_limits, rig):
        """Generator: (FAP values, their Jacobians, errors) fitted again on `rig` when no
        target is worse than with the rig's constants, driven by its coding or by FAPs fitted
        to it; else None."""
        if any(e > lim for e, lim in zip(self._errors(rig, coded), coded_limits)):
            return None
        faps, jacobians = yield from self._fap_fits(rig, faps)  # progress: the guard's
        after = self._errors(rig, faps)
        if any(e > lim for e, lim in zip(after, fitted_limits)):
            return None
        return faps, jacobians, after

    def _objective_terms(self, coded, faps, jacobians):
        """(targets, their FAP values, their FAP Jacobians where the FAPs are free)."""
        d, n = [t for _, t in self.targets], len(self.targets)
        if self.objective == "fitted":
            return d, faps, jacobians
        if self.objective == "coded":
            return d, coded, [None] * n
        return d + d, faps + coded, jacobians + [None] * n

    @staticmethod
    def _target_report(target, before, faps_only, after, coded_after, faps):
        return {"name": target[0], "before": before, "faps_fitted": faps_only, "after": after,
                "coded_after": coded_after,
                "faps": {int(i + 1): round(float(v), FAP_DIGITS) for i, v in enumerate(faps)
                         if round(float(v), FAP_DIGITS)}}

