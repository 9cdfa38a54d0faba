"""Critical speed of a reduced design with unsteady forces, and what its derivatives need.

The unsteady generalized forces on the sizing's fixed basis do not depend on the structural
design (:mod:`.reduced`): the table ``Q(k)`` and its rational approximation are made once per
basis and envelope point.  A design's critical speed is bracketed by the p-k method on the
design's Ritz modes and polished by Newton on the rational pencil in the basis coordinates;
the point carries the pencil's null vectors, so :func:`.critical.speed_gradient` differentiates
it exactly as the quasi-steady one (the rational pencil's ``dP/ds`` in the slope).  The
speed reported is the state space's, which the p-k one matches within the fit error.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..aeroelastic.divergence import divergence_mode
from ..aeroelastic.pk import pk_flutter
from ..aeroelastic.rational import RationalForces
from ..aeroelastic.stability import ModalStructure, Stability, polish
from ..aeroelastic.unsteady_analysis import checked_fit
from ..aeroelastic.unsteady_settings import UnsteadySettings
from ..coupling.unsteady import UnsteadyForces, checked_mach, unsteady_forces
from ..errors import AnalysisError
from .reduced import ReducedStructure


@dataclass(frozen=True)
class UnsteadyBasisForces:
    """The table on the basis and its rational approximation (both in basis coordinates)."""

    table: UnsteadyForces
    rational: RationalForces


def basis_forces(model, condition, linearization: str, assembly, shapes: np.ndarray,
                 unsteady: UnsteadySettings) -> UnsteadyBasisForces:
    """``Q(k)`` of the basis ``shapes`` (n_dof, m) about ``condition`` and its fit."""
    half_chord = 0.5 * model.geometry.reference.chord
    table = unsteady_forces(model, condition, linearization, assembly, shapes,
                            unsteady.reduced_frequencies() / half_chord,
                            checked_mach(condition, unsteady.mach))
    return UnsteadyBasisForces(table, checked_fit(table, unsteady))


def unsteady_critical_speed(reduced: ReducedStructure, forces: UnsteadyBasisForces,
                            density: float, speeds: np.ndarray, labels: list[str],
                            tolerance: float) -> Stability:
    """The critical point of ``reduced`` (a design on the basis) with unsteady forces."""
    psi = reduced.vectors
    sweep = pk_flutter(ModalStructure(reduced.omega, reduced.zeta), forces.table.project(psi),
                       density, speeds, labels, tolerance)
    speed_max = sweep.speed_max
    if sweep.extra["outside_table"]:     # never a number: the basis table must cover it
        raise AnalysisError(
            f"a design's p-k crossing at {sweep.flutter_speed:.4g} m/s lies beyond the Q(k) "
            f"table (omega / U = {sweep.extra['crossing_wavenumber_per_m']:.3g} 1/m, the "
            f"table's last {forces.table.wavenumber_max:.3g} 1/m): raise "
            "settings.unsteady.reduced_frequency_max")
    divergence = divergence_mode(reduced.stiffness, forces.rational.steady, density)
    flutter = None
    point = sweep.stability
    if point.kind == "flutter" and point.speed > 0.0:
        flutter = polish(reduced, forces.rational, density, point.speed, point.eigenvalue,
                         point.mode, speed_max)
        if not (abs(flutter.speed - point.speed) <= 0.05 * point.speed):
            # the state space found another root than the p-k crossing: report the p-k one
            flutter = replace(point, right=None, left=None, converged=False)
    if divergence is not None and divergence[0] <= speed_max and (
            flutter is None or divergence[0] < flutter.speed):
        speed, right, left = divergence
        return Stability("divergence", speed, 0.0, "static divergence", 0j, right, left,
                         speed_max)
    if flutter is not None:
        return flutter
    return Stability("none", speed_max, 0.0, "", 0j, None, None, speed_max)
