"""The p-k method: flutter with frequency-dependent forces ``Q(kappa)``, branch by branch.

At a speed ``U`` each structural branch ``r`` iterates on its own root ``p_r``: the forces are
evaluated at the branch's wavenumber ``kappa = |Im p_r| / U`` and split into an aerodynamic
stiffness and damping as for harmonic motion,

    K_a = rho U^2 Re Q(kappa),   D_a = rho U Im Q(kappa) / kappa,

the quadratic eigenproblem ``[p^2 M + p (D - D_a) + K - K_a] u = 0`` is solved and the root
nearest the branch's previous one taken, until the frequency stops changing.  Below flutter the
damping is an approximation (as in NASTRAN's PK); on the crossing, ``Re p = 0``, the motion is
harmonic and the equation exact.  Branches continue from speed to speed; the critical speed is
bracketed on the grid and refined by Brent's method on the crossing branch's ``Re p``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
import pandas as pd
from scipy.optimize import brentq, linear_sum_assignment

from .divergence import divergence_mode
from .flutter import FlutterResult, NoEquilibrium, Stability, StaticDivergence
from .messages import describe
from .onset import branch_names, extended_below, neutral_unstable
from .sweep_steps import matched_crossing

PK_STEPS = 40               # frequency iterations of one branch at one speed
SMALL_WAVENUMBER = 1e-6     # below this (times the table's largest) the damping uses the slope
HEAVY_DAMPING = 0.5         # damping ratio beyond which a branch's p-k root is only estimated
HEAVY_STEPS = 6             # ... after this many steps
SWEEP_TOLERANCE = 1e-7      # roots of the V-g table (the crossing is refined to 1e-9)
NUDGE = 1e-6                # a guess's real part moved by this times |p| (see branch_roots)


@dataclass(frozen=True)
class BranchRoot:
    """One branch's root at one speed: ``p`` [1/s], its state vector (2m,), convergence."""

    p: complex
    state: np.ndarray
    converged: bool
    iterations: int

    @property
    def vector(self) -> np.ndarray:
        """The coordinates part of the eigenvector (m,)."""
        return self.state[: self.state.shape[0] // 2]


def _growth(p: complex) -> float:
    """Re p less a relative round-off margin (> 0: unstable)."""
    return p.real - 1e-9 * abs(p)


def _growths(p: np.ndarray) -> np.ndarray:
    """:func:`_growth` of each root of ``p`` (m,)."""
    return p.real - 1e-9 * np.abs(p)


@dataclass(frozen=True)
class _Matrices:
    """The structure's matrices and ``M^-1``, formed once per sweep."""

    inverse_mass: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray

    @classmethod
    def of(cls, structure) -> "_Matrices":
        if isinstance(structure, cls):
            return structure
        return cls(np.linalg.inv(structure.mass), np.asarray(structure.stiffness),
                   np.asarray(structure.damping))

    @property
    def size(self) -> int:
        return self.stiffness.shape[0]

    def states(self, forces, speed: float, density: float, wavenumbers: np.ndarray
               ) -> np.ndarray:
        """(r, 2m, 2m) first-order forms with the forces at each of ``wavenumbers`` (r,):
        aerodynamic stiffness ``rho U^2 Re Q`` and damping ``rho U Im Q / kappa``."""
        floor = SMALL_WAVENUMBER * forces.wavenumber_max
        q = forces.at_many(np.maximum(wavenumbers, floor))
        stiffness_a = density * speed**2 * q.real
        damping_a = density * speed * q.imag / np.maximum(wavenumbers, floor)[:, None, None]
        m = self.size
        state = np.zeros((len(wavenumbers), 2 * m, 2 * m))
        state[:, :m, m:] = np.eye(m)
        state[:, m:, :m] = -self.inverse_mass @ (self.stiffness - stiffness_a)
        state[:, m:, m:] = -self.inverse_mass @ (self.damping - damping_a)
        return state


def branch_roots(structure, forces, density: float, speed: float, guesses: np.ndarray,
                 starts: np.ndarray, tolerance: float = 1e-9) -> list[BranchRoot]:
    """The p-k roots at ``speed`` [m/s] of the branches last seen at ``guesses`` (r,) [1/s]
    with state vectors ``starts`` (r, 2m), all branches at once.

    Each branch's iteration is inverse iteration shifted to its current root, with the forces
    at its current wavenumber: ``(A(kappa_r) - p_r) y = x_r``, ``p_r <- p_r + 1 / (x_r^H y)``,
    ``x_r <- y / |y|`` -- the p-k frequency iteration and the eigenvector refinement in one
    step, which converges in 2-4 steps from the previous speed's root and vector (a full
    eigensolution per branch and step is what made p-k 35 times the quasi-steady search)."""
    matrices = _Matrices.of(structure)
    # a guess on the imaginary axis with a real-structured vector keeps an undamped system's
    # iteration on the axis past a coalescence, whose roots have left it: a nudge off it
    p = np.array(guesses, dtype=complex) + NUDGE * np.abs(guesses)
    x = np.array(starts, dtype=complex)
    x /= np.linalg.norm(x, axis=1, keepdims=True)
    identity = np.eye(2 * matrices.size)
    done = np.zeros(len(p), dtype=bool)
    steps = np.zeros(len(p), dtype=int)
    for iteration in range(1, PK_STEPS + 1):
        active = np.flatnonzero(~done)          # converged branches are left alone
        steps[active] = iteration
        pa, xa = p[active], x[active]
        state = matrices.states(forces, speed, density, np.abs(pa.imag) / speed)
        shifted = state - pa[:, None, None] * identity
        try:
            y = np.linalg.solve(shifted, xa[..., None])[..., 0]
        except np.linalg.LinAlgError:   # a shift that is an eigenvalue to round-off: nudge it
            nudge = 1e-12 * np.maximum(np.abs(pa), 1.0)
            y = np.linalg.solve(shifted - nudge[:, None, None] * identity,
                                xa[..., None])[..., 0]
        new = pa + 1.0 / np.einsum("ri,ri->r", xa.conj(), y)
        flip = new.imag < 0.0          # the conjugate root: keep the upper half-plane
        new = np.where(flip, new.conj(), new)
        y = y / np.linalg.norm(y, axis=1, keepdims=True)
        x[active] = np.where(flip[:, None], y.conj(), y)
        settled = np.abs(new - pa) <= tolerance * np.maximum(np.abs(new), 1e-12)
        # a branch damped beyond HEAVY_DAMPING has no harmonic p-k root to speak of (the
        # split of Q into stiffness and damping assumes harmonic motion) and may cycle: it is
        # far from flutter, and its estimate after a few steps stands
        heavy = (iteration >= HEAVY_STEPS) & (-new.real > HEAVY_DAMPING * np.abs(new))
        p[active] = new
        done[active] = settled | heavy
        if done.all():
            break
    return [BranchRoot(complex(p[r]), x[r], bool(done[r]), int(steps[r]))
            for r in range(len(p))]


SAME_ROOT = 1e-6      # two branches within this (relative) of each other hold one root
NEUTRAL = 1e-7        # |Re p| below this times |p| at both ends of a bracket: untouched by air
LEAD_IN = np.array([0.05, 0.1, 0.2, 0.4, 0.7])   # a fixed-forces sweep's speeds before its first
JUMP = 0.3            # a branch whose root moved more than this (relative) over one step ...
MIN_STEP = 1.0 / 16   # ... has the step halved down to this fraction of the speed


def _lost(roots: list[BranchRoot], previous: np.ndarray, keep: np.ndarray) -> bool:
    """Whether a kept branch that can flutter did not converge or jumped by more than
    :data:`JUMP` of its root from the previous speed's (``previous`` (r,)): a step too long
    to continue over.  Branches damped beyond :data:`HEAVY_DAMPING` (whose p-k root is only an
    estimate, and wanders) and real roots are not watched: they are far from flutter."""
    p = np.array([r.p for r in roots])
    jumped = np.abs(p - previous) > JUMP * np.abs(previous)
    unconverged = np.array([not r.converged for r in roots])
    watched = keep & (-previous.real < HEAVY_DAMPING * np.abs(previous)) & (
        np.abs(previous.imag) > NEUTRAL * np.abs(previous))
    return bool(np.any((jumped | unconverged) & watched))


def separated(structure, forces, density: float, speed: float, found: list[BranchRoot],
              previous: np.ndarray) -> list[BranchRoot]:
    """``found`` with branches that converged onto one root (a coalescence, where the two
    roots of a flutter pair meet and part) sent to distinct roots: the eigenvalues of the
    first-order form at their wavenumber that no other branch holds, assigned to the branches
    nearest their roots at the previous speed (``previous`` (r,)), then iterated again from
    there (at the coalescence itself the double root stays with both)."""
    p = np.array([r.p for r in found])
    same = np.abs(p[:, None] - p[None, :]) <= SAME_ROOT * np.abs(p)[:, None]
    np.fill_diagonal(same, False)
    # a root damped beyond HEAVY_DAMPING is an estimate, far from flutter: left shared
    same &= (-p.real < HEAVY_DAMPING * np.abs(p))[:, None]
    if not same.any():
        return found
    matrices = _Matrices.of(structure)
    found = list(found)
    handled: set[int] = set()
    for first in np.flatnonzero(same.any(axis=1)):
        if first in handled:
            continue
        group = np.append(first, np.flatnonzero(same[first]))
        handled.update(int(g) for g in group)
        kappa = np.array([abs(p[first].imag) / speed])
        values, vectors = np.linalg.eig(matrices.states(forces, speed, density, kappa)[0])
        # the candidates: the upper roots no branch outside the group holds
        others = np.delete(p, group)
        held = (np.abs(values[:, None] - others[None, :]) <= 1e-4 * np.abs(values)[:, None]
                ).any(axis=1) if others.size else np.zeros(len(values), dtype=bool)
        upper = np.flatnonzero((values.imag > 0.0) & ~held)
        if len(upper) < len(group):
            continue
        cost = np.abs(previous[group][:, None] - values[upper][None, :])
        _, columns = linear_sum_assignment(cost)
        again = branch_roots(matrices, forces, density, speed, values[upper][columns],
                             vectors[:, upper][:, columns].T, SWEEP_TOLERANCE)
        for branch, root in zip(group, again):
            found[branch] = root
    return found


FROZEN_STEPS = 8      # secant steps on the crossing of one speed's forces held fixed


def _frozen_crossing(matrices, forces, density: float, start: BranchRoot, speed: float,
                     tolerance: float) -> float:
    """The speed [m/s] at which the branch continued from ``start`` crosses ``Re p = 0`` with
    ``forces`` held fixed (secant steps from ``speed``; NaN where they do not settle): the
    crossing of one equilibrium's table, which costs no static solve."""
    def growth(u: float) -> float:
        return branch_root(matrices, forces, density, u, start).p.real

    u_a, u_b = speed, speed * (1.0 + 1e-3)
    g_a, g_b = growth(u_a), growth(u_b)
    for _ in range(FROZEN_STEPS):
        if g_b == g_a:
            return np.nan
        u_a, u_b, g_a = u_b, u_b - g_b * (u_b - u_a) / (g_b - g_a), g_b
        if not (np.isfinite(u_b) and u_b > 0.0):
            return np.nan
        if abs(u_b - u_a) <= tolerance * u_b:
            return u_b
        g_b = growth(u_b)
    return np.nan


def _matched(matrices, forces_at, density: float, low: float, high: float,
             at_high: list[BranchRoot], crossing: list[int], tolerance: float
             ) -> tuple[float, int] | None:
    """The matched point ``V(u) = u`` in [``low``, ``high``] of each crossing branch (its
    crossing with the forces of speed ``u`` held fixed, :func:`_frozen_crossing`), the lowest
    with the steps taken (static solves); ``None`` if one is not found (Brent's method then):
    :func:`.sweep_steps.matched_crossing`, the state-space sweep's algorithm."""
    found = []
    for k in crossing:
        def crossing_at(u: float, near: complex, start=at_high[k]) -> float:
            return _frozen_crossing(matrices, forces_at(u), density, start, u, tolerance)

        match = matched_crossing(crossing_at, low, high, at_high[k].p, tolerance)
        if match is None:
            return None
        found.append(match)
    speed = min(u for u, _ in found)
    return speed, sum(steps for _, steps in found)


def _bisected(matrices, forces_at, density: float, low: float, at_low: list[BranchRoot],
              high: float, at_high: list[BranchRoot], taking_part: list[int],
              omega_min: float, tolerance: float, steps: int = 60):
    """The crossing in [``low``, ``high``] by bisection, each trial speed's roots continued
    from the stable end's (a short step: the continuation follows its branches), until the
    bracket is ``tolerance`` of the speed: ``(speed, roots, steps, converged)``."""
    for step in range(1, steps + 1):
        middle = 0.5 * (low + high)
        at_u = forces_at(middle)
        starting = np.array([r.p for r in at_low])
        found = separated(matrices, at_u, density, middle,
                          branch_roots(matrices, at_u, density, middle, starting,
                                       np.array([r.state for r in at_low])), starting)
        unstable = any(_growth(found[k].p) > 0.0 and abs(found[k].p.imag) > omega_min
                       for k in taking_part)
        if unstable:
            high, at_high = middle, found
        else:
            low, at_low = middle, found
        if high - low <= tolerance * low:
            return high, at_high, step, True
    return high, at_high, steps, False


def branch_root(structure, forces, density: float, speed: float, previous: BranchRoot,
                tolerance: float = 1e-9) -> BranchRoot:
    """One branch's p-k root at ``speed``, continued from ``previous`` (its root elsewhere)."""
    return branch_roots(structure, forces, density, speed, np.array([previous.p]),
                        previous.state[None, :], tolerance)[0]


def _structural_starts(matrices: _Matrices, guesses: np.ndarray) -> np.ndarray:
    """State vectors (r, 2m) of the structure's own roots nearest ``guesses`` (r,)."""
    m = matrices.size
    state = np.zeros((2 * m, 2 * m))
    state[:m, m:] = np.eye(m)
    state[m:, :m] = -matrices.inverse_mass @ matrices.stiffness
    state[m:, m:] = -matrices.inverse_mass @ matrices.damping
    values, vectors = np.linalg.eig(state)
    return np.array([vectors[:, np.argmin(np.abs(values - g))] for g in guesses])


def pk_flutter(structure, forces, density: float, speeds: np.ndarray,
               labels: list[str] | None = None, tolerance: float = 1e-6,
               minimum_frequency_hz: float = 1e-3,
               static_solves: Callable[[], int] | None = None,
               past_crossing: bool = True) -> FlutterResult:
    """p-k sweep over ``speeds`` [m/s] (increasing, > 0) with ``forces`` (``.at(kappa)``,
    ``.wavenumber_max``) on the coordinates of ``structure`` (mass, damping, stiffness,
    omega, zeta); the V-g table, the critical speed and its :class:`Stability`.

    ``forces`` may be a callable ``speed -> forces`` (the deformed geometry: the load terms of
    the equilibrium at each speed), which raises :class:`.flutter.StaticDivergence` where no
    stable equilibrium exists: the sweep stops there and reports the divergence.
    ``past_crossing=False`` stops the sweep at the first grid speed with an unstable branch
    (no divergence looked for above it), as :func:`.flutter.flutter_search` does."""
    forces_at = forces if callable(forces) else (lambda speed: forces)
    speeds = np.asarray(speeds, dtype=float)
    requested_first = float(speeds[0])
    matrices = _Matrices.of(structure)
    m = structure.size
    labels = labels or [f"mode {i + 1}" for i in range(m)]
    omega_min = 2.0 * np.pi * minimum_frequency_hz
    zeta = np.broadcast_to(np.asarray(structure.zeta, dtype=float), (m,))
    structural = np.array([complex(-z * w, w * np.sqrt(max(1.0 - z * z, 0.0)))
                           for z, w in zip(zeta, structure.omega)])
    structural_starts = _structural_starts(matrices, structural)

    continued: dict[float, np.ndarray] = {}

    def from_structure(speed: float) -> np.ndarray:
        """The branches' roots (m,) at ``speed``, each continued from its structural root
        (what the sweep computes at its first speed; kept per speed)."""
        if speed not in continued:
            at_speed = forces_at(speed)
            found = separated(matrices, at_speed, density, speed,
                              branch_roots(matrices, at_speed, density, speed, structural,
                                           structural_starts, SWEEP_TOLERANCE), structural)
            continued[speed] = np.array([r.p for r in found])
        return continued[speed]

    # the first-speed rule of both engines (:mod:`.onset`)
    aside = neutral_unstable(structural, from_structure, float(speeds[0]))
    keep = ~aside
    # past a static divergence the p-k roots (harmonic, upper half-plane) do not show the
    # real root: a first speed beyond it is unstable, and the sweep starts below
    fixed_divergence = None if callable(forces) else divergence_mode(
        structure.stiffness, forces.at(0.0).real, density)

    def unstable_kept(speed: float) -> bool:
        if fixed_divergence is not None and speed >= fixed_divergence[0]:
            return True
        try:
            return bool(np.any(_growths(from_structure(speed))[keep] > 0.0))
        except StaticDivergence:
            return True

    speeds = extended_below(speeds, unstable_kept)
    if not callable(forces) and len(speeds) and _lost(
            [BranchRoot(p, x, True, 0) for p, x in zip(from_structure(float(speeds[0])),
                                                       structural_starts)], structural, keep):
        # fixed forces, a first speed whose roots lie far from the structural ones (it may
        # lie past a coalescence, where the structural roots lead to the wrong ones): every
        # branch continued from low speed, where it is its structural root
        speeds = np.concatenate([LEAD_IN * float(speeds[0]), speeds])
    guesses, starts = structural, structural_starts
    rows, history = [], []
    converged = True
    stopped = None
    divergence_speed = None
    queue = [float(u) for u in speeds]
    while queue:
        speed = queue[0]
        try:
            at_speed = forces_at(speed)
        except StaticDivergence as error:
            divergence_speed, stopped = error.speed, str(error)
            break
        except NoEquilibrium as error:   # past a crossing the sweep ends; before one, an error
            if not any(_growth(r.p) > 0.0 for _, roots in history
                       for r, kept in zip(roots, keep) if kept):
                raise
            stopped = str(error)
            break
        previous = np.array([r.p for r in history[-1][1]]) if history else guesses
        roots = separated(matrices, at_speed, density, speed,
                          branch_roots(matrices, at_speed, density, speed, guesses,
                                       starts, SWEEP_TOLERANCE), previous)
        if history and _lost(roots, previous, keep) and speed - history[-1][0] > (
                MIN_STEP * speed):
            # a branch jumped (or did not converge) over a long step: continuation lost it,
            # so the step is halved, as often as needed, before the grid speed is taken
            queue.insert(0, 0.5 * (history[-1][0] + speed))
            guesses = previous
            starts = np.array([r.state for r in history[-1][1]])
            continue
        queue.pop(0)
        converged &= all(r.converged for r in roots)
        history.append((speed, roots))
        # the next speed's guesses extrapolated along each branch (fewer iterations)
        guesses = np.array([r.p for r in roots])
        starts = np.array([r.state for r in roots])
        if len(history) >= 2 and queue:
            (u0, before), (u1, _) = history[-2], history[-1]
            step = (queue[0] - u1) / (u1 - u0)
            guesses = guesses + step * (guesses - np.array([b.p for b in before]))
        for k, r in enumerate(roots):
            rows.append({"speed_mps": speed, "branch": k, "mode": labels[k],
                         "frequency_hz": abs(r.p.imag) / (2 * np.pi), "real_per_s": r.p.real,
                         "damping_ratio": -r.p.real / max(abs(r.p), 1e-300),
                         "reduced_wavenumber_per_m": abs(r.p.imag) / speed})
        if not past_crossing and any(_growth(r.p) > 0.0 and abs(r.p.imag) > omega_min
                                     for r, kept in zip(roots, keep) if kept):
            break
    table = pd.DataFrame(rows)
    speed_max = float(speeds[-1])

    divergence = None
    if not callable(forces):     # fixed forces: the exact root (else the equilibria decide)
        divergence = divergence_mode(structure.stiffness, forces.at(0.0).real, density)
        divergence_speed = divergence[0] if divergence and divergence[0] <= speed_max else None
    elif history and divergence_speed is not None and divergence_speed > history[-1][0]:
        # the equilibrium diverged past the last speed swept: the tangent there places it
        last = history[-1][0]
        estimate = divergence_mode(structure.stiffness, forces_at(last).at(0.0).real, density)
        if estimate is not None and last < estimate[0] <= divergence_speed:
            divergence_speed = estimate[0]

    flutter_speed = frequency = branch = participation = None
    iterations = 0
    for index in range(1, len(history)):
        (u0, before), (u1, after) = history[index - 1], history[index]
        # a root the air does not touch sits on the axis without damping: round-off is not
        # instability (the sweep's margin, :func:`.flutter._growth`)
        crossing = [k for k in range(m) if keep[k] and _growth(before[k].p) <= 0.0
                    < _growth(after[k].p) and abs(after[k].p.imag) > omega_min]
        if not crossing:
            continue
        # Brent's method on the largest growth of the kept oscillatory branches, each
        # continued from the bracket's start (one branch's own continuation can land on its
        # partner's root past a coalescence, and lose the sign change)
        starting = np.array([b.p for b in before])
        vectors = np.array([b.state for b in before])

        def roots_at(u: float) -> list[BranchRoot]:
            at_u = forces_at(u)
            return separated(matrices, at_u, density, u,
                             branch_roots(matrices, at_u, density, u, starting, vectors),
                             starting)

        # the branches that take part: kept, oscillatory, and not a mode the air does not
        # touch (on the axis at both ends of the bracket, nearer it than any crossing)
        def untouched(k: int) -> bool:
            return all(abs(r.p.real) <= NEUTRAL * abs(r.p) for r in (before[k], after[k]))

        taking_part = [k for k in range(m) if keep[k] and not untouched(k)
                       and abs(after[k].p.imag) > omega_min] or crossing

        def growth(u: float) -> float:
            found = roots_at(u)
            return max(_growth(found[k].p) for k in taking_part
                       if abs(found[k].p.imag) > omega_min)

        matched = _matched(matrices, forces_at, density, u0, u1, after, crossing,
                           tolerance) if callable(forces) else None
        try:
            if matched is not None:
                # speed-dependent forces (the deformed geometry): the matched point of the
                # crossing branches, as the state-space sweep finishes its crossing
                flutter_speed, steps = matched
                iterations += steps
            else:
                flutter_speed, report = brentq(growth, u0, u1, xtol=tolerance * u0,
                                               rtol=1e-12, full_output=True, disp=False)
                iterations += report.iterations
                converged &= bool(report.converged)
            found = roots_at(flutter_speed)
        except (ValueError, StaticDivergence):
            # the continuation from the bracket's start did not see the sign change at its
            # end (it found other roots there): bisection continued from the stable end
            flutter_speed, found, steps, settled = _bisected(
                matrices, forces_at, density, u0, before, u1, after, taking_part, omega_min,
                tolerance)
            iterations += steps
            converged &= settled
        branch = max((k for k in taking_part if abs(found[k].p.imag) > omega_min),
                     key=lambda k: _growth(found[k].p))
        at_flutter = found[branch]
        frequency = abs(at_flutter.p.imag) / (2 * np.pi)
        q = np.abs(at_flutter.vector)
        participation = q / q.max()
        break
    first_unstable = [k for k, r in enumerate(history[0][1]) if keep[k]
                      and _growth(r.p) > 0.0] if history else []
    if first_unstable:
        # unstable at the first speed only where no speed below is stable (:mod:`.onset`):
        # unstable without air
        branch = first_unstable[0]
        at_flutter = history[0][1][branch]
        flutter_speed, frequency = 0.0, abs(at_flutter.p.imag) / (2 * np.pi)
        participation = np.abs(at_flutter.vector) / np.abs(at_flutter.vector).max()
        iterations, converged = 0, False
    set_aside = branch_names([labels[k] for k in np.flatnonzero(aside)],
                             [structure.omega[k] / (2 * np.pi) for k in np.flatnonzero(aside)])
    message = describe(flutter_speed, frequency, None if branch is None else labels[branch],
                       divergence_speed, speed_max, requested_first, stopped, set_aside)
    # at low speeds every branch's k grows beyond any table while the forces vanish with
    # rho U^2; what must lie inside the table is the crossing
    crossing_wavenumber = (2 * np.pi * frequency / flutter_speed if flutter_speed else None)
    out_of_table = bool(flutter_speed and crossing_wavenumber
                        > forces_at(flutter_speed).wavenumber_max)
    if out_of_table:
        message += ("; its reduced frequency lies beyond the Q(k) table (raise "
                    "reduced_frequency_max)")
    if divergence_speed is not None and (flutter_speed is None
                                         or divergence_speed < flutter_speed):
        point = Stability("divergence", divergence_speed, 0.0, "static divergence", 0j,
                          None if divergence is None else divergence[1],
                          None if divergence is None else divergence[2], speed_max, True, 0)
    elif flutter_speed is not None:
        point = Stability("flutter", flutter_speed, frequency, labels[branch],
                          at_flutter.p, at_flutter.vector, None, speed_max, converged,
                          iterations)
    else:
        point = Stability("none", speed_max, 0.0, "", 0j, None, None, speed_max, converged, 0)
    return FlutterResult(flutter_speed=flutter_speed, flutter_frequency_hz=frequency,
                         critical_branch=branch,
                         critical_mode=None if branch is None else labels[branch],
                         participation=participation, divergence_speed=divergence_speed,
                         speed_max=speed_max, table=table, message=message,
                         static_solves=static_solves() if static_solves else 0,
                         converged=converged, iterations=iterations, stability=point,
                         unstable_from_zero=set_aside,
                         extra={"aerodynamics": "unsteady", "solver": "p-k",
                                "outside_table": out_of_table,
                                "crossing_wavenumber_per_m": crossing_wavenumber})
