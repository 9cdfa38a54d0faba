"""The damping-margin requirement: every branch damped at least ``zeta_req`` up to ``V_D``.

CS 25.629 / FAR 25.629 ask for freedom from flutter to ``1.15 V_D`` (the critical-speed
constraint) and, in the accepted means of compliance (AC 25.629-1B), for a damping margin on
every branch up to ``V_D`` -- commonly structural damping ``g >= 0.03``, a damping ratio of
0.015.  Here that margin is one constraint per envelope point: at every speed ``V_k`` of a grid
up to ``V_D`` and every oscillatory root ``s_j = sigma + i omega`` (one of each conjugate pair)
of the reduced quasi-steady system, with the structure's own damping,

    c_jk = zeta_jk / zeta_req - 1 >= 0,        zeta = -sigma / |s|,

aggregated by the Kreisselmeier-Steinhauser function (a smooth lower bound of the smallest
``c_jk``, conservative by at most ``log(count) / weight``)

    g = c_min - log(sum_jk exp(-weight (c_jk - c_min))) / weight,

and its derivative ``dg/dx = sum_jk w_jk dc_jk/dx`` with the softmax weights ``w_jk``.  Each
root's derivative is exact: ``ds/dx = y^H dA x / (y^H x)`` with the right and left eigenvectors
of the first-order state matrix ``A``, whose lower blocks ``-M~^-1 (K~ - rho V^2 Cq)`` and
``-M~^-1 (D~ - rho V Cqdot)`` change with the design through ``dK~``, ``dM~`` and the modal
damping's ``dD~`` (the aerodynamics on the fixed Ritz basis do not).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import linalg

from ..aeroelastic.stability import QuasiSteady
from .reduced import ReducedStructure, damping_derivative

KS_WEIGHT = 100.0     # on c normalised by zeta_req: 160 equal terms cost 5 % of the margin
OSCILLATORY = 1e-6    # |omega| / |s| below this: a real (non-oscillatory) root, not a branch
CUTOFF = 36.0         # KS weights below exp(-36) = 2e-16 of the largest: no gradient term


@dataclass(frozen=True)
class DampingMargin:
    """The damping-margin constraint of one envelope point.

    value : KS aggregate of ``zeta / zeta_req - 1`` over branches and speeds (>= 0: met);
    gradient : (n,) its derivative per design variable;
    lowest : the smallest damping ratio found, at ``speed`` [m/s] on the branch oscillating
        at ``frequency_hz``.
    """

    value: float
    gradient: np.ndarray
    lowest: float
    speed: float
    frequency_hz: float


def damping_speeds(dive_speed: float, count: int) -> np.ndarray:
    """The grid on which the margin is asked: ``count`` speeds up to ``V_D`` [m/s]."""
    return np.linspace(dive_speed / count, dive_speed, count)


def damping_margin(reduced: ReducedStructure, cq: np.ndarray, cqdot: np.ndarray,
                   density: float, speeds: np.ndarray, required: float,
                   derivatives: list[tuple[np.ndarray, np.ndarray]],
                   weight: float = KS_WEIGHT) -> DampingMargin:
    """The aggregated damping margin of the reduced system (quasi-steady ``Cq``, ``Cqdot``
    per ``rho V^2``, ``rho V``) at ``speeds`` [m/s], for the required damping ratio
    ``required``; ``derivatives`` the ``(dK~, dM~)`` of each design variable.

    The roots at every speed come from the eigenvalues alone; the eigenvectors, and the
    derivatives, only where a root's KS weight is above ``exp(-CUTOFF)`` of the largest: the
    other terms of the gradient are below round-off.  That saves most of the work where the
    margin binds on a few branches; where every branch sits near the structural damping (the
    main job's margin, which does not bind) nearly every root keeps its term."""
    m = reduced.size
    aero = QuasiSteady(cq, cqdot)
    states = [aero.state_matrix(reduced, float(speed), density) for speed in speeds]
    roots = []
    for state in states:
        values = np.linalg.eigvals(state)
        roots.append(values[values.imag > OSCILLATORY * np.abs(values)])
    if not any(len(values) for values in roots):
        return DampingMargin(np.inf, np.zeros(len(derivatives)), np.inf, np.nan, np.nan)
    smallest = min(float((_ratios(values) / required - 1.0).min())
                   for values in roots if len(values))
    inverse_mass = np.linalg.inv(reduced.mass)
    d_damping = [damping_derivative(reduced, d_k, d_m) for d_k, d_m in derivatives]
    slopes = []
    for k, state in enumerate(states):
        slope = np.zeros((len(derivatives), len(roots[k])))
        if len(roots[k]) and (_ratios(roots[k]) / required - 1.0).min() \
                <= smallest + CUTOFF / weight:
            roots[k], slope = _root_slopes(state, m, inverse_mass, derivatives, d_damping,
                                           required, smallest + CUTOFF / weight)
        slopes.append(slope)
    ratios = [_ratios(values) for values in roots]
    where = [(float(speed), float(w / (2.0 * np.pi)))
             for speed, values in zip(speeds, roots) for w in values.imag]
    zeta = np.concatenate(ratios)
    d_zeta = np.concatenate(slopes, axis=1)
    margins = zeta / required - 1.0
    lowest = int(np.argmin(margins))
    shifted = np.exp(-weight * (margins - margins[lowest]))
    value = margins[lowest] - np.log(shifted.sum()) / weight
    gradient = d_zeta @ (shifted / shifted.sum()) / required
    return DampingMargin(float(value), gradient, float(zeta[lowest]), *where[lowest])


def _ratios(values: np.ndarray) -> np.ndarray:
    """Damping ratios ``-sigma / |s|`` of roots ``s`` (r,)."""
    return -values.real / np.abs(values)


def _root_slopes(state: np.ndarray, m: int, inverse_mass: np.ndarray, derivatives,
                 d_damping, required: float, below: float) -> tuple[np.ndarray, np.ndarray]:
    """The oscillatory roots (r,) of the state matrix (2m, 2m) with their eigenvectors, and
    ``d zeta / dx`` (n, r) of those whose margin ``zeta / required - 1`` is at most
    ``below`` (zero for the others, whose KS weight is below round-off)."""
    values, left, right = linalg.eig(state, left=True, right=True)
    keep = values.imag > OSCILLATORY * np.abs(values)
    values, left, right = values[keep], left[:, keep], right[:, keep]
    slope = np.zeros((len(derivatives), len(values)))
    near = np.flatnonzero(_ratios(values) / required - 1.0 <= below)
    if not len(near) or not derivatives:
        return values, slope
    left, right, near_values = left[:, near], right[:, near], values[near]
    stiffness_part = -state[m:, :m]          # M~^-1 (K~ - rho V^2 Cq)
    damping_part = -state[m:, m:]            # M~^-1 (D~ - rho V Cqdot)
    lower_left, upper_right, lower_right = left[m:].conj(), right[:m], right[m:]
    normal = np.einsum("ir,ir->r", left.conj(), right)
    d_values = np.empty((len(derivatives), len(near)), dtype=complex)
    for i, ((d_k, d_m), d_d) in enumerate(zip(derivatives, d_damping)):
        # d(M^-1 X) = M^-1 (dX - dM M^-1 X); the lower blocks of A are -M^-1 X
        d_lower_k = -inverse_mass @ (d_k - d_m @ stiffness_part)
        d_lower_d = -inverse_mass @ (d_d - d_m @ damping_part)
        d_values[i] = (np.einsum("ir,ij,jr->r", lower_left, d_lower_k, upper_right)
                       + np.einsum("ir,ij,jr->r", lower_left, d_lower_d, lower_right)
                       ) / normal
    sigma, omega, size = near_values.real, near_values.imag, np.abs(near_values)
    # zeta = -sigma / |s|: d zeta = -(omega^2 d sigma - sigma omega d omega) / |s|^3
    slope[:, near] = -(omega**2 * d_values.real - sigma * omega * d_values.imag) / size**3
    return values, slope
