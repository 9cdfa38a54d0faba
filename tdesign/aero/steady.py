"""Steady vortex-lattice solution at finite angles (eq. 5-10).

``A G = B0`` with ``B0_j = -V_inf . n_j`` gives the ring circulations; Zhukovsky's formula
``F_k = rho (V_inf + V_ind(R_k)) x L_k Gamma_k`` on every bound and trailing filament, with the
full local velocity at its centre, gives lift *and* induced drag in the near field.  The LU
factors of ``A`` are kept so every further right-hand side (each mode's velocity and rotation
terms of eq. 7) costs two triangular solves.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as linalg

from .biot_savart import (induced_velocities, influence_matrix, pairwise_segment_velocities,
                          ring_velocity_matrix)
from .flight import FlightCondition
from .lattice import VortexLattice, goethert_stretch


@dataclass(frozen=True)
class AerodynamicSystem:
    """A lattice with its influence matrix ``A`` (N, N) [1/m] and LU factors."""

    lattice: VortexLattice
    influence: np.ndarray
    lu_factors: tuple[np.ndarray, np.ndarray]

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """Ring circulations for right-hand side(s) ``rhs`` (N,) or (N, m) [m/s]."""
        return linalg.lu_solve(self.lu_factors, rhs, check_finite=False)


@dataclass(frozen=True)
class KernelGeometry:
    """The lattice's points as the Biot-Savart kernels see them: stretched along the
    freestream by :func:`.lattice.goethert_stretch` at the lattice's Mach number (the
    physical ones at M = 0), and the stretch ``T`` (3, 3) that maps a kernel velocity back.

    Attributes: collocation (N, 3), normals (N, 3) (``T n``: ``n . T v = (T n) . v``),
    segment_start, segment_end, segment_centres (S, 3), wake_start (W, 3) [m]; ``stretch``
    None at M = 0.
    """

    collocation: np.ndarray
    normals: np.ndarray
    segment_start: np.ndarray
    segment_end: np.ndarray
    segment_centres: np.ndarray
    wake_start: np.ndarray
    stretch: np.ndarray | None

    def velocity(self, kernel_velocity: np.ndarray, axis: int = -1) -> np.ndarray:
        """The physical velocity of a kernel's, whose xyz run along ``axis``."""
        if self.stretch is None:
            return kernel_velocity
        return np.moveaxis(np.tensordot(kernel_velocity, self.stretch, axes=([axis], [0])),
                           -1, axis)


def kernel_geometry(lattice: VortexLattice) -> KernelGeometry:
    """:class:`KernelGeometry` of ``lattice`` (kept on it: a cache, not state)."""
    cached = lattice.__dict__.get("_kernel_geometry")
    if cached is not None:
        return cached
    if lattice.mach == 0.0:
        geometry = KernelGeometry(lattice.collocation, lattice.normals, lattice.segment_start,
                                  lattice.segment_end, lattice.segment_centres,
                                  lattice.wake_start, None)
    else:
        stretch = goethert_stretch(lattice.wake_direction, lattice.mach)
        geometry = KernelGeometry(lattice.collocation @ stretch, lattice.normals @ stretch,
                                  lattice.segment_start @ stretch,
                                  lattice.segment_end @ stretch,
                                  lattice.segment_centres @ stretch,
                                  lattice.wake_start @ stretch, stretch)
    object.__setattr__(lattice, "_kernel_geometry", geometry)
    return geometry


def aerodynamic_system(lattice: VortexLattice) -> AerodynamicSystem:
    """Build and LU-factor the influence matrix of eq. (6) (compressible: in the stretched
    space, :func:`kernel_geometry`)."""
    kernel = kernel_geometry(lattice)
    influence = influence_matrix(
        kernel.collocation, lattice.collocation_cores, kernel.normals, kernel.segment_start,
        kernel.segment_end, lattice.segment_rings, lattice.segment_signs, kernel.wake_start,
        lattice.wake_direction, lattice.wake_rings, lattice.wake_signs, lattice.n_rings)
    lu_factors = linalg.lu_factor(influence, overwrite_a=False, check_finite=False)
    return AerodynamicSystem(lattice=lattice, influence=influence, lu_factors=lu_factors)


def velocities_at_segments(lattice: VortexLattice, ring_gamma: np.ndarray) -> np.ndarray:
    """Induced velocities at filament centres for ring circulations ``ring_gamma``.

    Parameters
    ----------
    ring_gamma : (N,) or (N, m) ring circulations [m^2/s].

    Returns
    -------
    (S, 3) or (S, m, 3) induced velocities [m/s].
    """
    gamma = np.asarray(ring_gamma, dtype=float)
    single = gamma.ndim == 1
    gamma2 = gamma[:, None] if single else gamma
    kernel = kernel_geometry(lattice)
    velocity = induced_velocities(
        kernel.segment_centres, lattice.segment_cores, kernel.segment_start,
        kernel.segment_end, lattice.segment_map @ gamma2, kernel.wake_start,
        lattice.wake_direction, lattice.wake_map @ gamma2)
    viewer, seen, twin_velocity = _twin_velocities(lattice)
    if viewer.size:
        filament_gamma = lattice.segment_map @ gamma2
        np.subtract.at(velocity, viewer,
                       twin_velocity[:, None, :] * filament_gamma[seen][:, :, None])
    velocity = kernel.velocity(velocity)
    return velocity[:, 0, :] if single else velocity


def _twin_velocities(lattice: VortexLattice) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Viewer and seen filament of every twin pair, and the unit-circulation velocity."""
    twins = lattice.segment_twins
    if twins.size == 0:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64), np.zeros((0, 3))
    viewer, seen = twins[:, 0], twins[:, 1]
    kernel = kernel_geometry(lattice)      # kernel (stretched) velocities, as the callers'
    velocity = pairwise_segment_velocities(kernel.segment_centres[viewer],
                                           lattice.segment_cores[viewer],
                                           kernel.segment_start[seen], kernel.segment_end[seen])
    return viewer, seen, velocity


def velocities_at_segments_blocked(lattice: VortexLattice, ring_gamma: np.ndarray,
                                   block_bytes: float = 64e6) -> np.ndarray:
    """Induced velocities at filament centres for many circulation vectors, (S, m, 3) [m/s].

    The velocity-per-unit-ring-circulation operator is built for a block of filament centres
    at a time (at most ``block_bytes``) and contracted at once with a BLAS product, so the full
    (S, 3, N) tensor is never held.

    Parameters
    ----------
    ring_gamma : (N, m) ring circulations [m^2/s].
    """
    gamma = np.asarray(ring_gamma, dtype=float)
    n_segments, n_rings, n_cases = lattice.n_segments, lattice.n_rings, gamma.shape[1]
    result = np.empty((n_segments, n_cases, 3))
    block = max(1, int(block_bytes // (24 * n_rings)))
    kernel = kernel_geometry(lattice)
    centres, cores = kernel.segment_centres, lattice.segment_cores
    for first in range(0, n_segments, block):
        last = min(first + block, n_segments)
        operator = ring_velocity_matrix(
            centres[first:last], cores[first:last], kernel.segment_start, kernel.segment_end,
            lattice.segment_rings, lattice.segment_signs, kernel.wake_start,
            lattice.wake_direction, lattice.wake_rings, lattice.wake_signs, n_rings)
        _remove_twins(operator, lattice, first, last)
        operator = kernel.velocity(operator, axis=1)
        product = operator.reshape(-1, n_rings) @ gamma            # (P*3, m)
        result[first:last] = product.reshape(last - first, 3, n_cases).transpose(0, 2, 1)
    return result


def _remove_twins(operator: np.ndarray, lattice: VortexLattice, first: int, last: int) -> None:
    """Take the twins' share out of a (P, 3, N) operator block of filament centres."""
    viewer, seen, velocity = _twin_velocities(lattice)
    inside = (viewer >= first) & (viewer < last)
    for v, s, u in zip(viewer[inside], seen[inside], velocity[inside]):
        for ring, sign in zip(lattice.segment_rings[s], lattice.segment_signs[s]):
            if ring >= 0:
                operator[v - first, :, ring] -= sign * u


@dataclass(frozen=True)
class SteadyState:
    """The steady solution about which the forces are later linearised.

    Attributes
    ----------
    lattice : the geometry actually used (deflections and setting applied).
    condition : the flight condition.
    ring_gamma : (N,) ring circulations ``G0`` [m^2/s].
    segment_gamma : (S,) net filament circulations [m^2/s].
    segment_velocity : (S, 3) local velocity ``V_inf + V_ind`` at filament centres [m/s].
    segment_forces : (S, 3) Zhukovsky force on each filament [N].
    """

    lattice: VortexLattice
    condition: FlightCondition
    ring_gamma: np.ndarray
    segment_gamma: np.ndarray
    segment_velocity: np.ndarray
    segment_forces: np.ndarray

    @property
    def force(self) -> np.ndarray:
        """Total aerodynamic force (3,) [N], body axes."""
        return self.segment_forces.sum(axis=0)

    def moment(self, point: np.ndarray) -> np.ndarray:
        """Total moment (3,) [N m] about ``point`` (3,) [m]."""
        arm = self.lattice.segment_centres - np.asarray(point, dtype=float)
        return np.cross(arm, self.segment_forces).sum(axis=0)

    def ring_forces(self) -> np.ndarray:
        """(N, 3) forces [N] per ring: a shared filament's force is split evenly."""
        lattice = self.lattice
        shared = lattice.segment_rings[:, 1] >= 0
        weight = np.where(shared, 0.5, 1.0)
        forces = np.zeros((lattice.n_rings, 3))
        np.add.at(forces, lattice.segment_rings[:, 0], weight[:, None] * self.segment_forces)
        np.add.at(forces, lattice.segment_rings[shared, 1],
                  0.5 * self.segment_forces[shared])
        return forces


def zhukovsky_forces(lattice: VortexLattice, density: float, local_velocity: np.ndarray,
                     segment_gamma: np.ndarray) -> np.ndarray:
    """Eq. (9)-(10): ``rho W_k x L_k Gamma_k`` per filament, (S, 3) [N].

    Parameters
    ----------
    local_velocity : (S, 3) velocity at filament centres [m/s].
    segment_gamma : (S,) net filament circulations [m^2/s].
    """
    return density * np.cross(local_velocity, lattice.segment_vectors) * segment_gamma[:, None]


def solve_steady(system: AerodynamicSystem, condition: FlightCondition) -> SteadyState:
    """Steady circulation and filament forces for a flight condition.

    The lattice (its wake direction and deflections) must have been built for ``condition``;
    :func:`tdesign.aero.analysis.steady_analysis` does that from a geometry.
    """
    lattice = system.lattice
    freestream = condition.freestream
    rhs = -lattice.normals @ freestream
    ring_gamma = system.solve(rhs)
    segment_gamma = lattice.segment_map @ ring_gamma
    local_velocity = freestream + velocities_at_segments(lattice, ring_gamma)
    forces = zhukovsky_forces(lattice, condition.density, local_velocity, segment_gamma)
    return SteadyState(lattice=lattice, condition=condition, ring_gamma=ring_gamma,
                       segment_gamma=segment_gamma, segment_velocity=local_velocity,
                       segment_forces=forces)


def trefftz_drag(lattice: VortexLattice, ring_gamma: np.ndarray, density: float) -> float:
    """Induced drag [N] from the far wake (Trefftz plane normal to the freestream).

    Far downstream each whisker is a 2-D point vortex; the wake sheet's normal wash there is
    twice that at the lifting line, so ``D = (rho / 2) sum_s Gamma_s (v_T(m_s) x l_s) . e`` over
    the shedding-line filaments ``l_s`` (bound sense) with the strip circulations ``Gamma_s``.

    Parameters
    ----------
    ring_gamma : (N,) ring circulations [m^2/s].
    """
    direction = lattice.wake_direction
    whisker_gamma = lattice.wake_map @ ring_gamma
    midpoints = 0.5 * (lattice.shedding_start + lattice.shedding_end)
    lengths = lattice.shedding_end - lattice.shedding_start
    cores = lattice.core_fraction * np.linalg.norm(lengths, axis=1)
    relative = midpoints[:, None, :] - lattice.wake_start[None, :, :]
    relative -= (relative @ direction)[..., None] * direction
    distance2 = np.einsum("twk,twk->tw", relative, relative)
    swirl = np.cross(direction, relative) / (
        2.0 * np.pi * np.sqrt(distance2**2 + cores[:, None] ** 4))[..., None]
    velocity = np.einsum("twk,w->tk", swirl, whisker_gamma)
    strip_gamma = ring_gamma[lattice.shedding_rings]
    return float(0.5 * density * np.sum(strip_gamma * (np.cross(velocity, lengths) @ direction)))
