"""Static aeroelastic equilibrium (eq. 17): convergence, divergence, closed form, FE vs modal."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from test_flutter import build_typical_wing
from tdesign import FlightCondition
from tdesign.aeroelastic.static import static_equilibrium, static_equilibrium_full
from tdesign.structure.assembly import assemble
from tdesign.structure.modes import modal_analysis
from tdesign.io.model_file import load_model

ROOT = Path(__file__).parents[1]


@pytest.fixture(scope="module")
def ttail():
    model = load_model(ROOT / "studies" / "models" / "dsm_ttail.yaml").aeroelastic()
    model = model.with_setting(math.radians(12.0))
    assembly = assemble(model.structure)
    return model, assembly, modal_analysis(assembly, 20)


def test_ttail_static_iteration_converges_in_some_ten_iterations(ttail):
    model, assembly, modes = ttail
    result = static_equilibrium(model, FlightCondition(25.5, 1.225, 0.0), modes)
    assert result.converged and not result.diverged
    assert result.iterations <= 10
    residuals = [h.residual for h in result.history]
    assert residuals[-1] < 1e-6 and residuals[-1] < residuals[0]
    tips = result.tip_displacements().set_index("surface")
    # upward stabilizer lift at a nose-up setting bends the tips up, mirror-symmetrically
    assert tips.loc["stabilizer_right", "dy_m"] > 0.01
    assert tips.loc["stabilizer_left", "dy_m"] == pytest.approx(
        tips.loc["stabilizer_right", "dy_m"], rel=1e-9)
    rotations = result.section_rotations()
    elevator = rotations[(rotations.surface == "stabilizer_right")
                         & (rotations.part == "control")]
    assert len(elevator) == 10 and np.all(np.isfinite(elevator.phi_z_deg))


def test_modal_and_full_fe_static_solutions_agree_on_the_ttail(ttail):
    model, assembly, modes = ttail
    condition = FlightCondition(25.5, 1.225, 0.0)
    modal = static_equilibrium(model, condition, modes).tip_displacements().set_index("surface")
    full = static_equilibrium_full(model, condition, assembly)
    assert full.converged
    full_tips = full.tip_displacements().set_index("surface")
    # measured: 0.02 % at the stabilizer tip with 20 modes
    assert modal.loc["stabilizer_right", "dy_m"] == pytest.approx(
        full_tips.loc["stabilizer_right", "dy_m"], rel=0.005)


@pytest.fixture(scope="module")
def typical_wing(tmp_path_factory):
    model, lift_slope, x_ac = build_typical_wing(tmp_path_factory.mktemp("static"))
    return model, lift_slope, x_ac, modal_analysis(assemble(model.structure), 2)


def test_typical_wing_static_twist_matches_the_closed_form(typical_wing):
    model, lift_slope, x_ac, modes = typical_wing
    e, area, k_theta, alpha = x_ac + 0.175, 5.0, 800.0, math.radians(1.0)
    speed = 20.0
    q = 0.5 * 1.225 * speed**2
    result = static_equilibrium(model, FlightCondition(speed, 1.225, alpha), modes)
    assert result.converged
    pitch = result.displacement[5::6].mean()
    expected = e * q * area * lift_slope * alpha / (k_theta - e * q * area * lift_slope)
    assert pitch == pytest.approx(expected, rel=0.01)


def test_static_divergence_is_reported_not_raised(typical_wing):
    model, lift_slope, x_ac, modes = typical_wing
    e = x_ac + 0.175
    divergence = math.sqrt(2 * 800.0 / (e * 5.0 * lift_slope) / 1.225)
    result = static_equilibrium(model, FlightCondition(1.05 * divergence, 1.225,
                                                       math.radians(1.0)), modes)
    assert result.diverged and not result.converged
    assert "static divergence" in result.message
    assert result.divergence_speed == pytest.approx(divergence, rel=0.01)
    below = static_equilibrium(model, FlightCondition(0.9 * divergence, 1.225,
                                                      math.radians(1.0)), modes)
    assert below.converged and below.iterations <= 10


def test_divergence_is_decided_by_the_tangent_never_by_a_stalled_residual(ttail, typical_wing):
    """With a tolerance the arithmetic cannot reach the residual stalls at round-off: below
    the divergence speed that is a converged (or an unconverged) equilibrium, never a
    divergence, and it is the same equilibrium the reachable tolerance gives; above it the
    tangent has turned and the solve reports divergence whatever the tolerance."""
    model, assembly, modes = ttail
    condition = FlightCondition(25.5, 1.225, 0.0)
    reachable = static_equilibrium(model, condition, modes)
    for tolerance in (1e-13, 1e-15):
        stalled = static_equilibrium(model, condition, modes, tolerance=tolerance)
        assert not stalled.diverged, stalled.message
        assert np.allclose(stalled.amplitudes, reachable.amplitudes, rtol=1e-5,
                           atol=1e-8 * np.abs(reachable.amplitudes).max())
    wing, lift_slope, x_ac, wing_modes = typical_wing
    divergence = math.sqrt(2 * 800.0 / ((x_ac + 0.175) * 5.0 * lift_slope) / 1.225)
    above = static_equilibrium(wing, FlightCondition(1.05 * divergence, 1.225,
                                                     math.radians(1.0)), wing_modes,
                               tolerance=1e-15)
    assert above.diverged and "static divergence" in above.message
