"""Bounded Levenberg-Marquardt, written as generators so that a caller (the command line, a
modal operator) sees progress between the expensive evaluations and can stop at any of them:
`x, r = yield from minimise(...)` passes on what `cost` and `jacobian` yield.

With `groups` (slices of the residual, one per target), every step is one that no group's cost
rises along: its linearised cost is held by constraint, and a trial that raises any group's
actual cost is refused like one that raises the total."""

import numpy as np
from scipy.linalg import cho_factor, solve_triangular
from scipy.optimize import lsq_linear, minimize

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


def agreed_step(JtJ, Jtr, J, r, groups, x, lo, hi, damping):
    """bounded_step, with no group's linearised cost rising: |r_g + J_g d|^2 <= |r_g|^2, i.e.
    2 r_g.J_g d + |J_g d|^2 <= 0 (convex), each group g a slice of the rows."""
    step = bounded_step(JtJ, Jtr, x, lo, hi, damping)
    terms = [(J[g].T @ r[g], J[g].T @ J[g]) for g in groups]
    if all(2 * a @ step + step @ B @ step <= 0 for a, B in terms):
        return step
    H = JtJ + damping * np.diag(np.maximum(np.diag(JtJ), 1e-12 * np.diag(JtJ).max()))
    cons = [{"type": "ineq", "fun": lambda d, a=a, B=B: -(2 * a @ d + d @ B @ d),
             "jac": lambda d, a=a, B=B: -(2 * a + 2 * B @ d)} for a, B in terms]
    res = minimize(lambda d: 0.5 * d @ H @ d + Jtr @ d, np.zeros_like(x),
                   jac=lambda d: H @ d + Jtr, bounds=list(zip(lo - x, hi - x)),
                   constraints=cons, method="SLSQP")
    return res.x if res.success else np.zeros_like(x)


def _costs(r, groups):
    return [r[g] @ r[g] for g in groups]


def minimise(cost, jacobian, x, lo, hi, iterations, rel_tol, groups=None):
    """Minimise |cost(x)|^2 over lo <= x <= hi. cost(x) and jacobian(x, r) are generators that
    return the residual and its Jacobian. Stops after `iterations` Jacobians, when no damped
    step lowers the cost (and, with `groups`, raises no group's), or when one lowers it by
    less than rel_tol of itself."""
    x = np.clip(np.asarray(x, float), lo, hi)
    r = yield from cost(x)
    damping = START_DAMPING
    for _ in range(iterations):
        J = yield from jacobian(x, r)
        JtJ, Jtr = J.T @ J, J.T @ r
        if not np.any(JtJ):
            break
        old, old_groups = r @ r, _costs(r, groups or [])
        for _ in range(MAX_TRIALS):
            step = (agreed_step(JtJ, Jtr, J, r, groups, x, lo, hi, damping) if groups
                    else bounded_step(JtJ, Jtr, x, lo, hi, damping))
            if np.linalg.norm(step) < SMALLEST_STEP:
                return x, r
            trial = np.clip(x + step, lo, hi)
            rt = yield from cost(trial)
            if rt @ rt < old and all(
                    c <= o for c, o in zip(_costs(rt, groups or []), old_groups)):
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
