"""Linearised quasi-steady forces about a steady state (eq. 4-8 and 11-12).

For small motions given column by column (a column is a unit amplitude, or a unit rate, of one
generalized coordinate) the right-hand sides of eq. (7) are

    B^phi_j = -V_inf . (phi(P_j) x n_j),        B^v_j = u_dot(P_j) . n_j,

the circulations ``G^phi = A^-1 B^phi``, ``G^v = A^-1 B^v`` and the filament forces of eq. (12):

    F^{0phi} = rho W0 x L Gamma^phi               F^{0v} = rho W0 x L Gamma^v
    F^{phi0} = rho [V^phi x L + W0 x (phi x L)] Gamma0
    F^{v0}   = rho [V^v - u_dot] x L Gamma0

with ``W0 = V_inf + V_ind(G0)`` at the filament centre.  The paper writes ``V_inf x (phi x L)`` in
``F^{phi0}``; the induced part ``V_ind(G0) x (phi x L) Gamma0`` is of the same order as the
induced-drag terms the method exists to keep, and with it the terms are the exact derivative of
the steady forces with the influence coefficients frozen (which the tests check), so it is kept.

``classical`` is the traditional small-angle linearisation of refs. 2-4 on the same code path:
the perturbation problem sees the freestream along -x (alpha = beta = 0, wake along -x) and no
steady loading: ``W0 -> V_inf`` and the ``Gamma0`` terms vanish, so no induced-drag work.

``corrected`` is eq. (12) plus the rotation of the steady induced velocity with the surface,
``rho Gamma0 (phi x V_ind(G0)) x L``: the frozen influence coefficients keep ``V_ind`` fixed in
space, so eq. (12) alone is not invariant under a rigid rotation of a loaded lattice; with the
term a rigid rotation is exact.  ``exact`` differentiates the nonlinear steady forces with the
lattice rebuilt on the displaced geometry (``tdesign.coupling.generalized``); here it stands for
its damping part, which is eq. (12)'s (velocities act on the base geometry).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from .steady import AerodynamicSystem, SteadyState, velocities_at_segments_blocked

Linearization = Literal["full", "classical", "corrected", "exact"]
LINEARIZATIONS = ("full", "classical", "corrected", "exact")


@dataclass(frozen=True)
class LinearisedForces:
    """Filament forces per unit column amplitude (``stiffness``) and rate (``damping``).

    Attributes
    ----------
    stiffness : (S, 3, m) ``F^{0phi} + F^{phi0}`` per unit amplitude [N].
    damping : (S, 3, m) ``F^{0v} + F^{v0}`` per unit rate [N s].
    """

    stiffness: np.ndarray
    damping: np.ndarray


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cross product over axis 1 of (n, 3, m) arrays (or (n, 3) broadcast to them)."""
    if a.ndim == 2:
        a = a[:, :, None]
    if b.ndim == 2:
        b = b[:, :, None]
    return np.cross(a, b, axis=1)


def linearised_forces(system: AerodynamicSystem, state: SteadyState,
                      collocation_rotation: np.ndarray, collocation_velocity: np.ndarray,
                      segment_rotation: np.ndarray, segment_velocity: np.ndarray,
                      linearization: Linearization = "full") -> LinearisedForces:
    """Eq. (12) forces for m columns of motion.

    Parameters
    ----------
    system : the aerodynamic system the perturbations are solved on (for ``classical``, the
        lattice built for the freestream along -x).
    state : the steady state (``G0``, ``W0``) -- ignored by ``classical`` except for density.
    collocation_rotation, collocation_velocity : (N, 3, m) rotation vector [rad] per unit
        amplitude and velocity [m/s] per unit rate at the collocation points.
    segment_rotation, segment_velocity : (S, 3, m) the same at filament centres.
    linearization : ``full`` (the paper's), ``classical``, ``corrected`` (with the rotation
        of the steady induced velocity) or ``exact`` (here: as ``full``).
    """
    lattice = system.lattice
    density = state.condition.density
    speed = state.condition.speed
    if linearization == "classical":
        freestream = np.array([-speed, 0.0, 0.0])
        local = np.broadcast_to(freestream, (lattice.n_segments, 3))
    else:
        freestream = state.condition.freestream
        local = state.segment_velocity
    normals = lattice.normals
    vectors = lattice.segment_vectors
    b_phi = -np.einsum("nk,nkm->nm", np.cross(normals, freestream), collocation_rotation)
    b_vel = np.einsum("nk,nkm->nm", normals, collocation_velocity)
    g_phi = system.solve(b_phi)
    g_vel = system.solve(b_vel)
    segment_map = lattice.segment_map
    gamma_phi = segment_map @ g_phi                      # (S, m)
    gamma_vel = segment_map @ g_vel
    local_cross_l = np.cross(local, vectors)             # (S, 3)
    stiffness = density * local_cross_l[:, :, None] * gamma_phi[:, None, :]
    damping = density * local_cross_l[:, :, None] * gamma_vel[:, None, :]
    if linearization != "classical":
        gamma0 = state.segment_gamma[:, None, None]
        m = g_phi.shape[1]
        # one pass of the blocked operator serves both sets of circulations
        both = velocities_at_segments_blocked(lattice, np.hstack([g_phi, g_vel]))
        v_phi = both[:, :m].transpose(0, 2, 1)                          # (S, 3, m)
        v_vel = both[:, m:].transpose(0, 2, 1)
        rotated = _cross(segment_rotation, vectors)
        stiffness = stiffness + density * gamma0 * (_cross(v_phi, vectors)
                                                    + _cross(local, rotated))
        damping = damping + density * gamma0 * _cross(v_vel - segment_velocity, vectors)
        if linearization == "corrected":
            induced = local - freestream                                # V_ind(G0), (S, 3)
            stiffness = stiffness + density * gamma0 * _cross(_cross(segment_rotation, induced),
                                                              vectors)
    return LinearisedForces(stiffness=stiffness, damping=damping)
