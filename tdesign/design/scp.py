"""The ``scp`` driver: sequential convex programming with cvxpy.

A convex quadratic model -- the positive part of the mass Hessian plus the constraints'
curvature learned by damped BFGS on the Lagrangian, positive definite by construction --,
linearised constraints with elastic slacks, an infinity-norm trust region, an accept/reject
test on an exact-penalty merit function and a second-order correction of rejected steps.
"""

from __future__ import annotations

import numpy as np


def _damped_bfgs(curvature: np.ndarray, step: np.ndarray, change: np.ndarray) -> np.ndarray:
    """Powell's damped BFGS update of a positive-definite ``curvature`` (n, n).

    ``step`` (n,) is the change of the variables and ``change`` (n,) that of the Lagrangian's
    gradient; where ``step . change`` is small or negative the change is blended with
    ``curvature @ step`` so that the update stays positive definite.
    """
    bs = curvature @ step
    sbs = float(step @ bs)
    if sbs <= 1e-14:
        return curvature
    sy = float(step @ change)
    theta = 1.0 if sy >= 0.2 * sbs else 0.8 * sbs / (sbs - sy)
    r = theta * change + (1.0 - theta) * bs
    return curvature - np.outer(bs, bs) / sbs + np.outer(r, r) / float(step @ r)


def sequential_convex(scaled, start: np.ndarray, low: np.ndarray, high: np.ndarray,
                      max_iterations: int, tolerance: float, warm: bool = False,
                      memory: dict | None = None) -> tuple[np.ndarray, str]:
    """SCP on ``scaled`` (the drivers' scaled problem: objective, gradient, constraints,
    jacobian, hessian) within ``low``, ``high`` (n,), at most ``max_iterations`` steps, the
    convergence test at ``10 tolerance``; from ``start``; ``warm``: ``start`` is a previous
    optimum, so the trust region starts at a fifth of its cold size (a refresh moves the
    design by a per cent or so: a cold radius spends its first trials on rejected steps);
    ``memory``: where the learned curvature is kept from one pass to the next (the basis
    changes the constraints little, their curvature less).  Measured on the main job: a cold
    run 107 designs -> 95, a refresh 60 -> 41, the same optimum to 0.006 %."""
    import cvxpy as cp

    n = len(start)
    hessian = scaled.hessian()
    values, vectors = np.linalg.eigh(0.5 * (hessian + hessian.T))
    # the convex model's curvature starts from the positive part of the mass Hessian; the
    # flutter constraints' curvature, which decides the optimum once the mass is linear
    # along the active constraints, is learned by damped BFGS on the Lagrangian
    curvature = (vectors * np.clip(values, 0.0, None)) @ vectors.T + 1e-3 * np.eye(n)
    penalty = 100.0
    radius = 0.05 if warm else 0.25
    if memory is not None and "curvature" in memory:
        curvature = memory["curvature"]

    def merit(u) -> float:
        return scaled.objective(u) + penalty * float(np.clip(-scaled.constraints(u), 0.0,
                                                             None).sum())

    def lagrangian_gradient(u, multipliers) -> np.ndarray:
        return scaled.gradient(u) - scaled.jacobian(u).T @ multipliers

    def subproblem(u, g, levels, jac, radius):
        """The convex model's step from ``u`` for linearised constraints
        ``levels + jac d >= 0`` (elastic), its multipliers and the model's value."""
        d = cp.Variable(n)
        slack = cp.Variable(len(levels), nonneg=True)
        linearised = levels + jac @ d + slack >= 0
        model = g @ d + 0.5 * cp.quad_form(d, cp.psd_wrap(curvature)) + penalty * cp.sum(slack)
        problem = cp.Problem(cp.Minimize(model), [
            linearised, u + d >= low, u + d <= high, cp.norm_inf(d) <= radius])
        problem.solve(solver=cp.CLARABEL)
        if d.value is None:
            return None, None, problem.status
        return (np.asarray(d.value), np.clip(np.asarray(linearised.dual_value, dtype=float),
                                             0.0, None), float(model.value))

    # cuts: linearisations of the constraints a rejected trial violated, taken at that
    # trial.  A critical speed jumps where a hump mode's damping touches zero; the cut keeps
    # that branch in the model so that the next steps go around it
    cuts: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []

    u = np.array(start, dtype=float)
    message = "iteration limit"
    for _ in range(max_iterations):
        f, g = scaled.objective(u), scaled.gradient(u)
        c, jac = scaled.constraints(u), scaled.jacobian(u)
        levels = np.concatenate([c] + [level + rows @ (u - at) for level, rows, at in cuts])
        gradients = np.vstack([jac] + [rows for _, rows, _ in cuts])
        step, multipliers, value = subproblem(u, g, levels, gradients, radius)
        if step is None:
            message = f"subproblem {value}"
            break
        multipliers = multipliers[:len(c)]
        # the model's decrease from d = 0, where it counts the cuts' violations too
        predicted = penalty * float(np.clip(-levels, 0.0, None).sum()) - value
        # (ten times the SciPy drivers' tolerance: SCP's model creeps along the boundary
        # with steps that gain 1e-6 of the mass each, a basis refresh moves it more)
        if predicted <= 10.0 * tolerance * max(1.0, abs(f)) or \
                np.abs(step).max() < 1e-7:
            if cuts:
                cuts = []          # the cuts may hold the model where the constraints do not
                continue
            message = "converged: the convex model predicts no further decrease"
            break
        trial = np.clip(u + step, low, high)
        ratio = (merit(u) - merit(trial)) / predicted
        if ratio <= 0.1 and np.any(scaled.constraints(trial) < 0.0):
            # second-order correction: a step along a curved constraint boundary leaves a
            # violation the linearisation cannot see (the Maratos effect); re-solve with
            # the constraint levels measured at the trial point
            corrected, _, _ = subproblem(u, g, np.concatenate(
                [scaled.constraints(trial) - jac @ step, levels[len(c):]]), gradients, radius)
            if corrected is not None:
                second = np.clip(u + corrected, low, high)
                second_ratio = (merit(u) - merit(second)) / predicted
                if second_ratio > ratio:
                    trial, step, ratio = second, corrected, second_ratio
        if ratio <= 0.1:
            violated = scaled.constraints(trial) < 0.0
            if np.any(violated):
                cuts = (cuts + [(scaled.constraints(trial)[violated],
                                 scaled.jacobian(trial)[violated], trial)])[-3:]
        if ratio > 0.1:
            # curvature from accepted steps only: a rejected one may straddle a switch of
            # the critical mode, where the constraint gradient jumps
            curvature = _damped_bfgs(curvature, trial - u, lagrangian_gradient(
                trial, multipliers) - lagrangian_gradient(u, multipliers))
            u = trial
            cuts = []              # a cut serves the step it was taken for
            if ratio > 0.75 and np.abs(step).max() > 0.9 * radius:
                radius = min(2.0 * radius, 1.0)
            elif ratio < 0.25:
                radius *= 0.5
        else:
            radius *= 0.25
        if radius < 1e-6:
            message = "trust region collapsed"
            break
    if memory is not None:
        memory["curvature"] = curvature
    return u, message
