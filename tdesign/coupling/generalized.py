"""Generalized aerodynamic forces of eq. (16): ``C0``, ``Cq``, ``Cqdot``.

They are first formed on the nodal DOFs of the structure (``PhysicalAeroMatrices``), at unit
speed and density, about a base state (geometry with setting, deflections and -- for the
deformed geometry -- the static displacement ``U0``; alpha, beta).  Projecting on any set of
modes is then ``Phi^T K_a Phi``; a structural design change with the same geometry reuses them.

Scaling (for a fixed geometry): ``G0`` and ``G^phi`` scale with U, ``G^v`` does not, so
``C0, Cq ~ rho U^2`` and ``Cqdot ~ rho U``.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Callable

import numpy as np

from ..aero.analysis import steady_lattice
from ..aero.flight import FlightCondition
from ..aero.lattice import VortexLattice, build_lattice
from ..aero.linearised import LINEARIZATIONS, Linearization, linearised_forces
from ..aero.steady import AerodynamicSystem, SteadyState, aerodynamic_system, solve_steady
from ..errors import InputError
from ..structure.assembly import Assembly, assemble
from .model import AeroelasticModel
from .transfer import LatticeCoupling, couple


@dataclass(frozen=True)
class PhysicalAeroMatrices:
    """Aerodynamic generalized forces on nodal DOFs at unit speed and density.

    Attributes
    ----------
    dofs : (n,) global structural DOFs that carry aerodynamic points (the others get nothing).
    force : (n,) steady generalized force ``Q0`` [N, N m].
    stiffness : (n, n) ``dQ/dx`` from ``F^{0phi} + F^{phi0}`` [N/m, ...].
    damping : (n, n) ``dQ/dx_dot`` from ``F^{0v} + F^{v0}`` [N s/m, ...].
    linearization : ``full`` or ``classical``.
    condition : the base flight condition (its speed and density are 1).
    state : the steady state at unit speed and density.
    coupling : how the lattice hangs on the structure.
    """

    dofs: np.ndarray
    force: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    linearization: str
    condition: FlightCondition
    state: SteadyState
    coupling: LatticeCoupling

    def project(self, shapes: np.ndarray) -> "GeneralizedForces":
        """Generalized forces on modes ``shapes`` (n_dof, n_modes) (full nodal DOFs)."""
        phi = shapes[self.dofs]
        return GeneralizedForces(C0=phi.T @ self.force, Cq=phi.T @ self.stiffness @ phi,
                                 Cqdot=phi.T @ self.damping @ phi,
                                 linearization=self.linearization, condition=self.condition)


@dataclass(frozen=True)
class GeneralizedForces:
    """``C0`` (n,), ``Cq`` (n, n), ``Cqdot`` (n, n) at unit speed and density (eq. 16)."""

    C0: np.ndarray
    Cq: np.ndarray
    Cqdot: np.ndarray
    linearization: str
    condition: FlightCondition

    def at(self, speed: float, density: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(C0, Cq, Cqdot)`` at speed [m/s] and density [kg/m^3]."""
        return (density * speed**2 * self.C0, *scaled_forces(self.Cq, self.Cqdot, speed,
                                                             density))


def scaled_forces(cq: np.ndarray, cqdot: np.ndarray | None, speed: float, density: float
                  ) -> tuple[np.ndarray, np.ndarray | None]:
    """``(rho U^2 Cq, rho U Cqdot)`` from the unit-speed, unit-density matrices (the geometry
    fixed, ``G0`` and ``Gphi`` scale with U and ``Gv`` does not: eq. 16): the one place the
    forces are scaled to a speed and a density (``cqdot`` None: the stiffness alone)."""
    return density * speed**2 * cq, None if cqdot is None else density * speed * cqdot


def _unit_condition(condition: FlightCondition) -> FlightCondition:
    return replace(condition, speed=1.0, density=1.0)


@dataclass(frozen=True)
class LinearisationBase:
    """Everything eq. 12 needs about one base state, at unit speed and density.

    Attributes
    ----------
    condition : the base condition with speed = density = 1.
    linearization : ``full`` or ``classical``.
    state : steady solution on the base lattice (``G0``, forces).
    coupling : links of the base lattice to the structure.
    perturbation_system, perturbation_coupling : the system the small motions are solved on
        (the base lattice itself for ``full``; for ``classical`` the same planform with the
        freestream and wake along -x) and its links.
    n_dof : number of nodal DOFs of the structure.
    rebuild : nodal displacement (n_dof,) -> the lattice of the base geometry displaced by it
        (the finite rigid-link map from the undeformed lattice); what ``exact`` differentiates.
    """

    condition: FlightCondition
    linearization: str
    state: SteadyState
    coupling: LatticeCoupling
    perturbation_system: AerodynamicSystem
    perturbation_coupling: LatticeCoupling
    n_dof: int
    rebuild: Callable[[np.ndarray], VortexLattice] | None = None

    def steady_force(self, motions: np.ndarray) -> np.ndarray:
        """Generalized steady force ``Q0`` (m,) on ``motions`` (n_dof, m), Lagrangian (the
        motions taken at the base points)."""
        moving = self.coupling.segments.displacement_matrix(self.n_dof) @ motions
        return moving.T @ self.state.segment_forces.reshape(-1)

    def linearise(self, motions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(dQ/dq, dQ/dq_dot)`` (m, m) for generalized coordinates ``q`` with nodal motion
        ``motions @ q`` (``motions``: (n_dof, m), e.g. mode shapes or a DOF selection)."""
        links = self.perturbation_coupling
        n = self.n_dof

        def at(matrix):
            return (matrix @ motions).reshape(-1, 3, motions.shape[1])

        forces = linearised_forces(
            self.perturbation_system, self.state,
            at(links.collocation.rotation_matrix(n)), at(links.collocation.displacement_matrix(n)),
            at(links.segments.rotation_matrix(n)), at(links.segments.displacement_matrix(n)),
            self.linearization)
        moving = links.segments.displacement_matrix(n) @ motions        # (3S, m)
        m = motions.shape[1]
        stiffness = (self.exact_stiffness(motions) if self.linearization == "exact"
                     else moving.T @ forces.stiffness.reshape(-1, m))
        return stiffness, moving.T @ forces.damping.reshape(-1, m)

    def exact_stiffness(self, motions: np.ndarray, relative_step: float = 1e-5) -> np.ndarray:
        """``dQ/dq`` (m, m) of the nonlinear steady forces by central differences: per column,
        the lattice rebuilt on the geometry displaced by ``+-h motions[:, k]`` (influence
        coefficients, wake-shedding points and steady induced velocity all moving), solved
        and its forces taken on the motions at the base points (Lagrangian).  The step puts
        the largest point displacement at ``relative_step`` times the lattice's size, between
        the truncation error (~ step^2) and the round-off (~ eps / step): on the reference
        T-tail halving or doubling it changes the matrix by less than 2e-7 of its norm."""
        if self.rebuild is None:
            raise InputError("the exact linearisation needs the lattice's rebuild map",
                             field="linearization")
        moving = self.coupling.segments.displacement_matrix(self.n_dof) @ motions
        points = self.state.lattice.segment_centres
        size = float(np.ptp(points, axis=0).max())
        result = np.zeros((motions.shape[1], motions.shape[1]))
        for k in range(motions.shape[1]):
            largest = float(np.abs(moving[:, k]).max())
            if largest == 0.0:
                continue
            step = relative_step * size / largest
            forces = []
            for sign in (1.0, -1.0):
                lattice = self.rebuild(sign * step * motions[:, k])
                state = solve_steady(aerodynamic_system(lattice), self.condition)
                forces.append(moving.T @ state.segment_forces.reshape(-1))
            result[:, k] = (forces[0] - forces[1]) / (2.0 * step)
        return result


def linearisation_base(model: AeroelasticModel, condition: FlightCondition,
                       linearization: Linearization, assembly: Assembly,
                       lattice: VortexLattice | None = None,
                       reference: LatticeCoupling | None = None,
                       node_positions: np.ndarray | None = None,
                       rebuild: Callable[[np.ndarray], VortexLattice] | None = None
                       ) -> LinearisationBase:
    """Base lattice, steady state and couplings for linearising about ``condition``.

    ``lattice`` is the base geometry when given (e.g. statically deformed, built for the
    condition's freestream); otherwise the model's own, deflected, with the wake along V_inf.
    For a deformed lattice, ``reference`` (the undeformed coupling) keeps the ownership,
    ``node_positions`` (n_nodes, 3) gives the moved nodes for the rigid-link offsets and
    ``rebuild`` the lattice at a further displacement (default for the model's own lattice:
    its coupling's finite map).
    """
    if linearization not in LINEARIZATIONS:
        raise InputError(f"expected one of {', '.join(LINEARIZATIONS)}", field="linearization")
    unit = _unit_condition(condition)
    if lattice is None:
        lattice = steady_lattice(model.geometry, unit, model.core_fraction)
    system = aerodynamic_system(lattice)
    state = solve_steady(system, unit)
    coupling = couple(lattice, assembly, reference, node_positions)
    if linearization == "classical":
        # the same planform seen by a freestream and wake along -x, without steady loading
        plain = build_lattice(lattice.mesh, np.array([-1.0, 0.0, 0.0]), model.core_fraction,
                              lattice.segment_twins, lattice.mach)
        perturbation_system = aerodynamic_system(plain)
        perturbation_coupling = couple(plain, assembly, reference, node_positions)
    else:
        perturbation_system, perturbation_coupling = system, coupling
    if rebuild is None and reference is None:
        def rebuild(displacement: np.ndarray, base=lattice, links=coupling) -> VortexLattice:
            return links.deformed_lattice(base, assembly, displacement)
    return LinearisationBase(condition=unit, linearization=linearization, state=state,
                             coupling=coupling, perturbation_system=perturbation_system,
                             perturbation_coupling=perturbation_coupling,
                             n_dof=assembly.mass.shape[0], rebuild=rebuild)


def physical_aero_matrices(model: AeroelasticModel, condition: FlightCondition,
                           linearization: Linearization = "full",
                           assembly: Assembly | None = None,
                           lattice: VortexLattice | None = None) -> PhysicalAeroMatrices:
    """Linearised aerodynamic matrices on nodal DOFs about ``condition`` (eq. 12 to eq. 16).

    Parameters
    ----------
    model : geometry and structure (its setting angle applied to both).
    condition : alpha, beta, deflections of the base state (speed and density are ignored:
        the matrices are per unit of both).
    linearization : ``full`` (the paper's) or ``classical``.
    assembly : the assembled structure (default: assembled here).
    lattice : the base lattice, e.g. statically deformed (default: the model's, deflected).
    """
    assembly = assembly or assemble(model.structure)
    base = linearisation_base(model, condition, linearization, assembly, lattice)
    dofs = _active_dofs(base.coupling, base.perturbation_coupling)
    selection = np.zeros((base.n_dof, len(dofs)))
    selection[dofs, np.arange(len(dofs))] = 1.0
    stiffness, damping = base.linearise(selection)
    return PhysicalAeroMatrices(dofs=dofs, force=base.steady_force(selection),
                                stiffness=stiffness, damping=damping,
                                linearization=linearization, condition=base.condition,
                                state=base.state, coupling=base.coupling)


def _active_dofs(*couplings: LatticeCoupling) -> np.ndarray:
    nodes = set()
    for coupling in couplings:
        for links in (coupling.collocation, coupling.segments):
            nodes |= {int(n) for n in links.nodes.ravel() if n >= 0}
    return np.array([6 * n + k for n in sorted(nodes) for k in range(6)], dtype=np.int64)
