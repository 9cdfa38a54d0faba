"""Steady aerodynamic analysis of a geometry: totals, coefficients and spanwise loads."""

from __future__ import annotations

import functools

from dataclasses import dataclass

from typing import TYPE_CHECKING

import numpy as np

from ..geometry.mesh import default_reference, mesh_geometry
from ..geometry.surface import Geometry, ReferenceValues
from .clearance import check_clearance
from .flight import FlightCondition, wind_axes
from .lattice import DEFAULT_CORE_FRACTION, VortexLattice, build_lattice
from .steady import SteadyState, aerodynamic_system, solve_steady, trefftz_drag

if TYPE_CHECKING:    # pandas for the strip table only, loaded when one is asked for
    import pandas as pd


@dataclass(frozen=True)
class AeroLoads:
    """Totals of a steady solution.

    Attributes
    ----------
    force : (3,) total force, body axes [N]; moment : (3,) about the reference point [N m].
    lift, side_force, drag_nearfield : wind-axis components of ``force`` [N] (drag along the
        freestream is the near-field induced drag: the flow is inviscid).
    drag_trefftz : induced drag from the Trefftz plane [N].
    CL, CY, CD_induced_nearfield, CD_induced_trefftz : coefficients on ``q S``.
    Cl_roll, Cm_pitch, Cn_yaw : body-axis moment coefficients about x (roll, on ``q S b``),
        z (pitch, on ``q S c``) and y (yaw, on ``q S b``).
    """

    condition: FlightCondition
    reference: ReferenceValues
    n_panels: int
    force: np.ndarray
    moment: np.ndarray
    lift: float
    side_force: float
    drag_nearfield: float
    drag_trefftz: float
    CL: float
    CY: float
    CD_induced_nearfield: float
    CD_induced_trefftz: float
    Cl_roll: float
    Cm_pitch: float
    Cn_yaw: float

    def to_dict(self) -> dict:
        """Plain JSON-ready values (SI, angles in degrees with ``_deg``)."""
        c = self.condition
        return {
            "speed_mps": c.speed, "density_kgpm3": c.density,
            "alpha_deg": float(np.degrees(c.alpha)), "beta_deg": float(np.degrees(c.beta)),
            "deflections_deg": {k: float(np.degrees(v)) for k, v in c.deflections.items()},
            "n_panels": self.n_panels,
            "reference": {"area_m2": self.reference.area, "chord_m": self.reference.chord,
                          "span_m": self.reference.span,
                          "moment_point_m": list(self.reference.moment_point)},
            "CL": self.CL, "CY": self.CY, "CD_induced_nearfield": self.CD_induced_nearfield,
            "CD_induced_trefftz": self.CD_induced_trefftz, "Cl_roll": self.Cl_roll,
            "Cm_pitch": self.Cm_pitch, "Cn_yaw": self.Cn_yaw,
            "lift_N": self.lift, "side_force_N": self.side_force,
            "drag_nearfield_N": self.drag_nearfield, "drag_trefftz_N": self.drag_trefftz,
            "force_N": [float(v) for v in self.force],
            "moment_Nm": [float(v) for v in self.moment],
        }


def aero_loads(state: SteadyState, reference: ReferenceValues) -> AeroLoads:
    """Totals and coefficients of a steady state."""
    condition = state.condition
    force = state.force
    moment = state.moment(np.array(reference.moment_point))
    drag_axis, side_axis, lift_axis = wind_axes(condition.alpha, condition.beta)
    q_area = condition.dynamic_pressure * reference.area
    drag_t = trefftz_drag(state.lattice, state.ring_gamma, condition.density)
    return AeroLoads(
        condition=condition, reference=reference, n_panels=state.lattice.n_rings, force=force,
        moment=moment, lift=float(force @ lift_axis), side_force=float(force @ side_axis),
        drag_nearfield=float(force @ drag_axis), drag_trefftz=drag_t,
        CL=float(force @ lift_axis) / q_area, CY=float(force @ side_axis) / q_area,
        CD_induced_nearfield=float(force @ drag_axis) / q_area,
        CD_induced_trefftz=drag_t / q_area,
        Cl_roll=float(moment[0]) / (q_area * reference.span),
        Cm_pitch=float(moment[2]) / (q_area * reference.chord),
        Cn_yaw=float(moment[1]) / (q_area * reference.span))


def strip_loads(state: SteadyState) -> pd.DataFrame:
    """Spanwise load distribution: one row per chordwise strip of every surface.

    Columns: ``surface``, ``strip``, ``span_fraction``, ``x_m``/``y_m``/``z_m`` (strip centre at
    the quarter chord), ``chord_m``, ``width_m``, ``force_x_N``/``force_y_N``/``force_z_N``,
    ``normal_force_N`` (along the strip's mean normal), ``cn`` (normal-force coefficient on the
    strip area) and ``cl`` (lift-direction coefficient on the strip area).
    """
    lattice = state.lattice
    ring_forces = state.ring_forces()
    lift_axis = wind_axes(state.condition.alpha, state.condition.beta)[2]
    q = state.condition.dynamic_pressure
    rows = []
    for block in lattice.mesh.blocks:
        c = block.corners
        leading, trailing = c[0], c[-1]
        for j in range(block.shape[1]):
            mask = ((lattice.ring_surface == lattice.surface_names.index(block.surface))
                    & (lattice.ring_strip == block.first_strip + j))
            area = lattice.areas[mask].sum()
            normal = (lattice.normals[mask] * lattice.areas[mask, None]).sum(axis=0)
            normal /= np.linalg.norm(normal)
            force = ring_forces[mask].sum(axis=0)
            le_mid = 0.5 * (leading[j] + leading[j + 1])
            te_mid = 0.5 * (trailing[j] + trailing[j + 1])
            centre = le_mid + 0.25 * (te_mid - le_mid)
            rows.append({
                "surface": block.surface, "strip": block.first_strip + j,
                "span_fraction": 0.5 * (block.span_fractions[j] + block.span_fractions[j + 1]),
                "x_m": centre[0], "y_m": centre[1], "z_m": centre[2],
                "chord_m": float(np.linalg.norm(te_mid - le_mid)),
                "width_m": float(np.linalg.norm((c[:, j + 1] - c[:, j]).mean(axis=0))),
                "force_x_N": force[0], "force_y_N": force[1], "force_z_N": force[2],
                "normal_force_N": float(force @ normal), "cn": float(force @ normal) / (q * area),
                "cl": float(force @ lift_axis) / (q * area)})
    import pandas as pd
    return pd.DataFrame(rows).sort_values(["surface", "strip"], kind="stable").reset_index(
        drop=True)


def reference_twins(geometry: Geometry) -> np.ndarray:
    """Filament twins of ``geometry`` at zero setting angle and without deflections.

    Twins are a property of the topology, found where the copies coincide: at zero setting the
    stabilizer-root filaments lie on the fin tip, and they stay twins when the stabilizer turns,
    so the junction's force points never start seeing the other surface's filament as phi_st
    leaves zero (which made the flutter speed jump at phi_st = 0).
    """
    names = tuple(s.name for s in geometry.surfaces if s.setting is not None)
    level = geometry.with_setting_angle(names, 0.0) if names else geometry
    return _level_twins(level)


@functools.lru_cache(maxsize=32)
def _level_twins(level: Geometry) -> np.ndarray:
    """The twin search of a level geometry, kept: it is the same for every setting, angle and
    speed of a model (a deformed sweep or a sizing evaluation asked for it at every point;
    geometries are frozen and hashable).  The array is read-only, so the kept one is safe."""
    twins = build_lattice(mesh_geometry(level), np.array([-1.0, 0.0, 0.0])).segment_twins
    twins.setflags(write=False)
    return twins


def check_geometry_clearance(geometry: Geometry) -> None:
    """Raise :class:`GeometryError` if surfaces of ``geometry`` (at its settings, without
    deflections) intersect or pass too close (see :mod:`tdesign.aero.clearance`)."""
    check_clearance(build_lattice(mesh_geometry(geometry), np.array([-1.0, 0.0, 0.0]),
                                  DEFAULT_CORE_FRACTION, reference_twins(geometry)))


def steady_lattice(geometry: Geometry, condition: FlightCondition,
                   core_fraction: float = DEFAULT_CORE_FRACTION) -> VortexLattice:
    """The lattice of ``geometry`` for ``condition``: deflections applied, wake along V_inf.

    The surfaces at their settings are checked for clearance first (a :class:`GeometryError`
    names the surfaces and the place); control deflections are not part of the check: a
    junction follows the setting, not a deflected control.
    """
    mesh = mesh_geometry(geometry)
    twins = reference_twins(geometry)
    plain = build_lattice(mesh, condition.freestream, core_fraction, twins, condition.mach)
    check_clearance(plain)
    if not any(condition.deflections.values()):
        return plain
    return build_lattice(mesh.deflected(condition.deflections), condition.freestream,
                         core_fraction, twins, condition.mach)


def steady_analysis(geometry: Geometry, condition: FlightCondition,
                    core_fraction: float = DEFAULT_CORE_FRACTION
                    ) -> tuple[SteadyState, AeroLoads]:
    """Mesh, lattice, influence matrix, steady solution and totals in one call."""
    lattice = steady_lattice(geometry, condition, core_fraction)
    state = solve_steady(aerodynamic_system(lattice), condition)
    reference = default_reference(geometry, lattice.mesh)
    return state, aero_loads(state, reference)
