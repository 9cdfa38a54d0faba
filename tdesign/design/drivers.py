"""Optimisation drivers for a :class:`~.problem.SizingProblem`.

Every driver works on the scaled variables ``u = (x - lower) / (upper - lower)`` in [0, 1],
minimises ``mass / mass_0`` subject to the normalised critical-speed constraints
``c(u) = V / V_req - 1 >= 0`` with their exact Jacobian, and records every design it
evaluates:

* ``slsqp`` and ``trust-constr``: :func:`scipy.optimize.minimize` (the exact mass Hessian,
  which is constant, goes to ``trust-constr``);
* ``ipopt``: CasADi's IPOPT; the mass is written in CasADi symbols (it is exactly quadratic in
  the variables: the mass of a rectangle is ``rho L w h``) and the constraints enter through a
  :class:`casadi.Callback` that supplies their Jacobian;
* ``scp``: sequential convex programming with cvxpy: a convex quadratic model (the positive
  part of the mass Hessian plus the constraints' curvature learned by damped BFGS on the
  Lagrangian, positive definite by construction), linearised constraints with elastic slacks,
  an infinity-norm trust region, an accept/reject test on an exact-penalty merit function and a
  second-order correction of rejected steps.

The problem's Ritz basis is refreshed at each driver's optimum and the driver restarted there
until the mass and the critical speeds settle (``basis updates``); the final design is always
evaluated on its own modes.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from .parameters import mass_hessian
from .problem import DesignEvaluation, SizingProblem
from .scp import sequential_convex

DRIVERS = ("slsqp", "trust-constr", "ipopt", "scp")
FEASIBILITY = 1e-4      # a constraint counts as met at V >= (1 - 1e-4) V_req
BUFFER = 1e-3           # drivers aim at V >= (1 + 1e-3) V_req: a basis refresh moves V by ~5e-4
ACTIVE = 2 * BUFFER     # a constraint within this of V_req at the optimum counts as active
# an SLSQP pass ends once this many designs in a row are feasible with masses within
# SETTLE_MASS of each other: its line search is then shrinking onto its iterate through
# the round-off of the critical speeds (the deformed geometry's matched point is converged to
# 1e-4), which SLSQP itself takes for a failed search and repeats after a reset
SETTLE = 4
SETTLE_MASS = 1e-5


@dataclass(frozen=True)
class DriverSettings:
    max_iterations: int = 60
    tolerance: float = 1e-6
    basis_updates: int = 12
    basis_tolerance: float = 2e-3     # relative mass change that ends the basis updates
    move_limit: float = 0.25          # of each variable's range, per basis
    stall: int = 25                   # SLSQP passes end after this many designs without a
    #                                   lighter feasible one (a driver cycling on a kink)


@dataclass
class DriverResult:
    """Outcome of one driver.

    Attributes
    ----------
    driver : its name; values : (n,) the final design; evaluation : on its own modes;
    feasible : every constraint met within ``FEASIBILITY``; message : one line;
    history : one dict per evaluated design (``evaluation``, ``basis``, ``mass_kg``,
    ``violation``, ``values``); basis_updates : how many times the basis was refreshed;
    start : the design it started from, evaluated on its own modes.
    converged, stopped : whether the driver ended on its own test (feasible inside the move
    limits, or the mass settled over basis refreshes) and, in words, why it stopped.
    """

    driver: str
    values: np.ndarray
    evaluation: DesignEvaluation
    feasible: bool
    message: str
    history: list = field(default_factory=list)
    basis_updates: int = 0
    start: DesignEvaluation | None = None
    converged: bool = False
    stopped: str = ""

    @property
    def binding_points(self) -> list[int]:
        """Envelope points whose constraint is active or violated at the end
        (``c <= ACTIVE``: the drivers aim at ``BUFFER`` above the requirement)."""
        return [int(i) for i in np.flatnonzero(self.evaluation.constraints <= ACTIVE)]


class _Stalled(Exception):
    """Raised inside a SciPy driver when its designs stop improving (the reason: why)."""


class _Scaled:
    """The problem on scaled variables, recording every evaluation and the lightest design it
    has seen that meets the buffered constraints (``best``: scaled (n,)); with ``stall``,
    raises :class:`_Stalled` after that many new designs without a lighter feasible one, or
    after :data:`SETTLE` feasible ones in a row whose masses agree to :data:`SETTLE_MASS`."""

    def __init__(self, problem: SizingProblem, history: list, basis: int,
                 observer: Callable[[dict], None] | None, stall: int | None = None) -> None:
        self.problem, self.history, self.basis, self.observer = problem, history, basis, observer
        self.span = problem.upper - problem.lower
        self.mass0 = problem.mass(problem.initial)
        self.stall, self.best, self.best_mass, self.since_best = stall, None, np.inf, 0
        self.settling: list[float] = []     # masses of the feasible designs in a row

    def values(self, u) -> np.ndarray:
        return self.problem.lower + np.clip(np.asarray(u, dtype=float), 0.0, 1.0) * self.span

    def scaled(self, values) -> np.ndarray:
        return (np.asarray(values, dtype=float) - self.problem.lower) / self.span

    def evaluation(self, u) -> DesignEvaluation:
        before = self.problem.evaluations
        result = self.problem.evaluate(self.values(u))
        if self.problem.evaluations > before or not self.history or not np.array_equal(
                self.history[-1]["values"], result.values.tolist()):
            entry = {"evaluation": len(self.history) + 1, "basis": self.basis,
                     "mass_kg": result.mass, "violation": result.violation,
                     "min_speed_mps": float(result.speeds.min()),
                     "values": result.values.tolist()}
            self.history.append(entry)
            if self.observer:
                self.observer(entry)
            # feasible as the driver sees it, buffer included: the design a pass that stops
            # here hands on must not lose its feasibility to the basis refresh (a design
            # inside the buffer did, and cost the deformed main job a pass)
            feasible = bool(np.all(result.constraints >= BUFFER - FEASIBILITY))
            self.settling = self.settling + [result.mass] if feasible else []
            if feasible and result.mass < self.best_mass * (1 - 1e-6):
                self.best, self.best_mass, self.since_best = self.scaled(result.values), \
                    result.mass, 0
            else:
                self.since_best += 1
                if self.stall is not None and self.best is not None and \
                        self.since_best >= self.stall:
                    raise _Stalled(f"no lighter feasible design in {self.stall} evaluations")
            recent = self.settling[-SETTLE:]
            if self.stall is not None and len(recent) == SETTLE and \
                    max(recent) - min(recent) <= SETTLE_MASS * result.mass:
                raise _Stalled(f"{SETTLE} feasible designs in a row within "
                               f"{SETTLE_MASS:g} of each other in mass")
        return result

    def objective(self, u) -> float:
        return self.evaluation(u).mass / self.mass0

    def gradient(self, u) -> np.ndarray:
        return self.evaluation(u).mass_gradient * self.span / self.mass0

    def constraints(self, u) -> np.ndarray:
        # a small buffer keeps the optimum feasible once evaluated on its own modes
        return self.evaluation(u).constraints - BUFFER

    def jacobian(self, u) -> np.ndarray:
        return self.evaluation(u).constraint_jacobian * self.span[None, :]

    def hessian(self) -> np.ndarray:
        units = self.problem.build(self.problem.initial).structure.units
        return mass_hessian(self.problem.parameters, units) * np.outer(self.span, self.span) \
            / self.mass0


def _scipy(scaled: _Scaled, start: np.ndarray, low: np.ndarray, high: np.ndarray,
           method: str, settings: DriverSettings):
    try:
        return _scipy_run(scaled, start, low, high, method, settings)
    except _Stalled as stalled:
        return np.clip(scaled.best, low, high), f"stopped: {stalled}"


def _scipy_run(scaled: _Scaled, start: np.ndarray, low: np.ndarray, high: np.ndarray,
               method: str, settings: DriverSettings):
    from scipy.optimize import Bounds, NonlinearConstraint, minimize

    if method == "SLSQP":
        result = minimize(scaled.objective, start, jac=scaled.gradient, method="SLSQP",
                          bounds=list(zip(low, high)),
                          constraints=[{"type": "ineq", "fun": scaled.constraints,
                                        "jac": scaled.jacobian}],
                          options={"maxiter": settings.max_iterations,
                                   "ftol": settings.tolerance})
    else:
        hessian = scaled.hessian()
        result = minimize(scaled.objective, start, jac=scaled.gradient,
                          hess=lambda u: hessian, method="trust-constr",
                          bounds=Bounds(low, high),
                          constraints=[NonlinearConstraint(scaled.constraints, 0.0, np.inf,
                                                           jac=scaled.jacobian)],
                          options={"maxiter": 3 * settings.max_iterations,
                                   "gtol": 10 * settings.tolerance, "xtol": 1e-8,
                                   "initial_tr_radius": 0.1,
                                   # a small barrier: the optimum sits on the constraints
                                   "initial_barrier_parameter": 1e-3,
                                   "initial_barrier_tolerance": 1e-3})
    return np.clip(result.x, low, high), str(result.message)


def _multipliers(scaled: _Scaled, u: np.ndarray, low: np.ndarray, high: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Estimates of the multipliers at ``u`` (scaled (n,)): of the bounds ``low``, ``high``
    (n,) and of the constraints (p,), in CasADi's sign convention (negative where a lower
    bound binds), from the stationarity of the Lagrangian over the constraints within 1 % of
    their requirement and the bounds ``u`` sits on, by nonnegative least squares:
    ``grad f = J_a^T lam + mu_low - mu_high``, ``lam, mu >= 0``."""
    from scipy.optimize import nnls

    gradient, jacobian = scaled.gradient(u), scaled.jacobian(u)
    constraints = scaled.constraints(u)
    # near-active: an optimum refreshed on its own modes keeps some tenths of a per cent
    active = np.flatnonzero(constraints <= 5.0 * ACTIVE)
    at_low = np.flatnonzero(u - low <= 1e-6)
    at_high = np.flatnonzero(high - u <= 1e-6)
    n = len(u)
    columns = [jacobian[active].T, np.eye(n)[:, at_low], -np.eye(n)[:, at_high]]
    lam_g = np.zeros(len(constraints))
    lam_x = np.zeros(n)
    if not (len(active) or len(at_low) or len(at_high)):
        return lam_x, lam_g         # nothing binds (and SciPy's NNLS fails on no columns)
    solution, _ = nnls(np.hstack(columns), gradient)
    lam_g[active] = -solution[:len(active)]
    lam_x[at_low] = -solution[len(active):len(active) + len(at_low)]
    lam_x[at_high] = solution[len(active) + len(at_low):]
    return lam_x, lam_g


def _ipopt(scaled: _Scaled, start: np.ndarray, low: np.ndarray, high: np.ndarray,
           settings: DriverSettings, warm: bool = False):
    """IPOPT from ``start``; ``warm``: ``start`` is a previous optimum (a pass after the
    first, a run started from another run's optimum), so IPOPT starts there with the
    multipliers of :func:`_multipliers` and a small barrier instead of pushing the design
    into the interior first (measured on the main job's refresh: 30 designs instead of 75,
    the same optimum)."""
    import casadi

    n = len(start)
    p = len(scaled.constraints(start))      # the speeds, then any damping margins

    class Jacobian(casadi.Callback):
        def __init__(self, name: str, opts: dict) -> None:
            casadi.Callback.__init__(self)
            self.construct(name, opts)

        def get_n_in(self):
            return 2

        def get_n_out(self):
            return 1

        def get_sparsity_in(self, i):
            return casadi.Sparsity.dense(n, 1) if i == 0 else casadi.Sparsity.dense(p, 1)

        def get_sparsity_out(self, i):
            return casadi.Sparsity.dense(p, n)

        def eval(self, arg):
            return [casadi.DM(scaled.jacobian(np.array(arg[0]).ravel()))]

    class Constraints(casadi.Callback):
        def __init__(self, name: str, opts: dict) -> None:
            casadi.Callback.__init__(self)
            self.construct(name, opts)

        def get_n_in(self):
            return 1

        def get_n_out(self):
            return 1

        def get_sparsity_in(self, i):
            return casadi.Sparsity.dense(n, 1)

        def get_sparsity_out(self, i):
            return casadi.Sparsity.dense(p, 1)

        def eval(self, arg):
            return [casadi.DM(scaled.constraints(np.array(arg[0]).ravel()))]

        def has_jacobian(self):
            return True

        def get_jacobian(self, name, inames, onames, opts):
            self.jacobian_callback = Jacobian(name, opts)   # kept alive with its owner
            return self.jacobian_callback

    u = casadi.MX.sym("u", n)
    # the mass, exactly quadratic in the variables, in CasADi symbols
    f0 = scaled.objective(start)
    g0 = casadi.DM(scaled.gradient(start))
    h = casadi.DM(scaled.hessian())
    step = u - casadi.DM(start)
    mass = f0 + casadi.dot(g0, step) + 0.5 * casadi.dot(step, casadi.mtimes(h, step))
    constraints = Constraints("critical_speeds", {"enable_fd": False})
    solver = casadi.nlpsol("sizing", "ipopt", {"x": u, "f": mass, "g": constraints(u)}, {
        "ipopt.hessian_approximation": "limited-memory", "ipopt.print_level": 0,
        "print_time": False, "ipopt.sb": "yes", "ipopt.tol": 10 * settings.tolerance,
        "ipopt.acceptable_tol": 1e-4, "ipopt.acceptable_iter": 3,
        "ipopt.mu_strategy": "adaptive", "ipopt.constr_viol_tol": 1e-6,
        "ipopt.max_iter": 3 * settings.max_iterations, **({} if not warm else {
            "ipopt.warm_start_init_point": "yes", "ipopt.mu_init": 1e-4,
            "ipopt.warm_start_bound_push": 1e-6, "ipopt.warm_start_mult_bound_push": 1e-6,
            "ipopt.warm_start_slack_bound_push": 1e-6})})
    multipliers = {}
    if warm:
        lam_x, lam_g = _multipliers(scaled, start, low, high)
        multipliers = {"lam_x0": lam_x, "lam_g0": lam_g}
    solution = solver(x0=start, lbx=low, ubx=high, lbg=0.0, ubg=np.inf, **multipliers)
    return np.clip(np.array(solution["x"]).ravel(), low, high), str(
        solver.stats()["return_status"])


def run_driver(problem: SizingProblem, driver: str,
               settings: DriverSettings = DriverSettings(),
               observer: Callable[[dict], None] | None = None,
               start: np.ndarray | None = None) -> DriverResult:
    """Size with ``driver`` (one of :data:`DRIVERS`), from ``start`` (n,), default the
    problem's initial design (the baseline, which also scales the mass).

    The reduced model is accurate near the design whose modes span its basis, so each pass
    runs the driver within move limits (``settings.move_limit`` of each variable's range
    around the basis design), then refreshes the basis at the pass's optimum.  The passes end
    when the optimum, evaluated on its own modes, is feasible and either inside the move
    limits (after one refresh at least) or unchanged in mass for two refreshes; a pass whose
    optimum turns out violated on its own modes halves the move limit.
    """
    if driver not in DRIVERS:
        raise ValueError(f"unknown driver {driver!r}")
    history: list = []
    span = problem.upper - problem.lower
    start_given = start is not None
    # the first basis: the modes of the design the driver starts from
    current = problem if start is None else problem.with_basis(np.asarray(start, dtype=float))
    start = ((problem.initial if start is None else np.asarray(start, dtype=float))
             - problem.lower) / span
    first = _Scaled(current, history, 0, observer).evaluation(start)
    move = settings.move_limit
    previous_mass = None
    settled_passes = 0
    message = ""
    updates = 0
    converged, stopped = False, ""
    verified = None       # the lightest pass optimum feasible on its own modes: (values, own)
    memory: dict = {}
    for update in range(settings.basis_updates + 1):
        scaled = _Scaled(current, history, update, observer,
                         settings.stall if driver == "slsqp" else None)
        low = np.clip(start - move, 0.0, 1.0)
        high = np.clip(start + move, 0.0, 1.0)
        if driver in ("slsqp", "trust-constr"):
            u, message = _scipy(scaled, start, low, high,
                                "SLSQP" if driver == "slsqp" else driver, settings)
        elif driver == "ipopt":
            u, message = _ipopt(scaled, start, low, high, settings,
                                warm=update > 0 or start_given)
        else:
            u, message = sequential_convex(scaled, start, low, high,
                                           settings.max_iterations, settings.tolerance,
                                           warm=update > 0 or start_given, memory=memory)
        values = scaled.values(u)
        current = current.with_basis(values)
        own = _Scaled(current, history, update + 1, observer).evaluation(u)
        updates = update
        if own.violation <= FEASIBILITY and (verified is None or own.mass < verified[1].mass):
            verified = (values, own)
        at_limit = bool(np.any((np.abs(u - low) <= 1e-6) & (low > 0.0))
                        or np.any((np.abs(u - high) <= 1e-6) & (high < 1.0)))
        settled = (previous_mass is not None and abs(own.mass - previous_mass)
                   <= settings.basis_tolerance * own.mass)
        settled_passes = settled_passes + 1 if settled else 0
        # done when feasible and inside the move limits, or when the mass has not moved for
        # two refreshes: a variable the mass does not depend on (an actuator spring) may
        # wander along a move limit pass after pass with nothing left to gain
        if own.violation <= FEASIBILITY and (
                (not at_limit and (settled or update > 0)) or settled_passes >= 2):
            converged = True
            stopped = (f"feasible inside the move limits on basis {update + 1}"
                       if not at_limit and (settled or update > 0) else
                       f"feasible, the mass settled over two basis refreshes ({update + 1})")
            break
        # the reduced model misled the pass (its optimum looked feasible on the pass's basis
        # and is not on its own modes): trust it less far.  A pass that could not reach the
        # requirement within its limits keeps them -- halving those too starved the next
        # pass of the room it needed (seen on the calibrated T-tail: 2 % short, no progress)
        if own.violation > 0.02 and scaled.evaluation(u).violation <= 0.5 * own.violation:
            move *= 0.5
        previous_mass, start = own.mass, u
    feasible = own.violation <= FEASIBILITY
    if not converged:
        stopped = (f"the budget of {settings.basis_updates + 1} bases ran out "
                   + ("(feasible, still moving)" if feasible else
                      f"{100 * own.violation:.2f} % short of the requirement"))
        if not feasible and verified is not None:
            # passes that alternate between a design the reduced model calls feasible and
            # its own modes do not: keep the lightest one its own modes confirm
            values, own, feasible = verified[0], verified[1], True
            stopped += (f"; kept the lightest design feasible on its own modes "
                        f"({own.mass:.6g} kg)")
    return DriverResult(driver=driver, values=values, evaluation=own, feasible=feasible,
                        message=message, history=history, basis_updates=updates,
                        start=first, converged=converged, stopped=stopped)
