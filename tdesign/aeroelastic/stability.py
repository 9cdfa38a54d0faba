"""The one stability engine: critical speed of a flutter problem with fixed coefficients.

The flutter equation on ``m`` generalized coordinates is the quadratic eigenproblem

    P(s, V) u = [s^2 M + s (D - rho V Cqdot) + K - rho V^2 Cq] u = 0

with ``Cq``, ``Cqdot`` (m, m) the aerodynamic matrices at unit speed and density: on the
modes (``M = I``, ``D = 2 zeta Omega``, ``K = Omega^2``: the analysis) or on a fixed Ritz basis
(the sizing's reduced design).  Its first-order form is solved by LAPACK
(:func:`.flutter.flutter_search` sweeps the speeds, tracks the branches and brackets the first
crossing); the crossing ``Re s(V) = 0`` is then polished by Newton's method, with
``ds/dV = -v^T (dP/dV) u / (v^T dP/ds u)`` from the right and left null vectors of ``P``, to
round-off.  Static divergence is the exact root of :func:`.divergence.divergence_mode`.  The
outcome is one :class:`Stability`: what the analysis reports, what the sizing differentiates.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import ClassVar

import numpy as np

from ..coupling.generalized import scaled_forces
from .divergence import divergence_mode
from .flutter import FlutterResult, Stability, flutter_search
from .messages import describe

POLISH_STEPS = 8      # Newton steps on Re s(V) = 0; quadratic from the bracket: 3-4 suffice

@dataclass(frozen=True)
class ModalStructure:
    """The structure on its own modes: ``M = I``, ``D = 2 zeta Omega``, ``K = Omega^2``.

    Attributes
    ----------
    omega : (m,) natural circular frequencies [rad/s]; zeta : damping ratio of every mode.
    """

    omega: np.ndarray
    zeta: float

    @property
    def size(self) -> int:
        return len(self.omega)

    @property
    def mass(self) -> np.ndarray:
        return np.eye(self.size)

    @property
    def damping(self) -> np.ndarray:
        return np.diag(2.0 * self.zeta * self.omega)

    @property
    def stiffness(self) -> np.ndarray:
        return np.diag(self.omega**2)

    @property
    def vectors(self) -> np.ndarray:
        """Mass-normalised modes in these coordinates: the identity."""
        return np.eye(self.size)


@dataclass(frozen=True)
class QuasiSteady:
    """Quasi-steady forces ``rho V^2 Cq q + rho V Cqdot q_dot`` (eq. 16) as a pencil term.

    Every aerodynamic model of the engine gives the force matrix ``A(s, V)`` of
    ``P(s, V) = s^2 M + s D + K - A(s, V)``, its derivatives in ``s`` and ``V`` and a first-order
    state matrix whose eigenvalues are the roots (:class:`.rational.RationalForces` is the
    other, with aerodynamic lag states).
    """

    cq: np.ndarray
    cqdot: np.ndarray

    polish_tolerance: ClassVar[float] = 1e-13   # Newton's polish: to round-off

    def matrix(self, s: complex, speed: float, density: float) -> np.ndarray:
        aero_stiffness, aero_damping = scaled_forces(self.cq, self.cqdot, speed, density)
        return aero_stiffness + s * aero_damping

    def d_ds(self, s: complex, speed: float, density: float) -> np.ndarray:
        return density * speed * self.cqdot

    def d_dv(self, s: complex, speed: float, density: float) -> np.ndarray:
        return 2.0 * density * speed * self.cq + density * s * self.cqdot

    def state_matrix(self, structure, speed: float, density: float) -> np.ndarray:
        """(2m, 2m) first-order form; the first m states are the coordinates."""
        m = structure.size
        inverse_mass = np.linalg.inv(structure.mass)
        state = np.zeros((2 * m, 2 * m))
        state[:m, m:] = np.eye(m)
        aero_stiffness, aero_damping = scaled_forces(self.cq, self.cqdot, speed, density)
        state[m:, :m] = -inverse_mass @ (structure.stiffness - aero_stiffness)
        state[m:, m:] = -inverse_mass @ (structure.damping - aero_damping)
        return state


def _pencil(structure, aero, density: float, speed: float, s: complex) -> np.ndarray:
    return (s * s * structure.mass + s * structure.damping + structure.stiffness
            - aero.matrix(s, speed, density))


def _null_vectors(matrix: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Right ``u`` and left ``v`` (``v^T A = 0``) null vectors of a (nearly) singular A."""
    u_left, _, vh = np.linalg.svd(matrix)
    return vh[-1].conj(), u_left[:, -1].conj()


def _root_near(structure, aero, density: float, speed: float, near: complex) -> complex:
    """The eigenvalue of the first-order form nearest ``near``."""
    values = np.linalg.eigvals(aero.state_matrix(structure, speed, density))
    return complex(values[np.argmin(np.abs(values - near))])


def root_speed_derivative(structure, aero, density: float, speed: float, s: complex):
    """``ds/dV`` of the root ``s`` at ``speed`` for the aerodynamic model ``aero``
    (:class:`QuasiSteady` or a rational one), with its null vectors ``u``, ``v`` and the slope
    ``v^T dP/ds u`` (the denominator of every eigenvalue derivative)."""
    u, v = _null_vectors(_pencil(structure, aero, density, speed, s))
    slope = v @ ((2.0 * s * structure.mass + structure.damping
                  - aero.d_ds(s, speed, density)) @ u)
    by_speed = v @ (-aero.d_dv(s, speed, density) @ u)
    return -by_speed / slope, u, v, slope


def polish(structure, aero, density: float, speed: float, near: complex, mode: str,
           speed_max: float = np.inf) -> Stability:
    """Newton on ``Re s(V) = 0`` from a bracketed crossing at ``speed`` near root ``near``."""
    s = _root_near(structure, aero, density, speed, near)
    converged = False
    for iteration in range(1, POLISH_STEPS + 1):
        ds_dv = root_speed_derivative(structure, aero, density, speed, s)[0]
        step = -s.real / ds_dv.real
        if not np.isfinite(step):   # no transversal crossing here: the caller decides
            return Stability("flutter", np.nan, np.nan, mode or "", s, None, None, speed_max,
                             False, iteration)
        speed += step
        s = _root_near(structure, aero, density, speed, s + ds_dv * step)
        if abs(step) <= aero.polish_tolerance * speed:
            converged = True
            break
    _, u, v, _ = root_speed_derivative(structure, aero, density, speed, s)
    return Stability("flutter", float(speed), abs(s.imag) / (2.0 * np.pi), mode or "", s,
                     u, v, speed_max, converged, iteration)


def _bracketed(structure, aero, density: float, sweep: FlutterResult) -> Stability:
    """The sweep's own crossing (Brent's, to the search tolerance) as the critical point."""
    speed = sweep.flutter_speed
    s = _root_near(structure, aero, density, speed, 2j * np.pi * sweep.flutter_frequency_hz)
    right, left = _null_vectors(_pencil(structure, aero, density, speed, s))
    return Stability("flutter", speed, sweep.flutter_frequency_hz, sweep.critical_mode or "",
                     s, right, left, sweep.speed_max, sweep.converged, sweep.iterations)


def _divergence(structure, cq: np.ndarray, density: float, speed_max: float
                ) -> Stability | None:
    mode = divergence_mode(structure.stiffness, cq, density)
    if mode is None or mode[0] > speed_max:
        return None
    speed, right, left = mode
    return Stability("divergence", speed, 0.0, "static divergence", 0j, right, left,
                     speed_max)


def search(structure, cq: np.ndarray, cqdot: np.ndarray, density: float, speeds: np.ndarray,
           labels: list[str] | None = None, tolerance: float = 1e-4, stride: int = 1,
           past_crossing: bool = True) -> tuple[Stability, FlutterResult]:
    """The critical point of ``structure`` for fixed ``cq``, ``cqdot`` (m, m) at unit speed
    and density, searched over ``speeds`` [m/s], and the sweep's V-g data with its critical
    speed, frequency and divergence speed replaced by the polished ones (``stride``,
    ``past_crossing``: :func:`.flutter.flutter_search`'s; the divergence is the exact root
    for these coefficients either way)."""
    psi = structure.vectors
    cq_modal, cqdot_modal = psi.T @ cq @ psi, psi.T @ cqdot @ psi

    def aero_at(speed: float):
        return scaled_forces(cq_modal, cqdot_modal, speed, density)

    labels = labels or [f"mode {i + 1}" for i in range(structure.size)]
    sweep = flutter_search(structure.omega, structure.zeta, aero_at, speeds, labels, tolerance,
                           past_crossing=past_crossing, stride=stride)
    speed_max = sweep.speed_max
    divergence = _divergence(structure, cq, density, speed_max)
    flutter = None
    if sweep.flutter_speed == 0.0:      # unstable without air: nothing to polish
        flutter = Stability("flutter", 0.0, sweep.flutter_frequency_hz, sweep.critical_mode,
                            0j, None, None, speed_max, False, 0)
    elif sweep.flutter_speed is not None:
        flutter = polish(structure, QuasiSteady(cq, cqdot), density, sweep.flutter_speed,
                         2j * np.pi * sweep.flutter_frequency_hz, sweep.critical_mode,
                         speed_max)
        if not (abs(flutter.speed - sweep.flutter_speed)
                <= 10.0 * tolerance * sweep.flutter_speed):
            # Newton left the bracketed crossing (or gave no number): a crossing without a
            # simple transversal root, e.g. the frequency coalescence of an undamped system,
            # where Re s grows like sqrt(V - V_F); the bracketed speed stands
            flutter = _bracketed(structure, QuasiSteady(cq, cqdot), density, sweep)
    if divergence is not None and (flutter is None or divergence.speed < flutter.speed):
        point = divergence
    elif flutter is not None:
        point = flutter
    else:
        point = Stability("none", speed_max, 0.0, "", 0j, None, None, speed_max)
    flutter_speed = None if flutter is None else flutter.speed
    frequency = None if flutter is None else flutter.frequency_hz
    divergence_speed = None if divergence is None else divergence.speed
    result = replace(sweep, flutter_speed=flutter_speed, flutter_frequency_hz=frequency,
                     divergence_speed=divergence_speed,
                     converged=point.converged, iterations=point.iterations, stability=point,
                     message=describe(flutter_speed, frequency, sweep.critical_mode,
                                      divergence_speed, speed_max, float(speeds[0]),
                                      from_zero=sweep.unstable_from_zero))
    return point, result


SEARCH_STRIDE = 4     # a critical-speed search visits every 4th grid speed away from zero damping


def critical_speed(structure, cq: np.ndarray, cqdot: np.ndarray, density: float,
                   speeds: np.ndarray, labels: list[str] | None = None,
                   tolerance: float = 1e-4) -> Stability:
    """:func:`search`'s critical point alone: with no V-g table to fill, the sweep strides
    where every branch is well damped (:data:`SEARCH_STRIDE`) and stops past the crossing
    (the same point as the whole grid's; measured on the sizing study's problem: speeds
    equal to 1e-14, a third of the eigensolutions)."""
    return search(structure, cq, cqdot, density, speeds, labels, tolerance,
                  stride=SEARCH_STRIDE, past_crossing=False)[0]


def with_stability(result: FlutterResult) -> FlutterResult:
    """A sweep refined by Brent's method (the deformed geometry, whose coefficients change
    with the speed) with its :class:`Stability` (without eigenvectors)."""
    return replace(result, stability=_stability_of(result))


def _stability_of(result: FlutterResult) -> Stability:
    flutter, divergence = result.flutter_speed, result.divergence_speed
    if divergence is not None and (flutter is None or divergence < flutter):
        return Stability("divergence", divergence, 0.0, "static divergence", 0j, None, None,
                         result.speed_max, result.converged, result.iterations)
    if flutter is None:
        return Stability("none", result.speed_max, 0.0, "", 0j, None, None, result.speed_max,
                         result.converged, result.iterations)
    return Stability("flutter", flutter, result.flutter_frequency_hz, result.critical_mode
                     or "", 0j, None, None, result.speed_max, result.converged,
                     result.iterations)
