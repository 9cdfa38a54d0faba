"""Design parameters of a structural model and the derivatives of K, M and the mass.

A parameter governs one kind of structural number, on one or several units at once (the two
halves of a mirrored pair are linked: one value for both):

* :class:`SparDimension`: width or height of rectangular spar elements (stiffness and mass
  from the same two numbers);
* :class:`ActuatorStiffness`: the actuator spring of a hinge attachment [N m/rad];
* :class:`BalanceMassValue`: mass [kg] or arm [m] of a balance mass.

``apply_parameter`` sets a parameter's value on a structural model (the value path), and
``matrix_derivatives`` gives ``(dK, dM)`` on the full nodal DOFs, ``mass_derivative`` the
derivative of the total mass, actuator mass per stiffness included (the derivative path): one
object for both, so a design is never rebuilt from its model file.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..structure.assembly import Assembly, unit_spar_matrices
from ..structure.model import RectangleSpar, StructuralModel, Unit
from ..structure.section import rectangle_property_derivatives
from ..structure.sensitivity import (actuator_derivative, balance_mass_derivatives,
                                     spar_dimension_derivative)


@dataclass(frozen=True)
class SparDimension:
    """``dimension`` ("width" or "height") of the spar elements ``elements`` (``None``: all)
    of every unit in ``units``."""

    units: tuple[str, ...]
    dimension: str
    elements: tuple[int, int] | None = None     # [first, last) element range


@dataclass(frozen=True)
class ActuatorStiffness:
    """Actuator stiffness at attachment ``node`` of every control in ``controls``."""

    controls: tuple[str, ...]
    node: int


@dataclass(frozen=True)
class BalanceMassValue:
    """``quantity`` ("mass" or "arm") of the balance mass at ``node`` of each of ``units``."""

    units: tuple[str, ...]
    node: int
    quantity: str


DesignParameter = SparDimension | ActuatorStiffness | BalanceMassValue


def apply_parameter(structure: StructuralModel, parameter: DesignParameter, value: float
                    ) -> StructuralModel:
    """``structure`` with ``parameter`` at ``value`` [m, N m/rad or kg]: the model a model
    file with that value gives (equal as a dataclass; ``tests/test_sizing.py``)."""
    value = float(value)
    if isinstance(parameter, ActuatorStiffness):
        hinges = tuple(replace(hinge, attachments=tuple(
            replace(a, actuator_stiffness=value) if a.node == parameter.node else a
            for a in hinge.attachments)) if hinge.control in parameter.controls else hinge
            for hinge in structure.hinges)
        return replace(structure, hinges=hinges)
    return replace(structure, units=tuple(
        _apply_to_unit(unit, parameter, value) if unit.name in parameter.units else unit
        for unit in structure.units))


def _apply_to_unit(unit: Unit, parameter: SparDimension | BalanceMassValue, value: float
                   ) -> Unit:
    if isinstance(parameter, BalanceMassValue):
        return replace(unit, balance_masses=tuple(
            replace(b, **{parameter.quantity: value}) if b.node == parameter.node else b
            for b in unit.balance_masses))
    if parameter.elements is None and not isinstance(unit.spar, tuple):
        return replace(unit, spar=replace(unit.spar, **{parameter.dimension: value}))
    first, last = parameter.elements or (0, unit.elements)
    return replace(unit, spar=tuple(
        replace(spar, **{parameter.dimension: value}) if first <= e < last else spar
        for e, spar in enumerate(unit.element_spars())))


def matrix_derivatives(parameter: DesignParameter, assembly: Assembly
                       ) -> tuple[np.ndarray, np.ndarray]:
    """``(dK, dM)`` (n_dof, n_dof) of the full matrices with respect to ``parameter``."""
    n_dof = assembly.mass.shape[0]
    d_stiffness, d_mass = np.zeros((n_dof, n_dof)), np.zeros((n_dof, n_dof))
    if isinstance(parameter, SparDimension):
        elements = None if parameter.elements is None else range(*parameter.elements)
        for unit in parameter.units:
            dk, dm = spar_dimension_derivative(assembly, unit, parameter.dimension, elements)
            d_stiffness += dk
            d_mass += dm
    elif isinstance(parameter, ActuatorStiffness):
        for control in parameter.controls:
            d_stiffness += actuator_derivative(assembly, control, parameter.node)
    else:
        for unit in parameter.units:
            by_mass, by_arm = balance_mass_derivatives(assembly, unit, parameter.node)
            d_mass += by_mass if parameter.quantity == "mass" else by_arm
    return d_stiffness, d_mass


def translation_vector(assembly: Assembly) -> np.ndarray:
    """(n_dof,) unit rigid translation along x: ``t^T M t`` is the mass."""
    vector = np.zeros(assembly.mass.shape[0])
    vector[0::6] = 1.0
    return vector


def mass_derivative(parameter: DesignParameter, assembly: Assembly,
                    d_mass: np.ndarray | None = None) -> float:
    """d(total mass)/d(parameter) [kg per unit of the parameter]."""
    if isinstance(parameter, ActuatorStiffness):
        return assembly.model.actuator_mass_per_stiffness * len(parameter.controls)
    if d_mass is None:
        d_mass = matrix_derivatives(parameter, assembly)[1]
    t = translation_vector(assembly)
    return float(t @ d_mass @ t)


def projected_derivatives(parameter: DesignParameter, assembly: Assembly, shapes: np.ndarray
                          ) -> tuple[np.ndarray, np.ndarray]:
    """``(shapes^T dK shapes, shapes^T dM shapes)`` (m, m), formed block by block (a spar
    parameter touches its units' DOFs only): what a sizing evaluation needs per variable."""
    m = shapes.shape[1]
    d_stiffness, d_mass = np.zeros((m, m)), np.zeros((m, m))
    if isinstance(parameter, SparDimension):
        for name in parameter.units:
            unit = assembly.model.unit(name)
            spars = unit.element_spars()
            chosen = range(unit.elements) if parameter.elements is None else range(
                *parameter.elements)
            properties = []
            for e in range(unit.elements):
                if e in chosen and isinstance(spars[e], RectangleSpar):
                    by_width, by_height = rectangle_property_derivatives(
                        spars[e].width, spars[e].height, spars[e].material)
                    properties.append(by_width if parameter.dimension == "width" else by_height)
                else:
                    properties.append(np.zeros(6))
            block_k, block_m = unit_spar_matrices(unit, properties)
            phi = shapes[assembly.unit_dofs(name)]
            d_stiffness += phi.T @ block_k @ phi
            d_mass += phi.T @ block_m @ phi
        return d_stiffness, d_mass
    full_k, full_m = matrix_derivatives(parameter, assembly)
    for full, out in ((full_k, d_stiffness), (full_m, d_mass)):
        rows = np.flatnonzero(np.abs(full).sum(axis=1))
        if rows.size:
            phi = shapes[rows]
            out += phi.T @ full[np.ix_(rows, rows)] @ phi
    return d_stiffness, d_mass
