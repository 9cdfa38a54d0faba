"""Flutter (eq. 18-19): state-space eigenvalues over speed, mode tracking, critical speed.

``s^2 q + s (2 zeta Omega - Cqdot) q + (Omega^2 - Cq) q = 0`` becomes the eigenproblem of

    A = [[0, I], [-(Omega^2 - Cq), -(2 zeta Omega - Cqdot)]]

solved by LAPACK (Hessenberg reduction and shifted QR: the paper's HQR).  Roots are tracked
from speed to speed by eigenvector correlation and eigenvalue proximity solved as an assignment
problem, so branches keep their identity through frequency crossings.  The critical speed is
the lowest speed at which an oscillatory root crosses into the right half-plane: bracketed on
the speed grid and refined by Brent's method.  "No flutter up to the speed limit" and static
divergence first are results, not errors.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import pandas as pd
from scipy.optimize import brentq, linear_sum_assignment

from ..errors import TdesignError
from .divergence import stiffness_margin
from .messages import describe
from .onset import branch_names, extended_below, neutral_unstable
from .sweep_steps import (AeroAt, dropped, matched_crossing, next_step,
                          oscillatory_unstable, tangent_divergence)


class StaticDivergence(Exception):
    """Raised by an ``aero_at`` callable when no static equilibrium exists at that speed."""

    def __init__(self, speed: float, message: str) -> None:
        self.speed = speed
        super().__init__(message)


class NoEquilibrium(TdesignError):
    """Raised by an ``aero_at`` callable where the static iteration finds no equilibrium with a
    stable tangent (not a divergence): no analysis at that speed.  Past a crossing already
    found it ends the sweep there (the critical point stands); before one it is an error."""

    def __init__(self, speed: float, message: str) -> None:
        self.speed = speed
        super().__init__(message)


def state_matrix(omega: np.ndarray, zeta: np.ndarray, cq: np.ndarray,
                 cqdot: np.ndarray) -> np.ndarray:
    """(2n, 2n) first-order form of eq. (19).

    Parameters
    ----------
    omega : (n,) natural circular frequencies [rad/s]; zeta : (n,) structural damping ratios;
    cq, cqdot : (n, n) generalized aerodynamic stiffness and damping at the speed considered.
    """
    n = len(omega)
    a = np.zeros((2 * n, 2 * n))
    a[:n, n:] = np.eye(n)
    a[n:, :n] = -(np.diag(omega**2) - cq)
    a[n:, n:] = -(np.diag(2.0 * zeta * omega) - cqdot)
    return a


def roots(omega, zeta, cq, cqdot) -> tuple[np.ndarray, np.ndarray]:
    """Eigenvalues (2n,) [1/s] and right eigenvectors (2n, 2n) of the state matrix."""
    return np.linalg.eig(state_matrix(omega, zeta, cq, cqdot))


def root_values(omega, zeta, cq, cqdot) -> np.ndarray:
    """Eigenvalues only (2n,) [1/s]: what a root search needs, at half the cost."""
    return np.linalg.eigvals(state_matrix(omega, zeta, cq, cqdot))


def _correlation(previous: np.ndarray, current: np.ndarray) -> np.ndarray:
    """Modal assurance criterion between displacement parts, (2n, 2n)."""
    inner = np.abs(previous.conj().T @ current) ** 2
    norms = np.outer(np.sum(np.abs(previous) ** 2, axis=0), np.sum(np.abs(current) ** 2, axis=0))
    return inner / np.maximum(norms, 1e-300)


def track(previous_values: np.ndarray, previous_vectors: np.ndarray, values: np.ndarray,
          vectors: np.ndarray, n: int) -> np.ndarray:
    """Permutation ``p`` such that root ``p[k]`` of the new set continues branch ``k``.

    Cost: ``(1 - MAC)`` of the displacement parts plus the eigenvalue distance relative to
    the eigenvalue sizes; minimised over all pairings (Hungarian algorithm), never greedily.
    """
    mac = _correlation(previous_vectors[:n], vectors[:n])
    scale = np.abs(previous_values)[:, None] + np.abs(values)[None, :] + 1e-12
    distance = np.abs(previous_values[:, None] - values[None, :]) / scale
    _, columns = linear_sum_assignment((1.0 - mac) + distance)
    return columns


def track_by_values(previous_values: np.ndarray, values: np.ndarray,
                    margin: float = 3.0) -> tuple[np.ndarray, bool]:
    """Assignment by eigenvalue distance alone, and whether it is ambiguous.

    Ambiguous when some branch has a second candidate within ``margin`` times the distance of
    the one it was given: then the eigenvectors must decide (:func:`track`).
    """
    scale = np.abs(previous_values)[:, None] + np.abs(values)[None, :] + 1e-12
    distance = np.abs(previous_values[:, None] - values[None, :]) / scale
    _, columns = linear_sum_assignment(distance)
    chosen = distance[np.arange(len(values)), columns]
    ordered = np.sort(distance, axis=1)
    runner_up = np.where(np.isclose(ordered[:, 0], chosen), ordered[:, 1], ordered[:, 0])
    return columns, bool(np.any(runner_up <= margin * chosen + 1e-9))


STATUS = {"flutter": "ok", "divergence": "diverged", "none": "no_flutter"}


@dataclass(frozen=True)
class Stability:
    """The critical instability of a structure at one flight condition.

    Attributes
    ----------
    kind : ``flutter``, ``divergence`` or ``none`` (nothing below ``speed_max``).
    speed : critical speed [m/s] (``speed_max`` for ``none``).
    frequency_hz : flutter frequency (0 for divergence and none).
    mode : description of the branch that goes unstable.
    eigenvalue : the critical root ``s`` [1/s] at the crossing.
    right, left : (m,) eigenvectors (``P u = 0``, ``v^T P = 0``), ``None`` where unknown.
    speed_max : search limit [m/s].
    converged, iterations : whether the iteration that found the speed (Newton's polish of the
        crossing; Brent's method; the matched point on the deformed geometry) met its
        tolerance, and its steps.
    """

    kind: str
    speed: float
    frequency_hz: float
    mode: str
    eigenvalue: complex
    right: np.ndarray | None
    left: np.ndarray | None
    speed_max: float
    converged: bool = True
    iterations: int = 0

    @property
    def status(self) -> str:
        """The study tables' word for the outcome: ``ok``, ``diverged`` or ``no_flutter``."""
        return STATUS[self.kind]


@dataclass(frozen=True)
class FlutterResult:
    """Critical speed and the V-g / V-f data.

    Attributes
    ----------
    flutter_speed : lowest speed [m/s] of an oscillatory root crossing into Re s > 0, or
        ``None`` (no flutter up to ``speed_max``).
    flutter_frequency_hz : frequency of that root at the crossing.
    critical_branch : index (0 .. n-1) of the zero-speed mode whose branch crosses.
    critical_mode : its description.
    participation : (n,) |q| of the flutter eigenvector, normalised to a maximum of 1.
    divergence_speed : lowest speed of a real root crossing zero (static divergence), or
        ``None`` within the range; a sweep stopped at its first crossing
        (``past_crossing=False``) does not look for one above it.
    speed_max : the upper end of the search.
    table : tidy V-g / V-f table, one row per speed and branch.
    static_solves : number of static equilibria solved (deformed geometry), else 0.
    message : one line for people.
    converged, iterations : whether the refinement of the critical speed met its tolerance
        (Brent's method on the damping; Newton's polish for fixed coefficients) and its steps.
    stability : the outcome as the one :class:`Stability` (set by :mod:`.stability`).
    unstable_from_zero : the branches set aside as unstable from zero speed (negative
        aerodynamic damping without structural damping, :mod:`.onset`): not a crossing.
    """

    flutter_speed: float | None
    flutter_frequency_hz: float | None
    critical_branch: int | None
    critical_mode: str | None
    participation: np.ndarray | None
    divergence_speed: float | None
    speed_max: float
    table: pd.DataFrame
    static_solves: int = 0
    message: str = ""
    extra: dict = field(default_factory=dict)
    converged: bool = True
    iterations: int = 0
    stability: Stability | None = None
    unstable_from_zero: tuple[str, ...] = ()

    def to_dict(self) -> dict:
        return {"flutter_speed_mps": self.flutter_speed,
                "flutter_frequency_hz": self.flutter_frequency_hz,
                "divergence_speed_mps": self.divergence_speed,
                "critical_mode": self.critical_mode, "critical_branch": self.critical_branch,
                "participation": None if self.participation is None
                else [float(v) for v in self.participation],
                "speed_max_mps": self.speed_max, "static_solves": self.static_solves,
                "message": self.message, "search_converged": self.converged,
                "search_iterations": self.iterations,
                "unstable_from_zero": list(self.unstable_from_zero), **self.extra}


def _growth(values: np.ndarray) -> float:
    """Largest real part of the roots (2n,) less a relative round-off margin: an undamped
    system sits exactly on the imaginary axis below flutter, and round-off must not count as
    instability.  > 0: some root, oscillatory or real, is unstable."""
    return float((values.real - 1e-9 * np.abs(values)).max()) if values.size else -1.0


def _unstable(values: np.ndarray) -> bool:
    """Any root, oscillatory or real, in the right half-plane (beyond round-off)."""
    return _growth(values) > 0.0


def flutter_search(omega: np.ndarray, zeta: np.ndarray | float, aero_at: AeroAt,
                   speeds: np.ndarray, labels: list[str] | None = None,
                   tolerance: float = 1e-4, minimum_frequency_hz: float = 1e-3,
                   static_solves: Callable[[], int] | None = None,
                   past_crossing: bool = True, stride: int = 1,
                   crossing_at: Callable[[float, complex], float] | None = None,
                   dense_to: float | None = None) -> FlutterResult:
    """Sweep ``speeds`` (increasing, > 0), track the roots, find and refine the first crossing.

    Parameters
    ----------
    omega : (n,) natural circular frequencies [rad/s]; zeta : structural damping ratio(s).
    aero_at : speed -> (Cq, Cqdot) at that speed (already scaled with rho U^2, rho U); may
        raise :class:`StaticDivergence`.
    speeds : (k,) the sweep grid [m/s].
    labels : zero-speed mode descriptions.
    tolerance : relative tolerance of the refined critical speed.
    minimum_frequency_hz : roots below this frequency count as real (divergence branches).
    past_crossing : sweep the whole grid (the V-g table to ``speeds[-1]``); ``False`` stops at
        the first grid speed with a root in the right half-plane, which brackets the critical
        point as well: where every speed costs a static equilibrium (the deformed geometry)
        the rest of the grid is spent for the table (and a divergence above the crossing)
        alone.
    stride : visit every ``stride``-th grid speed while every branch is well damped and none
        is heading for zero (:func:`.sweep_steps.next_step`), every speed where one is, and
        every speed of a stride over which a branch lost more than a quarter of its damping
        (:func:`.sweep_steps.dropped`): the whole grid's bracket of the crossing at a fraction
        of the roots (or static solves), unless a hump rises through zero and falls back
        within one stride with no trace at either end.  1: every grid speed.
    crossing_at : ``(u, s) -> V``: the crossing speed [m/s] of the coefficients of speed ``u``
        held fixed, from their root near ``s`` (NaN if none); given where the coefficients
        change with the speed (the deformed geometry), the bracketed flutter speed is the
        matched point ``V(u) = u`` found by secant steps
        (:func:`.sweep_steps.matched_crossing`), a static solve or two past the bracket's,
        instead of Brent's on the damping.
    dense_to : with ``stride``, visit every grid speed below this one [m/s] (a damping
        margin's V-g table up to V_D: a stride would skip speeds it is read at).
    """
    omega = np.asarray(omega, dtype=float)
    n = len(omega)
    zeta = np.broadcast_to(np.asarray(zeta, dtype=float), (n,)).copy()
    labels = labels or [f"mode {i + 1}" for i in range(n)]
    omega_min = 2.0 * np.pi * minimum_frequency_hz
    requested_first = float(speeds[0])
    speeds = np.asarray(speeds, dtype=float)

    # zero speed, no aerodynamics: branch k is the upper root of mode k, branch n + k its
    # conjugate, with the exact eigenvectors [e_k, s e_k]
    damped = omega * np.sqrt(np.clip(1.0 - zeta**2, 0.0, None))
    upper = -zeta * omega + 1j * damped
    previous_values = np.concatenate([upper, upper.conj()])
    previous_vectors = np.zeros((2 * n, 2 * n), dtype=complex)
    for k in range(2 * n):
        previous_vectors[k % n, k] = 1.0
        previous_vectors[n + k % n, k] = previous_values[k]
    zero_values, zero_vectors = previous_values, previous_vectors

    def from_zero_order(speed: float) -> np.ndarray:
        """The roots at ``speed`` in the zero-speed branches' order (2n,)."""
        cq, cqdot = aero_at(speed)
        values, vectors = roots(omega, zeta, cq, cqdot)
        return values[track(zero_values, zero_vectors, values, vectors, n)]

    # the first-speed rule (:mod:`.onset`): branches unstable from zero speed are set aside,
    # an onset of any other below the first speed is extended below it and bracketed
    aside = neutral_unstable(upper, lambda u: from_zero_order(u)[:n], requested_first)
    keep = ~np.concatenate([aside, aside])

    def unstable_kept(speed: float) -> bool:
        try:
            values = (from_zero_order(speed) if aside.any() else
                      root_values(omega, zeta, *aero_at(speed)))
        except StaticDivergence:
            return True
        return _unstable(values[keep])

    speeds = extended_below(speeds, unstable_kept)

    rows, history = [], []
    divergence_speed = None
    stopped = None
    previous_speed = None

    def ordered_vectors(speed: float, wanted: np.ndarray) -> np.ndarray:
        """Eigenvectors at ``speed`` in the order of its already tracked eigenvalues."""
        cq, cqdot = aero_at(speed)
        values, vectors = roots(omega, zeta, cq, cqdot)
        _, columns = linear_sum_assignment(np.abs(wanted[:, None] - values[None, :]))
        return vectors[:, columns]

    index, fine_until, last = 0, -1, None      # last: (index, ratios, step) of the last visit
    while index < len(speeds):
        speed = float(speeds[index])
        try:
            cq, cqdot = aero_at(speed)
        except StaticDivergence as error:
            divergence_speed = error.speed
            stopped = str(error)
            break
        except NoEquilibrium as error:
            if not any(_unstable(values[keep]) for _, values, _ in history):
                raise
            stopped = str(error)
            break
        # eigenvalues alone track well-separated roots at half the cost; where two roots are
        # close the eigenvectors decide, so a crossing never swaps branches
        values = root_values(omega, zeta, cq, cqdot)
        order, ambiguous = track_by_values(previous_values, values)
        vectors = None
        if ambiguous:
            if previous_vectors is None:
                previous_vectors = ordered_vectors(previous_speed, previous_values)
            values, vectors = roots(omega, zeta, cq, cqdot)
            order = track(previous_values, previous_vectors, values, vectors, n)
            vectors = vectors[:, order]
        values = values[order]
        ratios = -values.real / np.maximum(np.abs(values), 1e-300)
        if last is not None and index - last[0] > 1 and dropped(ratios, last[1]):
            # a branch lost much of its damping within the stride, where a hump may hide:
            # back to the last visit, and every grid speed of the stride
            fine_until, index = index, last[0] + 1
            continue
        previous_values, previous_vectors, previous_speed = values, vectors, speed
        history.append((speed, values.copy(), vectors))
        for k in range(n):
            rows.append({"speed_mps": speed, "branch": k, "mode": labels[k],
                         "frequency_hz": abs(values[k].imag) / (2 * np.pi),
                         "real_per_s": values[k].real, "damping_ratio": ratios[k]})
        if not past_crossing and _unstable(values[keep]):
            break
        dense = index < fine_until or (dense_to is not None and speed < dense_to * (1 - 1e-9))
        step = 1 if dense else next_step(ratios, last, stride)
        last = (index, ratios, step)
        index = len(speeds) if index == len(speeds) - 1 else min(index + step, len(speeds) - 1)

    table = pd.DataFrame(rows)

    def growth(values: np.ndarray) -> float:
        """:func:`_growth` of the kept oscillatory roots only (flutter, not divergence)."""
        values = values[keep]
        return _growth(values[np.abs(values.imag) > omega_min])

    def kept_values(u: float, reference: np.ndarray) -> np.ndarray:
        """The roots at ``u``: all of them, or (branches set aside) in the branch order of
        ``reference`` (2n,), the bracket's start, so the set-aside ones can be left out."""
        cq, cqdot = aero_at(u)
        values = root_values(omega, zeta, cq, cqdot)
        if not aside.any():
            return values
        return values[track_by_values(reference, values)[0]]

    refinement = {"converged": True, "iterations": 0}

    def refine(function, low: float, high: float) -> float:
        """Brent's root of ``function`` in [low, high]; ``high`` (flagged) if it finds none."""
        try:
            root, report = brentq(function, low, high, xtol=tolerance * low, rtol=1e-12,
                                  full_output=True, disp=False)
        except (ValueError, StaticDivergence):
            refinement.update(converged=False)
            return high
        refinement["iterations"] += report.iterations
        refinement["converged"] &= bool(report.converged)
        return root

    bracket_start = {"values": previous_values}

    def flutter_growth(u: float) -> float:
        return growth(kept_values(u, bracket_start["values"]))

    # Static divergence: a root through s = 0, i.e. the aeroelastic stiffness Omega^2 - Cq
    # turning singular (a complex pair that meets the real axis in the right half-plane, after
    # flutter, is not divergence): the one test of :mod:`.divergence`
    modal_stiffness = np.diag(omega**2)

    def margin(u: float) -> float:
        return stiffness_margin(modal_stiffness, aero_at(u)[0])

    if divergence_speed is None:
        margins = [(speed, margin(speed)) for speed, _, _ in history]
        for (u0, m0), (u1, m1) in zip(margins, margins[1:]):
            if m0 > 0.0 >= m1:
                divergence_speed = refine(margin, u0, u1)
                break
    speed_max = float(speeds[-1])
    if history and divergence_speed is not None and divergence_speed > history[-1][0]:
        # the equilibrium diverged between the last speed swept and the next: the tangent
        # there places the divergence inside that interval better than the grid speed does
        estimate = tangent_divergence(modal_stiffness, aero_at, history[-1][0],
                                       divergence_speed)
        divergence_speed = estimate if estimate is not None else divergence_speed

    def any_growth(u: float) -> float:
        return _growth(kept_values(u, bracket_start["values"])[keep])

    flutter_speed = frequency = branch = participation = None
    unstable_from_zero = False
    for index, (speed, values, vectors) in enumerate(history):
        # bracket on any root in the right half-plane: an oscillatory pair that went unstable
        # between two grid speeds may have split into real roots by the next one
        if _unstable(values[keep]):
            # unstable at the first speed only when no speed is stable (:mod:`.onset`)
            unstable_from_zero = index == 0
            bracket_start["values"] = history[max(index - 1, 0)][1]
            # the deformed geometry: the matched point of each branch unstable past the onset
            # (every one must be found: the lowest decides; else Brent's method on the damping)
            matches = [] if crossing_at is None or index == 0 else [
                matched_crossing(crossing_at, history[index - 1][0], speed, values[k],
                                 tolerance) for k in oscillatory_unstable(values, omega_min)
                if keep[k]]
            matched = None
            if matches and None not in matches:
                matched = min(found for found, _ in matches)
                refinement["iterations"] += sum(steps for _, steps in matches)
            onset = speed if index == 0 else matched or refine(any_growth,
                                                               history[index - 1][0], speed)
            at_onset = kept_values(onset, bracket_start["values"])[keep]
            if abs(at_onset[np.argmax(at_onset.real)].imag) <= omega_min:
                # a real root through zero: static divergence, whatever the determinant says
                if divergence_speed is None or onset < divergence_speed:
                    divergence_speed = onset
                unstable_from_zero = False
                break
            flutter_speed = onset if growth(values) <= 0.0 or index == 0 or matched else refine(
                flutter_growth, history[index - 1][0], speed)
            cq, cqdot = aero_at(flutter_speed)
            values_f, vectors_f = roots(omega, zeta, cq, cqdot)
            before_speed, before_values, before_vectors = history[max(index - 1, 0)]
            if before_vectors is None:
                before_vectors = ordered_vectors(before_speed, before_values)
            order = track(before_values, before_vectors, values_f, vectors_f, n)
            values_f, vectors_f = values_f[order], vectors_f[:, order]
            # the crossing branch: of those unstable at the grid speed past the onset, the
            # one nearest the axis at the refined onset (the first to cross); a neutral root
            # (a mode the air does not touch) may lie nearer still but is not unstable past it
            candidates = oscillatory_unstable(values, omega_min)
            candidates = candidates[keep[candidates]]
            if not candidates.size:    # the pair split into real roots by the next speed
                candidates = np.flatnonzero((np.abs(values_f.imag) > omega_min) & keep)
            critical = candidates[np.argmax(values_f[candidates].real)]
            branch = int(critical % n)
            frequency = abs(values_f[critical].imag) / (2 * np.pi)
            q = np.abs(vectors_f[:n, critical])
            participation = q / q.max()
            break

    if unstable_from_zero and not (divergence_speed is not None and flutter_speed is not None
                                   and divergence_speed < flutter_speed):
        flutter_speed = 0.0
    set_aside = branch_names([labels[k] for k in np.flatnonzero(aside)],
                             [damped[k] / (2 * np.pi) for k in np.flatnonzero(aside)])
    message = describe(flutter_speed, frequency, None if branch is None else labels[branch],
                       divergence_speed, speed_max, requested_first, stopped, set_aside)
    solves = static_solves() if static_solves else 0
    return FlutterResult(flutter_speed=flutter_speed, flutter_frequency_hz=frequency,
                         critical_branch=branch,
                         critical_mode=None if branch is None else labels[branch],
                         participation=participation, divergence_speed=divergence_speed,
                         speed_max=speed_max, table=table, static_solves=solves,
                         message=message, converged=refinement["converged"],
                         iterations=refinement["iterations"], unstable_from_zero=set_aside)
