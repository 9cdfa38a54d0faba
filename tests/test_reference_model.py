"""The reference T-tail (issue 6): the calibrated model meets the paper's Tables 1-3 and its
216 mm static deflection, its flutter speed is pinned, and results are smooth through zero
setting and angle."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from tdesign.aero.flight import condition_from_degrees
from tdesign.aeroelastic.analysis import FlutterSettings, flutter_analysis
from tdesign.analyses.calibration import frequency_targets
from tdesign.design.calibration import matched_modes
from tdesign.io.model_file import load_model
from tdesign.io.yaml_io import YamlDocument

STUDIES = Path(__file__).parents[1] / "studies"
MODEL = STUDIES / "models" / "dsm_ttail.yaml"
CALIBRATED = STUDIES / "models" / "dsm_ttail_calibrated.yaml"
SETTINGS = FlutterSettings(n_modes=12, n_speeds=40)
# the envelope's basis: 32 modes (16 leave V_f 10 % low at phi_st = 12 deg, 24 within 1 %)
ANTISYMMETRIC = FlutterSettings(n_modes=32, n_speeds=60, symmetry="antisymmetric")
ANGLES = (-1.0, -0.5, 0.0, 0.5, 1.0)
# What tdesign run studies/dsm_calibration.yaml wrote into dsm_ttail_calibrated.yaml: the
# mode matched to each target of the study, in the study's order (Tables 2, 1 and 3).
CALIBRATED_HZ = (0.9250, 1.458, 3.070, 7.443, 8.907, 12.21,
                 1.827, 2.620, 4.517, 10.37, 11.19, 11.96, 10.19, 19.21, 18.43)
# the envelope's lattice: every panel count of the model file times four (converged: see
# tests/test_junction.py and docs/guide.md, "The T-junction")
ENVELOPE_REFINEMENT = 4.0


@pytest.fixture(scope="module")
def model():
    return load_model(MODEL).aeroelastic()


@pytest.fixture(scope="module")
def calibrated():
    return load_model(CALIBRATED).aeroelastic()


def test_calibrated_model_meets_the_published_frequencies_in_order_and_description():
    targets = YamlDocument(STUDIES / "dsm_calibration.yaml").data["analysis"]["frequencies"]
    loaded = load_model(CALIBRATED)
    pairs = matched_modes(loaded.structure, frequency_targets(
        loaded, YamlDocument(CALIBRATED).data, targets), 24)
    for (target, frequency, description, _), pinned in zip(pairs, CALIBRATED_HZ):
        assert description == target.description, target
        assert abs(frequency / target.frequency_hz - 1.0) < 0.05, (target, frequency)
        assert frequency == pytest.approx(pinned, rel=1e-3)
    # the order of Tables 1 and 2 (Table 3's elevator modes are a separate list)
    for symmetry in ("antisymmetric", "symmetric"):
        listed = [(t.frequency_hz, f) for t, f, _, _ in pairs
                  if t.symmetry == symmetry and not t.description.endswith("elevator")]
        assert [f for _, f in sorted(listed)] == sorted(f for _, f in listed), symmetry


@pytest.fixture(scope="module")
def converged():
    """The calibrated model on the envelope's lattice."""
    return load_model(CALIBRATED, ENVELOPE_REFINEMENT).aeroelastic()


@pytest.mark.slow
def test_calibrated_model_bends_216_mm_at_12_deg_setting(converged):
    """Met on the converged static solution: all FE DOFs (20 modes leave it 4 % stiff) and
    the envelope's lattice."""
    from tdesign.aeroelastic.static import static_equilibrium_full
    from tdesign.structure.assembly import assemble

    at = converged.with_setting(math.radians(12.0))
    result = static_equilibrium_full(at, condition_from_degrees(0.0, speed=25.5),
                                     assemble(at.structure))
    assert result.converged
    tip = result.tip_displacements().set_index("surface").loc["stabilizer_right", "dy_m"]
    assert tip == pytest.approx(0.216, rel=0.01)       # what the calibration reached


@pytest.mark.slow
def test_calibrated_antisymmetric_flutter_speed_is_pinned(converged):
    """The envelope's reference point (alpha = phi_st = 0, full linearisation, initial
    geometry, the envelope's lattice): fin bending-torsion flutter near the paper's
    frequencies."""
    result = flutter_analysis(converged, condition_from_degrees(0.0), ANTISYMMETRIC)
    assert result.flutter_speed == pytest.approx(23.548, rel=2e-3)
    assert 1.1 < result.flutter_frequency_hz < 1.7
    assert result.critical_mode == "bending of fin"


@pytest.mark.slow
def test_the_symmetries_are_separate_flutter_problems_in_a_symmetric_condition(calibrated):
    """No sideslip, no deflection: the generalized forces do not couple symmetric and
    antisymmetric modes, so flutter of all modes is the earlier of the two."""
    model = calibrated.with_setting(math.radians(3.0))
    condition = condition_from_degrees(4.0)
    speeds = {symmetry: flutter_analysis(model, condition, FlutterSettings(
        n_modes=16, n_speeds=60, symmetry=symmetry)).flutter_speed
        for symmetry in ("all", "antisymmetric", "symmetric")}
    assert speeds["all"] == pytest.approx(min(speeds["antisymmetric"], speeds["symmetric"]),
                                          rel=2e-4)
    assert speeds["antisymmetric"] != pytest.approx(speeds["symmetric"], rel=0.02)


@pytest.mark.slow
@pytest.mark.parametrize("which", ["representative", "calibrated"])
@pytest.mark.parametrize("varied", ["phi_st", "alpha"])
def test_flutter_speed_has_no_jump_through_zero(model, calibrated, which, varied):
    """At phi_st = 0 the stabilizer-root filaments lie on the fin tip; a modelling artefact at
    the junction (or a coordinate-based coupling) shows up as a jump in V_f exactly there.  The
    steps next to zero must be no larger than the neighbouring ones.  The calibrated model is
    checked on its antisymmetric flutter, the envelope's."""
    subject, settings = ((model, SETTINGS) if which == "representative"
                         else (calibrated, ANTISYMMETRIC))
    speeds = []
    for angle in ANGLES:
        phi = angle if varied == "phi_st" else 0.0
        alpha = angle if varied == "alpha" else 0.0
        result = flutter_analysis(subject.with_setting(math.radians(phi)),
                                  condition_from_degrees(alpha), settings)
        speeds.append(result.flutter_speed)
    steps = np.abs(np.diff(speeds))
    inner, outer = steps[1:3], steps[[0, 3]]
    assert inner.max() <= outer.max() + 0.1, (speeds, steps)
