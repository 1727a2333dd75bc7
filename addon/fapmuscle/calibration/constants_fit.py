"""The per-region constants that reproduce the targets best: bounded least squares on
Parameters, its Jacobian by finite differences (one rig build per constant, the expensive part:
the skin's system is factored again), and a prior that keeps constants the targets say little
about near the values they started from.

The FAP values are held, but a target whose FAPs are free (fitted to it) is measured after the
best change of its FAPs to first order: its residual projected off its FAP Jacobian's columns.
Without that, FAPs fitted first would soak up what the constants should explain, and alternating
the two would stall (variable projection, with the Jacobians of the starting rig)."""

import numpy as np

from .least_squares import minimise
from .measure import scaled_residual
from .parameters import Parameters

PRIOR_WEIGHT = 0.02  # residual per unit of the parameter vector (a factor of e on a spring)
DIFF_STEP = 0.1  # finite-difference step, in units of the parameter vector
SCREEN_FRACTION = 0.02  # constants moving the targets less than this of the most are held
ITERATIONS = 2
REL_TOL = 1e-3


class ConstantsFit:
    """model: RigModel; targets: [(F, 3) displacements]; faps: [(NUM_FAPS,)] per target;
    free: per target None (its FAPs held) or the Jacobian of its residual in its FAPs."""

    def __init__(self, model, targets, faps, free=None, agree=False):
        self.model, self.targets, self.faps = model, targets, faps
        self.agree = agree  # steps no target's cost rises along (least_squares' groups)
        self.Q = [None if J is None else np.linalg.qr(J)[0] for J in free or [None] * len(faps)]
        self.builds = 0

    def residual(self, params, x):
        """Generator: one rig build and one pose per target, returning the stacked residuals
        (with the prior's rows)."""
        rig = self.model.build(params.regions(x))
        self.builds += 1
        yield
        parts = []
        for d, faps, Q in zip(self.targets, self.faps, self.Q):
            r = scaled_residual(self.model.displacement(rig, faps), d)
            parts.append(r if Q is None else r - Q @ (Q.T @ r))
        parts.append(PRIOR_WEIGHT * (x - params.vector()))
        return np.concatenate(parts)

    def _groups(self):
        """The residual's rows of each target (the prior's rows, last, are no target's)."""
        ends = np.cumsum([0] + [3 * len(d) for d in self.targets])
        return [slice(a, b) for a, b in zip(ends[:-1], ends[1:])]

    def _steps(self, params, x):
        """(P,) each entry's finite-difference step, away from the bound it is at."""
        _, hi = params.bounds()
        return np.where(x + DIFF_STEP <= hi, DIFF_STEP, -DIFF_STEP)

    def _column(self, params, x, r, step):
        rs = yield from self.residual(params, x + step)
        return (rs - r) / DIFF_STEP

    def jacobian(self, params, x, r):
        h = self._steps(params, x)
        cols = []
        for j in range(len(x)):
            step = np.zeros_like(x)
            step[j] = h[j]
            col = yield from self._column(params, x, r, step)
            cols.append(col * np.sign(h[j]))
        return np.column_stack(cols)

    def _moving(self, norms):
        return np.nonzero(norms >= SCREEN_FRACTION * norms.max())[0] if norms.max() > 0 else []

    def _keys_seen(self, params, x, r):
        """Generator: the keys whose change in every region at once moves the targets (one
        build per key: the regions move different vertices, so their effects add up in norm
        rather than cancel, and a key no region needs is dropped at that cost)."""
        keys = sorted({k for _, k in params.entries})
        h, rows = self._steps(params, x), len(r) - len(params)
        norms = []
        for key in keys:
            step = np.array([h[j] if k == key else 0.0 for j, (_, k) in enumerate(params.entries)])
            col = yield from self._column(params, x, r, step)
            norms.append(np.linalg.norm(col[:rows]))
        return {keys[i] for i in self._moving(np.array(norms))}

    def fit(self, params, screen=True):
        """Generator returning the fitted {region: {key: value}} and the entries fitted. With
        `screen`, the keys no region needs are dropped first, then the entries (per region) the
        targets hardly see; the screening's Jacobian serves as the first one of the fit."""
        first = []
        if screen:
            x0 = params.vector()
            r0 = yield from self.residual(params, x0)
            keys = yield from self._keys_seen(params, x0, r0)
            if not keys:
                return params.base, []
            data = r0[:len(r0) - len(x0)]
            params = Parameters([e for e in params.entries if e[1] in keys], params.base)
            x0 = params.vector()
            r0 = np.concatenate([data, np.zeros(len(x0))])  # the prior is zero at the start
            J = yield from self.jacobian(params, x0, r0)
            rows = len(r0) - len(params)  # the prior's rows come last
            keep = self._moving(np.linalg.norm(J[:rows], axis=0))
            if not len(keep):
                return params.base, []
            params = Parameters([params.entries[k] for k in keep], params.base)
            first.append(np.vstack([J[:rows, keep], PRIOR_WEIGHT * np.eye(len(keep))]))

        def cost(x):
            return (yield from self.residual(params, x))

        def jacobian(x, r):
            if first:
                return first.pop()
            return (yield from self.jacobian(params, x, r))

        x, _ = yield from minimise(cost, jacobian, params.vector(), *params.bounds(),
                                   ITERATIONS, REL_TOL, self._groups() if self.agree else None)
        return params.regions(x), params.entries
