"""Bounded Levenberg-Marquardt, written as generators so that a caller (the command line, a
modal operator) sees progress between the expensive evaluations and can stop at any of them:
`x, r = yield from minimise(...)` passes on what `cost` and `jacobian` yield."""

import numpy as np
from scipy.linalg import cho_factor, solve_triangular
from scipy.optimize import lsq_linear

START_DAMPING = 1e-3  # of the Gauss-Newton matrix's diagonal
DAMPING_UP, DAMPING_DOWN = 10.0, 3.0
MAX_TRIALS = 4  # damped steps tried before an iteration gives up
SMALLEST_STEP = 1e-6


def bounded_step(JtJ, Jtr, x, lo, hi, damping):
    """argmin ||J d + r||^2 + damping sum(diag(JtJ) d^2) with lo <= x + d <= hi, from the normal
    equations: JtJ + damping D = U^T U turns it into the bounded problem ||U d - b||."""
    diag = np.maximum(np.diag(JtJ), 1e-12 * max(np.diag(JtJ).max(), 1e-300))
    U, _ = cho_factor(JtJ + damping * np.diag(diag), lower=False)
    U = np.triu(U)
    b = solve_triangular(U.T, -Jtr, lower=True)
    return lsq_linear(U, b, bounds=(lo - x, hi - x), method="bvls").x


def minimise(cost, jacobian, x, lo, hi, iterations, rel_tol):
    """Minimise |cost(x)|^2 over lo <= x <= hi. cost(x) and jacobian(x, r) are generators that
    return the residual and its Jacobian. Stops after `iterations` Jacobians, when no damped
    step lowers the cost, or when one lowers it by less than rel_tol of itself."""
    x = np.clip(np.asarray(x, float), lo, hi)
    r = yield from cost(x)
    damping = START_DAMPING
    for _ in range(iterations):
        J = yield from jacobian(x, r)
        JtJ, Jtr = J.T @ J, J.T @ r
        if not np.any(JtJ):
            break
        old = r @ r
        for _ in range(MAX_TRIALS):
            step = bounded_step(JtJ, Jtr, x, lo, hi, damping)
            if np.linalg.norm(step) < SMALLEST_STEP:
                return x, r
            trial = np.clip(x + step, lo, hi)
            rt = yield from cost(trial)
            if rt @ rt < old:
                x, r, damping = trial, rt, damping / DAMPING_DOWN
                break
            damping *= DAMPING_UP
        else:
            break
        if old - r @ r < rel_tol * old:
            break
    return x, r


def drive(gen):
    """Run one of these generators to its end, without progress; its return value."""
    while True:
        try:
            next(gen)
        except StopIteration as stop:
            return stop.value
