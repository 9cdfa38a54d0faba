"""Flutter with unsteady aerodynamics: ``Q(k)`` on the modes, p-k sweep, RFA state-space check.

The generalized forces are the doublet lattice's plus the load terms' increment
(:mod:`tdesign.coupling.unsteady`), tabulated at reduced frequencies ``k = omega b / U`` on the
model's reference half chord ``b``.  The p-k method (:mod:`.pk`) gives the V-g table and the
critical speed; Roger's rational approximation of the same table (:mod:`.rational`), polished
by the stability engine from the p-k crossing, gives the state-space critical speed the
sizing differentiates.  Both are reported, with the fit error.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..coupling.generalized import linearisation_base
from ..coupling.unsteady import (UnsteadyForces, checked_mach, doublet_lattice_forces,
                                 steady_corrected, unsteady_forces)
from ..errors import AnalysisError, InputError
from .deformed import deformed_coefficients
from .flutter import FlutterResult
from .pk import pk_flutter
from .rational import RationalForces, roger_fit
from .stability import ModalStructure, polish
from .sweep_steps import DEFORMED_STRIDE
from .unsteady_settings import UnsteadySettings

AERODYNAMICS = ("quasi_steady", "unsteady")


def checked_fit(forces: UnsteadyForces, unsteady: UnsteadySettings,
                extended: bool = False) -> RationalForces:
    """Roger's approximation of ``forces`` with the settings' lags; a fit worse than their
    tolerance is an input error (more lags are needed, or a looser tolerance); ``extended``:
    the table was extended to cover a crossing, which the message says."""
    fit = roger_fit(forces.wavenumbers, forces.matrices, unsteady.rfa_lags)
    if fit.fit_error > unsteady.rfa_tolerance:
        why = (f" on the table extended to k = {unsteady.reduced_frequency_max:.3g} to cover "
               "the p-k crossing" if extended else "")
        raise InputError(f"Roger's approximation with {unsteady.rfa_lags} lags fits Q(k){why} "
                         f"to {100 * fit.fit_error:.2g} %, above rfa_tolerance "
                         f"{100 * unsteady.rfa_tolerance:.2g} %: raise rfa_lags (--rfa-lags)",
                         field="settings.unsteady.rfa_lags")
    return fit


def _deformed_forces(model, condition, settings, modes, kept: np.ndarray,
                     undeformed: UnsteadyForces, solved: dict):
    """``speed -> Q(k)`` about the static equilibrium at that speed: the doublet lattice's
    frequency dependence on the undeformed planform, steady-corrected to the equilibrium's
    quasi-steady stiffness (:func:`.coupling.unsteady.steady_corrected`), so that at
    ``k -> 0`` the total is the deformed geometry's vortex-lattice ``Cq``."""
    block = np.ix_(kept, kept)
    motions = modes.shapes[:, kept]
    classical = linearisation_base(model, condition, "classical", modes.assembly)
    cq_c, cqdot_c = classical.linearise(motions)
    # the doublet lattice sees the planform alone: the initial geometry's table (cached)
    q_dlm = doublet_lattice_forces(classical, modes.assembly, motions, undeformed.wavenumbers,
                                   undeformed.mach)
    unit_at, equilibria = deformed_coefficients(model, condition, settings.linearization,
                                                modes, settings.density)
    cache: dict[float, UnsteadyForces] = {}

    def forces_at(speed: float) -> UnsteadyForces:
        if speed not in cache:
            cq, cqdot = unit_at(speed)
            solved.update(equilibria)
            cache[speed] = replace(undeformed, matrices=steady_corrected(
                q_dlm, undeformed.wavenumbers, cq[block], cqdot[block] - cqdot_c))
        return cache[speed]

    return forces_at


TABLE_EXTENSIONS = 3      # times a table is extended to cover a crossing beyond it
TABLE_COVER = 1.25        # the extended table's k_max over the crossing's reduced frequency


def unsteady_flutter(model, condition, settings, modes, kept: np.ndarray,
                     labels: list[str]) -> FlutterResult:
    """p-k flutter of the ``kept`` modes of ``modes`` about ``condition``, on the initial
    geometry or (``settings.deformed``) about the static equilibrium at every speed.

    A crossing beyond the reduced-frequency table (where ``Q`` is extrapolated) is never the
    answer: the table is extended to cover it, ``TABLE_COVER`` times its reduced frequency,
    and the sweep run again (at most ``TABLE_EXTENSIONS`` times, else an
    :class:`AnalysisError`).  A state-space (RFA) critical speed that is not a positive speed
    is an :class:`AnalysisError` too."""
    unsteady: UnsteadySettings = settings.unsteady
    half_chord = 0.5 * model.geometry.reference.chord
    extensions = 0
    while True:
        result, fit, forces_at, solved = _pk_sweep(model, condition, settings, unsteady,
                                                   modes, kept, labels, half_chord,
                                                   extensions > 0)
        if not result.extra["outside_table"]:
            break
        crossing_k = result.extra["crossing_wavenumber_per_m"] * half_chord
        if extensions == TABLE_EXTENSIONS:
            raise AnalysisError(
                f"the p-k crossing at {result.flutter_speed:.4g} m/s has the reduced frequency "
                f"{crossing_k:.3g}, beyond the Q(k) table's {unsteady.reduced_frequency_max:.3g}"
                f" after {extensions} extensions: raise settings.unsteady."
                "reduced_frequency_max (--reduced-frequency-max)")
        unsteady = replace(unsteady, reduced_frequency_max=TABLE_COVER * crossing_k)
        extensions += 1
    extra = {"rfa_fit_error": fit.fit_error, "rfa_lags": unsteady.rfa_lags,
             "rfa_flutter_speed_mps": None, "rfa_flutter_frequency_hz": None,
             "reduced_frequency": None, "table_extensions": extensions,
             "reduced_frequency_max": unsteady.reduced_frequency_max}
    point = result.stability
    structure = ModalStructure(modes.omega[kept], settings.damping)
    if point.kind == "flutter" and point.speed > 0.0:
        state_space = polish(structure, fit, settings.density, point.speed, point.eigenvalue,
                             point.mode, point.speed_max)
        if not (np.isfinite(state_space.speed) and state_space.speed > 0.0):
            raise AnalysisError(
                f"the rational approximation's crossing, polished from the p-k one at "
                f"{point.speed:.4g} m/s, went to {state_space.speed:.4g} m/s: not a speed "
                "(raise settings.unsteady.rfa_lags or the table's size)")
        extra.update(rfa_flutter_speed_mps=state_space.speed,
                     rfa_flutter_frequency_hz=state_space.frequency_hz,
                     reduced_frequency=2 * np.pi * point.frequency_hz * half_chord
                     / point.speed)
    at_flutter = solved.get(result.flutter_speed) if result.flutter_speed else None
    extra["iterations"] = at_flutter.iterations if at_flutter is not None else 0
    table = result.table.assign(
        reduced_frequency=result.table.reduced_wavenumber_per_m * half_chord).drop(
        columns="reduced_wavenumber_per_m")
    return replace(result, table=table, extra={**result.extra, **extra})


def _pk_sweep(model, condition, settings, unsteady: UnsteadySettings, modes, kept, labels,
              half_chord: float, extended: bool):
    """One p-k sweep on the table of ``unsteady``: the result, the checked rational fit, the
    forces (a table, or ``speed -> table`` on the deformed geometry) and the equilibria."""
    wavenumbers = unsteady.reduced_frequencies() / half_chord
    base = linearisation_base(model, condition, "full" if settings.linearization == "classical"
                              else settings.linearization, modes.assembly)
    forces = unsteady_forces(model, condition, settings.linearization, modes.assembly,
                             modes.shapes[:, kept], wavenumbers,
                             checked_mach(condition, unsteady.mach), base=base)
    structure = ModalStructure(modes.omega[kept], settings.damping)
    solved: dict = {}
    if settings.deformed:
        forces_at = _deformed_forces(model, condition, settings, modes, kept, forces, solved)
    else:
        forces_at = forces
        fit = checked_fit(forces, unsteady, extended)   # before the sweep: bad input
    strided = settings.deformed and not settings.full_sweep   # each speed an equilibrium
    result = pk_flutter(structure, forces_at, settings.density, settings.speeds(), labels,
                        settings.tolerance, static_solves=lambda: len(solved),
                        past_crossing=settings.full_sweep or not settings.deformed,
                        stride=DEFORMED_STRIDE if strided else 1)
    if settings.deformed:      # the approximation of the flutter equilibrium's table
        fit = checked_fit(forces_at(result.flutter_speed) if result.flutter_speed
                          else forces, unsteady, extended)
    return result, fit, forces_at, solved
