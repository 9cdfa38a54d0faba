"""Mach in the vortex lattice (issue 29): Prandtl-Glauert / Goethert in the wind frame, carried
through the finite-angle forces and eq. 12's linearisation, against Helmbold's compressible
lift slope; the near-field forces against the Trefftz plane; subsonic only."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from tdesign import FlightCondition, steady_analysis
from tdesign.aero.analysis import steady_lattice
from tdesign.aero.linearised import linearised_forces
from tdesign.aero.steady import aerodynamic_system, solve_steady
from tdesign.errors import InputError

from planforms import rectangular_wing

# CL_alpha(M) / CL_alpha(0) of an A = 8 wing by Prandtl-Glauert with Helmbold's formula
HELMBOLD_RATIO = {0.3: 1.035, 0.5: 1.110, 0.7: 1.268, 0.8: 1.418, 0.9: 1.703}
ALPHA = math.radians(1.0)


@pytest.fixture(scope="module")
def wing():
    return rectangular_wing(8.0, 8, 40)


def _slope(geometry, mach: float) -> float:
    _, loads = steady_analysis(geometry, FlightCondition(10.0, 1.0, ALPHA, mach=mach))
    return loads.CL / ALPHA


def _linearised_slope(geometry, mach: float) -> float:
    """dCL/dtheta of a rigid pitch about +z (nose up) at alpha = 0 from eq. 12's stiffness
    terms (the perturbation solve on the compressible lattice)."""
    condition = FlightCondition(1.0, 1.0, 0.0, mach=mach)
    lattice = steady_lattice(geometry, condition)
    system = aerodynamic_system(lattice)
    state = solve_steady(system, condition)
    pitch = np.zeros((lattice.n_rings, 3, 1))
    pitch[:, 2, 0] = 1.0
    segment_pitch = np.zeros((lattice.n_segments, 3, 1))
    segment_pitch[:, 2, 0] = 1.0
    forces = linearised_forces(system, state, pitch, np.zeros_like(pitch), segment_pitch,
                               np.zeros_like(segment_pitch), "full")
    lift = forces.stiffness[:, 1, 0].sum()
    return float(lift / (0.5 * geometry.reference.area))


@pytest.mark.parametrize("mach", sorted(HELMBOLD_RATIO))
def test_the_lift_slope_follows_prandtl_glauert_with_both_force_models(wing, mach):
    """Within 1 % of Helmbold's compressible ratio at M 0.3 ... 0.9 (measured: 0.4 % at most),
    with the finite-angle Zhukovsky forces and with eq. 12's linearisation alike."""
    ratio = _slope(wing, mach) / _slope(wing, 0.0)
    assert ratio == pytest.approx(HELMBOLD_RATIO[mach], rel=0.01)
    linear = _linearised_slope(wing, mach) / _linearised_slope(wing, 0.0)
    assert linear == pytest.approx(HELMBOLD_RATIO[mach], rel=0.01)


def test_the_linearisation_is_the_derivative_of_the_compressible_forces(wing):
    """At M 0.7 eq. 12's pitch stiffness equals the finite difference of the steady lift."""
    step = 1e-3
    lifts = [steady_analysis(wing, FlightCondition(1.0, 1.0, a, mach=0.7))[1].CL
             for a in (-step, step)]
    assert _linearised_slope(wing, 0.7) == pytest.approx((lifts[1] - lifts[0]) / (2 * step),
                                                         rel=1e-4)


def test_near_field_induced_drag_meets_the_trefftz_plane_at_mach(wing):
    """The compressible near-field forces (the kernels' velocities stretched back) give the
    Trefftz-plane induced drag, as at M = 0, and more of it at the same angle."""
    drags = {}
    for mach in (0.0, 0.7):
        _, loads = steady_analysis(wing, FlightCondition(10.0, 1.0, math.radians(4.0),
                                                         mach=mach))
        assert loads.CD_induced_nearfield == pytest.approx(loads.CD_induced_trefftz,
                                                           rel=0.01)
        drags[mach] = loads.CD_induced_trefftz
    assert drags[0.7] > 1.4 * drags[0.0]


@pytest.mark.parametrize("mach", [1.0, 1.3, -0.1, float("nan")])
def test_a_mach_number_outside_the_subsonic_range_is_one_line(mach):
    with pytest.raises(InputError, match="mach: expected a subsonic Mach number"):
        FlightCondition(10.0, 1.0, 0.0, mach=mach)


@pytest.mark.parametrize("command", ["aero", "flutter", "static"])
def test_the_mach_option_refuses_m_1_on_every_command(command):
    extra = ["--speed", "10"] if command == "static" else []
    run = subprocess.run([sys.executable, "-m", "tdesign.cli", command,
                          "studies/models/dsm_ttail_calibrated.yaml", "--mach", "1.0", *extra],
                         capture_output=True, text=True)
    assert run.returncode == 2
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and "subsonic Mach number" in lines[0]


def test_one_mach_for_both_lattices():
    """A flight condition at one Mach and a Q(k) table asked at another contradict each other:
    one line naming ``settings.unsteady.mach`` (the CLI and the studies set both from one
    value)."""
    from dataclasses import replace as replaced

    from tdesign.aero.flight import condition_from_degrees
    from tdesign.aeroelastic.analysis import FlutterSettings, flutter_analysis
    from tdesign.io.model_file import load_model

    model = load_model("studies/models/nasa_15deg_swept_wing.yaml").aeroelastic()
    settings = FlutterSettings(n_modes=3, damping=0.0, speed_max=250.0, n_speeds=20,
                               aerodynamics="unsteady")
    settings = replaced(settings, unsteady=replaced(settings.unsteady, mach=0.3))
    with pytest.raises(InputError, match=r"settings.unsteady.mach: the doublet lattice's "
                                         r"Mach 0.3 differs from the flight condition's 0.45"):
        flutter_analysis(model, condition_from_degrees(0.0, mach=0.45), settings)
