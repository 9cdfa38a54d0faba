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

from typing import Callable

import numpy as np
import pandas as pd
from scipy.optimize import brentq

from .divergence import divergence_mode
from .flutter import FlutterResult, NoEquilibrium, Stability, StaticDivergence
from .messages import describe
from .onset import branch_names, extended_below, neutral_unstable
from .onset import growth as root_growths
from .pk_roots import (HEAVY_DAMPING, LEAD_IN, MIN_STEP, NEUTRAL, SWEEP_TOLERANCE, BranchRoot,
                       PencilMatrices, bisected, branch_roots, continuation_lost,
                       frozen_crossing, growth_of, separated, structural_vectors)
from .sweep_steps import dropped, matched_crossing, next_step

def _matched(matrices, forces_at, density: float, low: float, high: float,
             at_high: list[BranchRoot], crossing: list[int], tolerance: float
             ) -> tuple[float, int] | None:
    """The matched point ``V(u) = u`` in [``low``, ``high``] of each crossing branch (its
    crossing with the forces of speed ``u`` held fixed, :func:`frozen_crossing`), the lowest
    with the steps taken (static solves); ``None`` if one is not found (Brent's method then):
    :func:`.sweep_steps.matched_crossing`, the state-space sweep's algorithm."""
    found = []
    for k in crossing:
        def crossing_at(u: float, near: complex, start=at_high[k]) -> float:
            return frozen_crossing(matrices, forces_at(u), density, start, u, tolerance)

        match = matched_crossing(crossing_at, low, high, at_high[k].p, tolerance)
        if match is None:
            return None
        found.append(match)
    speed = min(u for u, _ in found)
    return speed, sum(steps for _, steps in found)


def pk_flutter(structure, forces, density: float, speeds: np.ndarray,
               labels: list[str] | None = None, tolerance: float = 1e-6,
               minimum_frequency_hz: float = 1e-3,
               static_solves: Callable[[], int] | None = None,
               past_crossing: bool = True, stride: int = 1) -> FlutterResult:
    """p-k sweep over ``speeds`` [m/s] (increasing, > 0) with ``forces`` (``.at(kappa)``,
    ``.wavenumber_max``) on the coordinates of ``structure`` (mass, damping, stiffness,
    omega, zeta); the V-g table, the critical speed and its :class:`Stability`.

    ``forces`` may be a callable ``speed -> forces`` (the deformed geometry: the load terms of
    the equilibrium at each speed), which raises :class:`.flutter.StaticDivergence` where no
    stable equilibrium exists: the sweep stops there and reports the divergence.
    ``past_crossing=False`` stops the sweep at the first grid speed with an unstable branch
    (no divergence looked for above it), as :func:`.flutter.flutter_search` does; ``stride``
    visits every ``stride``-th grid speed while every kept branch is well damped, with the
    state-space sweep's rules (:func:`.sweep_steps.next_step`, :func:`.sweep_steps.dropped`):
    where each speed costs a static equilibrium."""
    forces_at = forces if callable(forces) else (lambda speed: forces)
    speeds = np.asarray(speeds, dtype=float)
    requested_first = float(speeds[0])
    matrices = PencilMatrices.of(structure)
    m = structure.size
    labels = labels or [f"mode {i + 1}" for i in range(m)]
    omega_min = 2.0 * np.pi * minimum_frequency_hz
    zeta = np.broadcast_to(np.asarray(structure.zeta, dtype=float), (m,))
    structural = np.array([complex(-z * w, w * np.sqrt(max(1.0 - z * z, 0.0)))
                           for z, w in zip(zeta, structure.omega)])
    structural_starts = structural_vectors(matrices, structural)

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
            return bool(np.any(root_growths(from_structure(speed))[keep] > 0.0))
        except StaticDivergence:
            return True

    speeds = extended_below(speeds, unstable_kept)
    if not callable(forces) and len(speeds) and continuation_lost(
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
    grid = set(queue)
    last = None        # (ratios, step, skipped grid speeds) at the last grid speed visited
    fine_until = -np.inf
    while queue:
        speed = queue[0]
        try:
            at_speed = forces_at(speed)
        except StaticDivergence as error:
            divergence_speed, stopped = error.speed, str(error)
            break
        except NoEquilibrium as error:   # past a crossing the sweep ends; before one, an error
            if not any(growth_of(r.p) > 0.0 for _, roots in history
                       for r, kept in zip(roots, keep) if kept):
                raise
            stopped = str(error)
            break
        previous = np.array([r.p for r in history[-1][1]]) if history else guesses
        roots = separated(matrices, at_speed, density, speed,
                          branch_roots(matrices, at_speed, density, speed, guesses,
                                       starts, SWEEP_TOLERANCE), previous)
        if history and continuation_lost(roots, previous, keep) and speed - history[-1][0] > (
                MIN_STEP * speed):
            # a branch jumped (or did not converge) over a long step: continuation lost it,
            # so the step is halved, as often as needed, before the grid speed is taken
            queue.insert(0, 0.5 * (history[-1][0] + speed))
            guesses = previous
            starts = np.array([r.state for r in history[-1][1]])
            continue
        # the kept branches' damping ratios, a heavily damped one's (an estimate that
        # wanders) held at HEAVY_DAMPING: the stride's rules watch the branches near flutter
        ratios = np.minimum([-r.p.real / max(abs(r.p), 1e-300) for r in roots],
                            HEAVY_DAMPING)[keep]
        if last is not None and last[2] and speed in grid and dropped(ratios, last[0]):
            # a branch lost much of its damping over the stride, where a hump may hide: the
            # stride's grid speeds are visited after all (as the state-space sweep does)
            queue[0:0] = last[2]
            fine_until, last = speed, (last[0], 1, [])
            guesses = previous
            starts = np.array([r.state for r in history[-1][1]])
            continue
        queue.pop(0)
        converged &= all(r.converged for r in roots)
        history.append((speed, roots))
        if speed in grid:
            step = 1 if speed < fine_until else next_step(
                ratios, None if last is None else (0, last[0], last[1]), stride)
            skipped = [queue.pop(0) for _ in range(min(step - 1, max(len(queue) - 1, 0)))]
            last = (ratios, step, skipped)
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
        if not past_crossing and any(growth_of(r.p) > 0.0 and abs(r.p.imag) > omega_min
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
        # instability (the sweep's margin, :func:`.flutter.growth_of`)
        crossing = [k for k in range(m) if keep[k] and growth_of(before[k].p) <= 0.0
                    < growth_of(after[k].p) and abs(after[k].p.imag) > omega_min]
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
            return max(growth_of(found[k].p) for k in taking_part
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
            flutter_speed, found, steps, settled = bisected(
                matrices, forces_at, density, u0, before, u1, after, taking_part, omega_min,
                tolerance)
            iterations += steps
            converged &= settled
        branch = max((k for k in taking_part if abs(found[k].p.imag) > omega_min),
                     key=lambda k: growth_of(found[k].p))
        at_flutter = found[branch]
        frequency = abs(at_flutter.p.imag) / (2 * np.pi)
        q = np.abs(at_flutter.vector)
        participation = q / q.max()
        break
    first_unstable = [k for k, r in enumerate(history[0][1]) if keep[k]
                      and growth_of(r.p) > 0.0] if history else []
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
