"""Critical speed of a reduced design and its semi-analytic design derivatives.

The flutter equation of a design on a fixed basis (:mod:`.reduced`) is the quadratic
eigenproblem

    P(s, V, x) u = [s^2 M~ + s (D~ - rho V Cqdot) + K~ - rho V^2 Cq] u = 0

with ``Cq``, ``Cqdot`` the aerodynamic matrices on the basis at unit speed and density.  With
right and left eigenvectors (``P u = 0``, ``v^T P = 0``) a simple eigenvalue moves as

    ds/dp = -v^T (dP/dp) u / (v^T dP/ds u),

so ``ds/dx = -v^T (s^2 dM~ + s dD~ + dK~) u / (...)`` and
``ds/dV = -v^T (-rho s Cqdot - 2 rho V Cq) u / (...)``.  The flutter speed is where the critical
root crosses the imaginary axis, ``Re s(V, x) = 0``; implicit differentiation gives
``dV/dx = -Re(ds/dx) / Re(ds/dV)``.  The crossing found by the tracked sweep is polished by
Newton's method on ``Re s(V) = 0`` to round-off, so finite differences of the speed can check
the derivative.

Static divergence, ``det(K~ - rho V^2 Cq) = 0``: ``Cq u = mu K~ u`` with the largest real
positive ``mu`` gives ``V_D = (rho mu)^-1/2`` and ``dmu/dx = -mu v^T dK~ u / (v^T K~ u)``.
The critical speed is the lower of the two; with neither below the search limit the point is
reported at the limit with a zero gradient (it cannot bind).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..aeroelastic.flutter import flutter_search
from ..aeroelastic.static import divergence_mode
from ..coupling.generalized import scaled_forces
from .reduced import ReducedStructure, damping_derivative

POLISH_STEPS = 8      # Newton steps on Re s(V) = 0; quadratic from the bracket: 3-4 suffice


@dataclass(frozen=True)
class CriticalPoint:
    """The critical instability of one design at one flight condition.

    Attributes
    ----------
    kind : ``flutter``, ``divergence`` or ``none`` (nothing below ``speed_max``).
    speed : critical speed [m/s] (``speed_max`` for ``none``).
    frequency_hz : flutter frequency (0 for divergence and none).
    mode : description of the branch that goes unstable.
    eigenvalue : the critical root ``s`` [1/s] at the crossing.
    right, left : (m,) eigenvectors on the basis (``P u = 0``, ``v^T P = 0``).
    speed_max : search limit [m/s].
    converged, iterations : whether the iteration that found the speed (Newton's polish of the
        crossing; the matched point on the deformed geometry) met its tolerance, and its
        steps.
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


def _pencil(reduced: ReducedStructure, cq: np.ndarray, cqdot: np.ndarray, density: float,
            speed: float, s: complex) -> np.ndarray:
    aero_stiffness, aero_damping = scaled_forces(cq, cqdot, speed, density)
    return (s * s * reduced.mass + s * (reduced.damping - aero_damping)
            + reduced.stiffness - aero_stiffness)


def _null_vectors(matrix: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Right ``u`` and left ``v`` (``v^T A = 0``) null vectors of a (nearly) singular A."""
    u_left, _, vh = np.linalg.svd(matrix)
    return vh[-1].conj(), u_left[:, -1].conj()


def _flutter_root(reduced: ReducedStructure, cq: np.ndarray, cqdot: np.ndarray,
                  density: float, speed: float, near: complex) -> complex:
    """The eigenvalue of the first-order form nearest ``near``."""
    m = reduced.size
    inverse_mass = np.linalg.inv(reduced.mass)
    state = np.zeros((2 * m, 2 * m))
    state[:m, m:] = np.eye(m)
    aero_stiffness, aero_damping = scaled_forces(cq, cqdot, speed, density)
    state[m:, :m] = -inverse_mass @ (reduced.stiffness - aero_stiffness)
    state[m:, m:] = -inverse_mass @ (reduced.damping - aero_damping)
    values = np.linalg.eigvals(state)
    return complex(values[np.argmin(np.abs(values - near))])


def _root_speed_derivative(reduced, cq, cqdot, density, speed, s):
    u, v = _null_vectors(_pencil(reduced, cq, cqdot, density, speed, s))
    slope = v @ ((2.0 * s * reduced.mass + reduced.damping - density * speed * cqdot) @ u)
    by_speed = v @ ((-density * s * cqdot - 2.0 * density * speed * cq) @ u)
    return -by_speed / slope, u, v, slope


def critical_speed(reduced: ReducedStructure, cq: np.ndarray, cqdot: np.ndarray,
                   density: float, speeds: np.ndarray, labels: list[str] | None = None,
                   tolerance: float = 1e-4) -> CriticalPoint:
    """Critical speed of the reduced design for aerodynamic matrices ``cq``, ``cqdot`` (m, m)
    on the basis at unit speed and density, searched over ``speeds`` [m/s]."""
    psi = reduced.vectors
    cq_modal, cqdot_modal = psi.T @ cq @ psi, psi.T @ cqdot @ psi

    def aero_at(speed: float):
        return scaled_forces(cq_modal, cqdot_modal, speed, density)

    labels = labels or [f"mode {i + 1}" for i in range(reduced.size)]
    result = flutter_search(reduced.omega, reduced.zeta, aero_at, speeds, labels, tolerance)
    speed_max = float(speeds[-1])
    divergence = _divergence(reduced, cq, density)
    flutter = None
    if result.flutter_speed is not None:
        flutter = _polish(reduced, cq, cqdot, density, result.flutter_speed,
                          2j * np.pi * result.flutter_frequency_hz, result.critical_mode)
    if divergence is not None and divergence.speed <= speed_max and (
            flutter is None or divergence.speed < flutter.speed):
        return replace(divergence, speed_max=speed_max)
    if flutter is not None:
        return replace(flutter, speed_max=speed_max)
    return CriticalPoint("none", speed_max, 0.0, "", 0j, None, None, speed_max)


def _polish(reduced, cq, cqdot, density, speed, near, mode) -> CriticalPoint:
    """Newton on ``Re s(V) = 0`` from the bracketed crossing."""
    s = _flutter_root(reduced, cq, cqdot, density, speed, near)
    converged = False
    for iteration in range(1, POLISH_STEPS + 1):
        ds_dv = _root_speed_derivative(reduced, cq, cqdot, density, speed, s)[0]
        step = -s.real / ds_dv.real
        speed += step
        s = _flutter_root(reduced, cq, cqdot, density, speed, s + ds_dv * step)
        if abs(step) <= 1e-13 * speed:
            converged = True
            break
    _, u, v, _ = _root_speed_derivative(reduced, cq, cqdot, density, speed, s)
    return CriticalPoint("flutter", float(speed), abs(s.imag) / (2.0 * np.pi), mode or "", s,
                         u, v, np.inf, converged, iteration)


def _divergence(reduced, cq, density) -> CriticalPoint | None:
    mode = divergence_mode(reduced.stiffness, cq, density)
    if mode is None:
        return None
    speed, right, left = mode
    return CriticalPoint("divergence", speed, 0.0, "static divergence", 0j, right, left, np.inf)


def speed_gradient(point: CriticalPoint, reduced: ReducedStructure, cq: np.ndarray,
                   cqdot: np.ndarray, density: float,
                   derivatives: list[tuple[np.ndarray, np.ndarray]]) -> np.ndarray:
    """d(critical speed)/d(parameter) for each ``(dK~, dM~)`` of ``derivatives`` [m/s per
    unit of the parameter]; zeros when nothing is critical below the limit."""
    gradient = np.zeros(len(derivatives))
    if point.kind == "none":
        return gradient
    u, v = point.right, point.left
    if point.kind == "divergence":
        # V_D = (rho mu)^-1/2, dmu = -mu v^T dK u / (v^T K u)
        mu = 1.0 / (density * point.speed**2)
        scale = v @ reduced.stiffness @ u
        for i, (d_stiffness, _) in enumerate(derivatives):
            d_mu = -mu * (v @ d_stiffness @ u) / scale
            gradient[i] = -0.5 * point.speed * d_mu / mu
        return gradient
    s, speed = point.eigenvalue, point.speed
    ds_dv, _, _, slope = _root_speed_derivative(reduced, cq, cqdot, density, speed, s)
    for i, (d_stiffness, d_mass) in enumerate(derivatives):
        d_damping = damping_derivative(reduced, d_stiffness, d_mass)
        ds_dp = -(v @ ((s * s * d_mass + s * d_damping + d_stiffness) @ u)) / slope
        gradient[i] = -ds_dp.real / ds_dv.real
    return gradient


def polish_crossing(reduced: ReducedStructure, cq: np.ndarray, cqdot: np.ndarray,
                    density: float, near: CriticalPoint) -> CriticalPoint:
    """The flutter crossing of slightly changed matrices, by Newton from ``near``'s root."""
    return replace(_polish(reduced, cq, cqdot, density, near.speed, near.eigenvalue,
                           near.mode), speed_max=near.speed_max)
