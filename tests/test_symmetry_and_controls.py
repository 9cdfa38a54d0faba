"""Mirror symmetry, handedness, rotation invariance, controls and settings of the lattice."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from planforms import lift_slope, rectangular_wing
from tdesign import (ControlSurface, FlightCondition, Geometry, LiftingSurface, PanelLayout,
                     ReferenceValues, Section, SurfaceSetting, aerodynamic_system,
                     build_lattice, mesh_geometry, solve_steady, steady_analysis, strip_loads)
from tdesign.geometry.rotation import rotation_matrix
from tdesign.io.model_file import load_model

TTAIL = Path(__file__).parents[1] / "studies" / "models" / "ttail_aero.yaml"


@pytest.fixture(scope="module")
def ttail():
    return load_model(TTAIL)


def test_symmetric_ttail_at_zero_sideslip_has_mirrored_loads(ttail):
    state, loads = steady_analysis(ttail.geometry, FlightCondition(25.0, 1.2, math.radians(5.0)),
                                   ttail.core_fraction)
    strips = strip_loads(state)
    right = strips[strips.surface == "stabilizer_right"].sort_values("z_m")
    left = strips[strips.surface == "stabilizer_left"].sort_values("z_m", ascending=False)
    scale = np.abs(right.force_y_N).max()
    np.testing.assert_allclose(right.force_y_N.values, left.force_y_N.values, atol=1e-10 * scale)
    np.testing.assert_allclose(right.force_x_N.values, left.force_x_N.values, atol=1e-10 * scale)
    np.testing.assert_allclose(right.force_z_N.values, -left.force_z_N.values, atol=1e-10 * scale)
    assert abs(loads.side_force) < 1e-10 * abs(loads.lift)
    assert abs(loads.Cl_roll) < 1e-10 and abs(loads.Cn_yaw) < 1e-10


def test_flipping_sideslip_flips_side_force(ttail):
    _, plus = steady_analysis(ttail.geometry,
                              FlightCondition(25.0, 1.2, math.radians(2.0), math.radians(4.0)))
    _, minus = steady_analysis(ttail.geometry,
                               FlightCondition(25.0, 1.2, math.radians(2.0), math.radians(-4.0)))
    assert abs(plus.CY) > 0.01
    assert minus.CY == pytest.approx(-plus.CY, rel=1e-9)
    assert minus.CL == pytest.approx(plus.CL, rel=1e-9)
    # wind from starboard (beta > 0) pushes the fin to port: negative side force
    assert plus.CY < 0.0


def test_fin_at_sideslip_equals_the_same_wing_at_incidence():
    height, beta = 1.2, math.radians(6.0)
    panels = PanelLayout(5, 12, "uniform", "cosine")
    fin = LiftingSurface("fin", (Section((0.0, 0.0, 0.0), 1.0), Section((-0.6, height, 0.0), 0.6)),
                         panels)
    wing = LiftingSurface("wing", (Section((0.0, 0.0, 0.0), 1.0),
                                   Section((-0.6, 0.0, height), 0.6)), panels)
    reference = ReferenceValues(0.96, 0.8, height)
    _, fin_loads = steady_analysis(Geometry((fin,), reference), FlightCondition(20, 1.2, 0, beta))
    _, wing_loads = steady_analysis(Geometry((wing,), reference), FlightCondition(20, 1.2, beta))
    assert abs(fin_loads.CY) == pytest.approx(abs(wing_loads.CL), rel=1e-9)
    assert fin_loads.CD_induced_nearfield == pytest.approx(wing_loads.CD_induced_nearfield,
                                                           rel=1e-9)


def _rotated_force(geometry, rotation, alpha, beta):
    mesh = mesh_geometry(geometry)
    rotated = replace(mesh, blocks=tuple(replace(b, corners=b.corners @ rotation.T)
                                         for b in mesh.blocks))
    direction = rotation @ FlightCondition(1.0, 1.0, alpha, beta).freestream
    alpha_r = math.atan2(direction[1], -direction[0])
    beta_r = math.asin(-direction[2])
    condition = FlightCondition(15.0, 1.1, alpha_r, beta_r)
    lattice = build_lattice(rotated, condition.freestream)
    return solve_steady(aerodynamic_system(lattice), condition).force


@settings(max_examples=12, deadline=None)
@given(axis=st.tuples(*[st.floats(-1, 1)] * 3).filter(lambda v: np.linalg.norm(v) > 0.2),
       angle=st.floats(-0.4, 0.4), alpha=st.floats(-0.2, 0.2), beta=st.floats(-0.2, 0.2))
def test_rotating_geometry_and_flow_together_rotates_the_force(axis, angle, alpha, beta):
    geometry = rectangular_wing(4.0, 3, 6)
    base = _rotated_force(geometry, np.eye(3), alpha, beta)
    rotation = rotation_matrix(np.array(axis), angle)
    turned = _rotated_force(geometry, rotation, alpha, beta)
    np.testing.assert_allclose(turned, rotation @ base, atol=1e-9 * np.linalg.norm(base) + 1e-12)


def _flapped_wing(deflection_fraction=0.75):
    surface = LiftingSurface(
        "wing", (Section((0.0, 0.0, -4.0), 1.0), Section((0.0, 0.0, 4.0), 1.0)),
        PanelLayout(8, 24, "uniform", "cosine"),
        controls=(ControlSurface("flap", deflection_fraction, 0.0, 1.0),))
    return Geometry((surface,), ReferenceValues(8.0, 1.0, 8.0))


def test_full_span_flap_follows_thin_airfoil_flap_effectiveness():
    geometry = _flapped_wing(0.75)
    delta = math.radians(2.0)
    _, clean = steady_analysis(geometry, FlightCondition(10.0, 1.0, 0.0))
    _, flapped = steady_analysis(geometry, FlightCondition(10.0, 1.0, 0.0,
                                                           deflections={"flap": delta}))
    theta_hinge = math.acos(1.0 - 2.0 * 0.75)
    effectiveness = 1.0 - (theta_hinge - math.sin(theta_hinge)) / math.pi   # 0.609
    expected = lift_slope(geometry) * effectiveness * delta
    assert flapped.CL - clean.CL > 0.0       # trailing edge down, lift up
    assert flapped.CL - clean.CL == pytest.approx(expected, rel=0.10)


def test_setting_angle_changes_lift_like_incidence():
    phi = math.radians(3.0)
    base = rectangular_wing(8.0, 6, 24)
    turned_surface = replace(base.surfaces[0],
                             setting=SurfaceSetting((-0.25, 0.0, 0.0), (0.0, 0.0, 1.0), phi))
    turned = replace(base, surfaces=(turned_surface,))
    _, loads = steady_analysis(turned, FlightCondition(10.0, 1.0, 0.0))
    assert loads.CL == pytest.approx(lift_slope(base) * phi, rel=0.01)


def test_ttail_loads_are_smooth_through_zero_setting(ttail):
    # At phi_st = 0 the stabilizer-root and fin-tip filaments are colinear; as the stabilizer
    # turns they separate.  With the vortex core the loads stay finite and vary smoothly.
    angles = np.radians([-1.0, -0.5, -0.1, 0.0, 0.1, 0.5, 1.0])
    names = ("stabilizer_right", "stabilizer_left")
    lift, stabilizer_normal = [], []
    for angle in angles:
        geometry = ttail.geometry.with_setting_angle(names, angle)
        state, loads = steady_analysis(geometry, FlightCondition(25.0, 1.2, math.radians(3.0)),
                                       ttail.core_fraction)
        strips = strip_loads(state)
        lift.append(loads.CL)
        stabilizer_normal.append(strips[strips.surface.isin(names)].normal_force_N.sum())
    for series in (np.array(lift), np.array(stabilizer_normal)):
        assert np.all(np.isfinite(series))
        slopes = np.diff(series) / np.diff(angles)
        # the local slope through zero is the slope of the outer steps (no kink, no jump)
        np.testing.assert_allclose(slopes, slopes.mean(), rtol=0.02)
