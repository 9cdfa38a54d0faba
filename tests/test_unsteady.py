"""Unsteady aerodynamics (issue 18): doublet lattice on the tool's panels, p-k, Roger's RFA.

Checked against Theodorsen's closed form (a typical section, exact 2-D unsteady theory), the
tool's own vortex lattice at zero frequency, and each other.
"""

from __future__ import annotations

import math
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy.special import hankel2

from tdesign import FlightCondition
from tdesign.aero.analysis import steady_lattice
from tdesign.aero.doublet_lattice import doublet_grid, generalized_forces, pressure_influence
from tdesign.aero.flight import condition_from_degrees
from tdesign.aeroelastic.analysis import FlutterSettings, flutter_analysis
from tdesign.aeroelastic.pk import pk_flutter
from tdesign.aeroelastic.rational import roger_fit
from tdesign.aeroelastic.stability import polish
from tdesign.coupling.generalized import linearisation_base
from tdesign.coupling.unsteady import UnsteadyForces, doublet_lattice_forces, unsteady_forces
from tdesign.design.reduced import reduced_structure
from tdesign.errors import InputError
from tdesign.io.model_file import load_model
from tdesign.structure.assembly import assemble
from tdesign.structure.modes import modal_analysis

from derivatives import central
from planforms import lift_slope, rectangular_wing

REFERENCE = "studies/models/dsm_ttail_calibrated.yaml"

# Hodges and Pierce's typical section: a = -1/5, x_theta = 1/10, mu = 20, r^2 = 6/25,
# sigma = omega_h / omega_theta = 2/5 (b = 1 m, omega_theta = 1 rad/s, rho = 1 kg/m^3)
B, A, X_THETA, MU, R2, SIGMA = 1.0, -0.2, 0.1, 20.0, 6.0 / 25.0, 0.4


def theodorsen(k: np.ndarray) -> np.ndarray:
    """C(k) = H1(k) / (H1(k) + i H0(k)) (Hankel functions of the second kind), C(0) = 1."""
    k = np.asarray(k, dtype=float)
    value = np.ones(k.shape, dtype=complex)
    positive = k > 0.0
    h1, h0 = hankel2(1, k[positive]), hankel2(0, k[positive])
    value[positive] = h1 / (h1 + 1j * h0)
    return value


def section_forces(kappa: np.ndarray, b: float = B, a: float = A) -> np.ndarray:
    """Theodorsen's generalized forces (K, 2, 2) per unit span and rho U^2 on (h down, theta
    nose up about the axis at ``a`` semichords aft of mid-chord), wavenumbers ``kappa``."""
    c = theodorsen(kappa * b)
    ik = 1j * kappa
    q = np.empty((len(kappa), 2, 2), dtype=complex)
    q[:, 0, 0] = np.pi * b**2 * kappa**2 - 2 * np.pi * b * c * ik
    q[:, 0, 1] = -(np.pi * b**2 * (ik + a * b * kappa**2)
                   + 2 * np.pi * b * c * (1 + ik * b * (0.5 - a)))
    q[:, 1, 0] = -np.pi * b**3 * a * kappa**2 + 2 * np.pi * b**2 * (a + 0.5) * c * ik
    q[:, 1, 1] = (np.pi * b**2 * (-ik * b * (0.5 - a) + b**2 * (1 / 8 + a**2) * kappa**2)
                  + 2 * np.pi * b**2 * (a + 0.5) * c * (1 + ik * b * (0.5 - a)))
    return q


def section_structure():
    mass = MU * math.pi * B**2
    matrix = np.array([[mass, mass * X_THETA * B], [mass * X_THETA * B, mass * R2 * B**2]])
    stiffness = np.diag([mass * SIGMA**2, mass * R2 * B**2])
    return reduced_structure(stiffness, matrix, 0.0)


def _section_table(count: int = 40, top: float = 6.0) -> UnsteadyForces:
    kappa = np.concatenate([[0.0], np.geomspace(1e-3, top, count)])
    return UnsteadyForces(kappa, section_forces(kappa), 0.0, "classical")


def test_the_doublet_lattice_at_zero_frequency_is_the_vortex_lattice():
    """A flat A = 8 wing: the lift slope of the doublet lattice at k = 0 (normalwash alpha on
    every box) equals the tool's vortex lattice on the same panels."""
    geometry = rectangular_wing(8.0, 6, 24)
    grid = doublet_grid(steady_lattice(geometry, FlightCondition(1.0, 1.0, 0.0)))
    jump = pressure_influence(grid, 0.0, [0.0])[0] @ np.ones(grid.size)
    slope = float((jump * grid.areas * grid.normals[:, 1]).sum().real) / 8.0
    assert slope == pytest.approx(lift_slope(geometry), rel=1e-3)


def test_importing_the_kernel_leaves_numpy_warnings_on():
    """PanelAero switches numpy's floating-point warnings off for the process at import; the
    tool puts them back (a silent divide by zero elsewhere would hide a bug)."""
    code = ("import numpy as np; before = np.geterr(); import tdesign.aero.doublet_lattice; "
            "assert np.geterr() == before, np.geterr()")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_theodorsen_typical_section_by_the_p_k_method():
    """Hodges and Pierce's case, exact Theodorsen forces: U_F / (b omega_theta) = 2.184 and
    omega / omega_theta = 0.649 here (the issue quotes about 2.17 and 0.655: within 1 %),
    independent of the table's density."""
    structure = section_structure()
    speeds = np.linspace(0.2, 4.0, 40)
    fine = pk_flutter(structure, _section_table(200), 1.0, speeds, tolerance=1e-9)
    coarse = pk_flutter(structure, _section_table(16), 1.0, speeds, tolerance=1e-9)
    assert fine.stability.kind == "flutter" and fine.converged
    assert fine.flutter_speed / B == pytest.approx(2.17, rel=0.01)
    assert 2 * math.pi * fine.flutter_frequency_hz == pytest.approx(0.655, rel=0.01)
    assert coarse.flutter_speed == pytest.approx(fine.flutter_speed, rel=2e-4)
    # below flutter every branch is damped, above it the pitch branch is not
    table = fine.table
    below = table[table.speed_mps < 0.98 * fine.flutter_speed]
    above = table[(table.speed_mps > 1.02 * fine.flutter_speed) & (table.branch == 1)]
    assert (below.real_per_s <= 1e-12).all() and (above.real_per_s > 0).any()


def test_rational_approximation_matches_the_table_and_the_p_k_speed():
    """Roger's approximation with optimised lags fits Theodorsen's forces to 1 % at every
    frequency, and its state-space crossing (Newton's polish) is the p-k one within 1 %."""
    structure = section_structure()
    table = _section_table(40, 2.0)
    pk = pk_flutter(structure, table, 1.0, np.linspace(0.2, 4.0, 40), tolerance=1e-9)
    fit = roger_fit(table.wavenumbers, table.matrices, 4)
    assert fit.fit_error < 0.01
    point = polish(structure, fit, 1.0, pk.flutter_speed, pk.stability.eigenvalue, "pitch")
    assert point.converged
    assert point.speed == pytest.approx(pk.flutter_speed, rel=0.01)
    assert point.frequency_hz == pytest.approx(pk.flutter_frequency_hz, rel=0.01)
    # fixed lags fit worse than optimised ones: the optimisation is doing something
    assert roger_fit(table.wavenumbers, table.matrices, 4,
                     betas=2.0 * np.geomspace(0.05, 1.0, 4)).fit_error > 2 * fit.fit_error


def test_rational_pencil_derivatives_are_exact():
    """d A / d s and d A / d V of the rational pencil against central differences."""
    table = _section_table(40, 2.0)
    fit = roger_fit(table.wavenumbers, table.matrices, 3)
    s, speed, density = 0.05 + 0.7j, 2.1, 1.2
    by_s = central(lambda h: fit.matrix(s + h, speed, density), 1e-6)
    by_v = central(lambda h: fit.matrix(s, speed + h, density), 1e-6)
    assert np.allclose(fit.d_ds(s, speed, density), by_s, rtol=1e-7, atol=1e-9)
    assert np.allclose(fit.d_dv(s, speed, density), by_v, rtol=1e-7, atol=1e-9)
    # and the state-space eigenvalues are roots of the pencil
    values = np.linalg.eigvals(fit.state_matrix(section_structure(), speed, density))
    structure = section_structure()
    for value in values[np.abs(values.imag) > 0.1]:
        pencil = (value**2 * structure.mass + value * structure.damping + structure.stiffness
                  - fit.matrix(value, speed, density))
        assert abs(np.linalg.det(pencil)) <= 1e-8 * np.linalg.norm(structure.stiffness) ** 2


def _section_motions(points: np.ndarray, axis_x: float) -> tuple[np.ndarray, np.ndarray]:
    """Rotation and displacement (P, 3, 2) per unit plunge (down) and pitch (nose up about
    the spanwise axis through x = axis_x; the tool's x points to the nose, y up, z span)."""
    rotation = np.zeros((len(points), 3, 2))
    displacement = np.zeros((len(points), 3, 2))
    displacement[:, 1, 0] = -1.0
    rotation[:, 2, 1] = 1.0
    displacement[:, :, 1] = np.cross([0.0, 0.0, 1.0], points - [axis_x, 0.0, 0.0])
    return rotation, displacement


@pytest.mark.slow
def test_a_rigid_high_aspect_ratio_wing_on_springs_flutters_near_the_section():
    """The typical section built from the tool's parts: an A = 20 rigid rectangular wing on
    plunge and pitch springs, the doublet lattice on its panels.  The finite span leaves the
    flutter speed within 0.1 % of the section's and raises the frequency by 4 % (measured on
    6 x 80 panels: 2.182 and 0.676 against 2.184 and 0.649; the box count moves them by about
    1 %: 8 x 40 cosine gives 2.161, 6 x 160 2.188); bounded at 3 % and 6 %."""
    aspect_ratio, chord = 20.0, 2.0 * B
    geometry = rectangular_wing(aspect_ratio, 6, 80, spacing="uniform", chord=chord)
    grid = doublet_grid(steady_lattice(geometry, FlightCondition(1.0, 1.0, 0.0)))
    axis = -(1.0 + A) * B                                  # the leading edge is at x = 0
    rotation, displacement = _section_motions(grid.collocation, axis)
    _, at_loads = _section_motions(grid.force_points, axis)
    kappa = np.concatenate([[0.0], np.geomspace(1e-2, 3.0, 15)])
    span = aspect_ratio * chord
    forces = generalized_forces(grid, rotation, displacement, at_loads, kappa) / span
    table = UnsteadyForces(kappa, forces, 0.0, "classical")
    speeds = np.linspace(0.2, 4.0, 40)
    wing = pk_flutter(section_structure(), table, 1.0, speeds, tolerance=1e-8)
    section = pk_flutter(section_structure(), _section_table(40), 1.0, speeds, tolerance=1e-8)
    assert wing.stability.kind == "flutter"
    assert wing.flutter_speed == pytest.approx(section.flutter_speed, rel=0.03)
    assert wing.flutter_frequency_hz == pytest.approx(section.flutter_frequency_hz, rel=0.06)
    # the steady lift of the finite wing is below the section's (the tip loss)
    steady = forces[0].real[0, 1] / section_forces(np.zeros(1))[0].real[0, 1]
    assert 0.8 < steady < 0.95


@pytest.fixture(scope="module")
def reference_modes():
    model = load_model(REFERENCE).aeroelastic().with_setting(0.0)
    assembly = assemble(model.structure)
    return model, assembly, modal_analysis(assembly, 8)


def test_the_doublet_lattice_stiffness_at_zero_frequency_is_the_classical_cq(reference_modes):
    """On the reference T-tail's own lattice (phi_st = 0): Re Q_DLM(0) against the tool's
    classical Cq, within 1.5 % as a whole and 1 % on the six lowest modes' diagonal (the
    horseshoes' trailing legs run along x, the rings' along the panel sides: the two lattices
    differ by 0.2 % on x2, 0.4 % on x3); Q(0) is real."""
    model, assembly, modes = reference_modes
    condition = condition_from_degrees(0.0)
    base = linearisation_base(model, condition, "full", assembly)
    q_dlm = doublet_lattice_forces(base, assembly, modes.shapes, np.array([0.0, 0.5]))
    cq, _ = linearisation_base(model, condition, "classical", assembly).linearise(modes.shapes)
    assert np.abs(q_dlm[0].imag).max() == 0.0
    assert np.linalg.norm(q_dlm[0].real - cq) <= 0.015 * np.linalg.norm(cq)
    diagonal = np.diag(q_dlm[0].real)[:6] / np.diag(cq)[:6]
    assert np.all(np.abs(diagonal - 1.0) < 0.01), diagonal
    assert np.abs(q_dlm[1].imag).max() > 0.01 * np.abs(cq).max()   # unsteady at k > 0


def test_the_load_terms_are_the_steady_linearisations_increment(reference_modes):
    """``full`` minus ``classical`` forces is eq. 12's increment ``dCq + i kappa dCqdot`` at
    every frequency (the doublet lattice cancels), and at alpha = 4 deg it is not small."""
    model, assembly, modes = reference_modes
    condition = condition_from_degrees(4.0)
    kappa = np.array([0.0, 0.3, 1.0, 2.0])
    full = unsteady_forces(model, condition, "full", assembly, modes.shapes, kappa)
    classical = unsteady_forces(model, condition, "classical", assembly, modes.shapes, kappa)
    cq, cqdot = linearisation_base(model, condition, "full", assembly).linearise(modes.shapes)
    cq_c, cqdot_c = linearisation_base(model, condition, "classical",
                                       assembly).linearise(modes.shapes)
    increment = (cq - cq_c)[None] + 1j * kappa[:, None, None] * (cqdot - cqdot_c)[None]
    assert np.allclose(full.matrices - classical.matrices, increment, rtol=1e-10,
                       atol=1e-12 * np.abs(cq).max())
    assert np.linalg.norm(cq - cq_c) > 0.05 * np.linalg.norm(cq)


def test_reference_t_tail_unsteady_flutter_keeps_the_papers_effect(reference_modes):
    """The reference T-tail's antisymmetric flutter with unsteady forces: the p-k speed sits
    a few per cent above the quasi-steady one near the same 1.27 Hz, the RFA state space
    agrees with it within 1 %, and the drop from alpha = 0 to 4 deg (the paper's effect) keeps
    its size within 2 %."""
    model, _, _ = reference_modes
    settings = FlutterSettings(n_modes=8, symmetry="antisymmetric")
    speeds = {}
    for alpha in (0.0, 4.0):
        condition = condition_from_degrees(alpha)
        quasi = flutter_analysis(model, condition, settings)
        unsteady = flutter_analysis(model, condition,
                                    replace(settings, aerodynamics="unsteady"))
        assert unsteady.stability.kind == quasi.stability.kind == "flutter"
        assert 1.0 < unsteady.flutter_speed / quasi.flutter_speed < 1.06
        assert unsteady.flutter_frequency_hz == pytest.approx(quasi.flutter_frequency_hz,
                                                              rel=0.02)
        assert unsteady.extra["rfa_flutter_speed_mps"] == pytest.approx(
            unsteady.flutter_speed, rel=0.01)
        assert unsteady.extra["rfa_fit_error"] < settings.unsteady.rfa_tolerance
        speeds[alpha] = (quasi.flutter_speed, unsteady.flutter_speed)
    drop_quasi = speeds[4.0][0] / speeds[0.0][0]
    drop_unsteady = speeds[4.0][1] / speeds[0.0][1]
    assert drop_quasi < 0.9
    assert drop_unsteady == pytest.approx(drop_quasi, rel=0.02)


def test_too_few_lags_for_the_fit_tolerance_is_an_input_error(reference_modes):
    model, _, _ = reference_modes
    settings = FlutterSettings(n_modes=6, symmetry="antisymmetric", aerodynamics="unsteady")
    settings = replace(settings, unsteady=replace(settings.unsteady, rfa_lags=0,
                                                  rfa_tolerance=1e-4))
    with pytest.raises(InputError, match="raise rfa_lags"):
        flutter_analysis(model, condition_from_degrees(0.0), settings)


def test_flutter_command_with_unsteady_aerodynamics(capsys, tmp_path):
    """``tdesign flutter --aerodynamics unsteady`` is the analysis' one-case run: the same
    speed, the RFA speed and the reduced frequency in its JSON, and the V-g table and figure
    (with the branches' reduced frequencies)."""
    import json

    import pandas as pd

    from figures import assert_drawn_figure

    from tdesign.cli import main

    assert main(["flutter", REFERENCE, "--modes", "8", "--symmetry", "antisymmetric",
                 "--alpha-deg", "4", "--aerodynamics", "unsteady", "--json",
                 "--out", str(tmp_path)]) == 0
    output = json.loads(capsys.readouterr().out)
    assert_drawn_figure(tmp_path / "vg.png")
    table = pd.read_csv(tmp_path / "vg.csv")
    assert {"reduced_frequency", "damping_ratio", "frequency_hz"} <= set(table.columns)
    model = load_model(REFERENCE).aeroelastic().with_setting(0.0)
    direct = flutter_analysis(model, condition_from_degrees(4.0), FlutterSettings(
        n_modes=8, symmetry="antisymmetric", n_speeds=60, aerodynamics="unsteady"))
    assert output["flutter_speed_mps"] == pytest.approx(direct.flutter_speed, rel=1e-12)
    assert output["aerodynamics"] == "unsteady"
    assert output["rfa_flutter_speed_mps"] == pytest.approx(output["flutter_speed_mps"],
                                                            rel=0.01)
    k = output["reduced_frequency"]
    half_chord = 0.5 * model.geometry.reference.chord
    assert k == pytest.approx(2 * math.pi * output["flutter_frequency_hz"] * half_chord
                              / output["flutter_speed_mps"], rel=1e-12)


@pytest.mark.parametrize("options, expected", [
    (["--mach", "1"], "--mach: expected a subsonic Mach number in [0, 1)"),
    (["--reduced-frequency-max", "0"], "--reduced-frequency-max: expected a reduced frequency"),
    (["--reduced-frequencies", "3"], "--reduced-frequencies: expected a table size"),
    (["--rfa-lags", "0", "--rfa-tolerance", "0.0001"], "raise rfa_lags"),
])
def test_bad_unsteady_options_are_one_line_and_exit_2(options, expected, capsys):
    from tdesign.cli import main

    code = main(["flutter", REFERENCE, "--modes", "6", "--symmetry", "antisymmetric",
                 "--aerodynamics", "unsteady", *options])
    error = capsys.readouterr().err.strip()
    assert code == 2
    assert expected in error and len(error.splitlines()) == 1


@pytest.mark.parametrize("field, value, expected", [
    ("mach", 1.0, "settings.unsteady.mach"),
    ("n_reduced_frequencies", 2, "settings.unsteady.n_reduced_frequencies"),
    ("reduced_frequency_max", 20.0, "settings.unsteady.reduced_frequency_max"),
    ("lags", 4, "settings.unsteady.lags"),
])
def test_bad_unsteady_settings_in_a_study_are_one_line_and_exit_2(field, value, expected,
                                                                  tmp_path, capsys):
    import yaml

    from tdesign.cli import main

    study = {"name": "bad", "model": str(Path(REFERENCE).resolve()),
             "analysis": {"kind": "flutter", "alpha_deg": 0.0, "phi_st_deg": 0.0},
             "settings": {"aerodynamics": "unsteady", "unsteady": {field: value}}}
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(study))
    assert main(["validate", str(path)]) == 2
    error = capsys.readouterr().err.strip()
    assert expected in error and str(path) in error and len(error.splitlines()) == 1


@pytest.mark.slow
def test_an_envelope_with_both_aerodynamics_side_by_side(tmp_path):
    """An envelope listing both aerodynamics: each case runs its own, the rows are the plain
    analysis', the summary has a row per variant and the report compares them.  (At alpha =
    -4 deg the quasi-steady hump mode just touches zero damping at 29.8 m/s; the unsteady
    damping keeps it at -0.11 /s: no flutter up to 60 m/s, which is why the branch here is
    0-4 deg.)"""
    import pandas as pd
    import yaml

    from tdesign.cli import main

    study = {"name": "both", "model": str(Path(REFERENCE).resolve()),
             "analysis": {"kind": "envelope", "alpha_deg": [0.0, 2.0, 4.0],
                          "phi_st_deg": [0.0], "layout": "grid",
                          "aerodynamics": ["quasi_steady", "unsteady"]},
             "settings": {"symmetry": "antisymmetric", "n_modes": 8, "n_speeds": 40}}
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(study))
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 0
    table = pd.read_csv(out / "results.csv")
    assert sorted(table.aerodynamics.unique()) == ["quasi_steady", "unsteady"]
    model = load_model(REFERENCE).aeroelastic().with_setting(0.0)
    for row in table.itertuples():
        settings = FlutterSettings(n_modes=8, symmetry="antisymmetric", n_speeds=40,
                                   aerodynamics=row.aerodynamics)
        direct = flutter_analysis(model, condition_from_degrees(row.alpha_deg), settings)
        assert direct.stability.kind == "flutter"
        assert row.flutter_speed_mps == pytest.approx(direct.flutter_speed, rel=1e-9)
    summary = pd.read_csv(out / "envelope_summary.csv")
    assert sorted(summary.aerodynamics) == ["quasi_steady", "unsteady"]
    report = (out / "report.md").read_text()
    assert "unsteady against quasi-steady aerodynamics (3 points)" in report
    assert "spread" in report and "% unsteady" in report


GOLAND = "studies/models/goland_wing.yaml"


def test_repeated_modes_of_mirror_halves_are_symmetric_and_antisymmetric():
    """The Goland model's halves do not interact (clamped together at the root): every mode
    comes twice, and the pair is returned as one symmetric and one antisymmetric mode, still
    mass-orthonormal, at Goland's frequencies (7.66 Hz bending, 15.24 Hz torsion)."""
    from tdesign.structure.modes import mirror_operator

    assembly = assemble(load_model(GOLAND).aeroelastic().structure)
    modes = modal_analysis(assembly, 6)
    assert [label.symmetry for label in modes.labels] == ["symmetric", "antisymmetric"] * 3
    shapes = modes.shapes
    assert np.allclose(shapes.T @ assembly.mass @ shapes, np.eye(6), atol=1e-9)
    reflection = shapes.T @ mirror_operator(assembly).T @ assembly.mass @ shapes
    assert np.allclose(np.diag(reflection), [1, -1] * 3, atol=1e-9)
    assert modes.frequencies_hz[0] == pytest.approx(7.66, rel=0.01)
    assert modes.frequencies_hz[2] == pytest.approx(15.24, rel=0.01)
    # still eigenvectors of the restrained structure: K phi = w^2 M phi on the free DOFs
    stiffness, mass = assembly.reduced(assembly.stiffness), assembly.reduced(assembly.mass)
    vectors = modes.reduced_shapes
    residual = stiffness @ vectors - mass @ vectors * modes.omega**2
    assert np.abs(residual).max() <= 1e-6 * np.abs(stiffness @ vectors).max()


@pytest.mark.slow
def test_goland_wing_flutters_at_the_published_speed_with_unsteady_forces():
    """The Goland wing (with its image half: the symmetric modes), rho = 1.02 kg/m^3:
    published 3-D results 163.8-166 m/s near 11 Hz.  The doublet lattice plus p-k gives 166.4
    m/s at 11.20 Hz (k = 0.39 on the half chord) on 6 x 20 boxes a half, the RFA state space
    the same within 0.05 %; the quasi-steady forces put it 25 % low (124.4 m/s), which is what
    the unsteady option is for.  12 modes: the in-plane pair the air does not touch sits on
    the axis without damping and must not be taken for the crossing branch."""
    model = load_model(GOLAND).aeroelastic()
    settings = FlutterSettings(n_modes=12, symmetry="symmetric", density=1.02, damping=0.0,
                               speed_max=250.0, n_speeds=50, aerodynamics="unsteady")
    settings = replace(settings, unsteady=replace(settings.unsteady,
                                                  reduced_frequency_max=1.5))
    unsteady = flutter_analysis(model, condition_from_degrees(0.0), settings)
    assert unsteady.stability.kind == "flutter" and unsteady.converged
    assert 0.95 * 163.8 <= unsteady.flutter_speed <= 1.05 * 166.0
    assert unsteady.flutter_frequency_hz == pytest.approx(11.0, rel=0.05)
    assert "torsion" in unsteady.critical_mode
    assert unsteady.extra["rfa_flutter_speed_mps"] == pytest.approx(unsteady.flutter_speed,
                                                                    rel=0.01)
    quasi = flutter_analysis(model, condition_from_degrees(0.0),
                             replace(settings, aerodynamics="quasi_steady"))
    assert "torsion" in quasi.critical_mode
    assert quasi.flutter_speed < 0.85 * unsteady.flutter_speed


@pytest.mark.slow
def test_unsteady_flutter_on_the_deformed_geometry(reference_modes):
    """phi_st = 12 deg, the deformed geometry: the load terms of the static equilibrium at
    every speed on the doublet lattice of the planform.  The speed moves a few per cent from
    the quasi-steady one (measured: 10.85 against 11.04 m/s), the RFA of the flutter
    equilibrium's table agrees with p-k within 1 %, and each speed's equilibrium is solved
    once (no more static solves than speeds visited and refinement steps)."""
    model = load_model(REFERENCE).aeroelastic().with_setting(math.radians(12.0))
    settings = FlutterSettings(n_modes=16, symmetry="antisymmetric", n_speeds=40,
                               deformed=True)
    condition = condition_from_degrees(0.0)
    quasi = flutter_analysis(model, condition, settings)
    unsteady = flutter_analysis(model, condition, replace(settings, aerodynamics="unsteady"))
    assert unsteady.stability.kind == quasi.stability.kind == "flutter"
    assert unsteady.flutter_speed == pytest.approx(quasi.flutter_speed, rel=0.05)
    assert unsteady.flutter_speed != pytest.approx(quasi.flutter_speed, rel=1e-3)
    assert unsteady.extra["rfa_flutter_speed_mps"] == pytest.approx(unsteady.flutter_speed,
                                                                    rel=0.01)
    # every equilibrium solved once: one per speed of the V-g table and per refinement step
    for result in (quasi, unsteady):
        assert 0 < result.static_solves <= result.table.speed_mps.nunique() + result.iterations
    assert unsteady.extra["iterations"] > 0      # the flutter speed's own equilibrium


@pytest.mark.slow
def test_sizing_and_pareto_studies_with_unsteady_aerodynamics(tmp_path, capsys):
    """``settings.aerodynamics: unsteady`` in a sizing and a Pareto study: the optimum meets
    its requirement by the state space it was sized on, and its model re-evaluated by
    ``tdesign flutter --aerodynamics unsteady`` gives the same RFA speed (1e-6, on its own
    modes the sizing's Ritz basis is exact) and a p-k speed within 1 %; the Pareto front's
    points are feasible with unsteady forces too."""
    import json

    import pandas as pd
    import yaml

    from tdesign.cli import main
    from test_pareto import pareto_study
    from test_sizing import sizing_study

    path = sizing_study(tmp_path, alpha_deg=[4.0], name="unsteady_sizing")
    study = yaml.safe_load(path.read_text())
    study["settings"]["aerodynamics"] = "unsteady"
    path.write_text(yaml.safe_dump(study))
    out = tmp_path / "sizing"
    assert main(["run", str(path), "--out", str(out)]) == 0
    runs = pd.read_csv(out / "sizing_runs.csv")
    assert runs.feasible.all() and (runs.mass_kg < runs.baseline_mass_kg).all()
    required = runs.required_speed_mps.iloc[0]
    capsys.readouterr()
    assert main(["flutter", str(out / "optimum_model.yaml"), "--alpha-deg", "4",
                 "--phi-st-deg", "6", "--modes", "8", "--speed-max", str(1.5 * required),
                 "--speeds", "30", "--aerodynamics", "unsteady", "--json"]) == 0
    check = json.loads(capsys.readouterr().out)
    assert check["rfa_flutter_speed_mps"] >= required * (1 - 1e-3)
    assert check["flutter_speed_mps"] == pytest.approx(check["rfa_flutter_speed_mps"],
                                                       rel=0.01)
    path = pareto_study(tmp_path, name="unsteady_pareto", required_speeds_mps=[21.0, 23.0])
    study = yaml.safe_load(path.read_text())
    study["settings"]["aerodynamics"] = "unsteady"
    study["analysis"].pop("actuator_sweep")
    path.write_text(yaml.safe_dump(study))
    out = tmp_path / "pareto"
    assert main(["run", str(path), "--out", str(out)]) == 0
    front = pd.read_csv(out / "pareto.csv")
    assert front.feasible.all() and len(front) >= 2
    assert front.sort_values("required_flutter_speed_mps").mass_kg.is_monotonic_increasing


def test_gaf_command_prints_the_unsteady_table(capsys):
    """``tdesign gaf --aerodynamics unsteady --json``: the Q(k) table on the modes with the
    load terms; at k = 0 it is the doublet lattice's steady stiffness plus eq. 12's increment
    over the classical one (both from ``gaf`` itself, quasi-steady), real, and fitted."""
    import json

    from tdesign.cli import main

    def gaf(*options):
        assert main(["gaf", REFERENCE, "--alpha-deg", "4", "--modes", "6", "--json",
                     *options]) == 0
        return json.loads(capsys.readouterr().out)

    table = gaf("--aerodynamics", "unsteady", "--reduced-frequencies", "6")
    full, classical = gaf(), gaf("--linearization", "classical")
    q0 = np.array(table["Q_real"][0])
    increment = np.array(full["Cq"]) - np.array(classical["Cq"])
    cq_classical = np.array(classical["Cq"])
    assert len(table["reduced_frequencies"]) == 6 and table["reduced_frequencies"][0] == 0.0
    assert np.abs(np.array(table["Q_imag"][0])).max() == 0.0
    assert np.abs(np.array(table["Q_imag"][-1])).max() > 0.0
    assert np.linalg.norm(q0 - increment - cq_classical) <= 0.015 * np.linalg.norm(cq_classical)
    assert table["rfa_fit_error"] < 0.02


def test_the_steady_corrected_forces_equal_the_vortex_lattice_at_zero_frequency():
    """Issue 29: the doublet lattice's boxes lie in planes through the flow, so at phi_st 12
    deg its Q_DLM(0) misses the vortex lattice's classical Cq by 31 % on the 19 antisymmetric
    modes; the steady correction makes Q(0) the vortex lattice's (whole block, every
    linearisation) and keeps the doublet lattice's frequency dependence."""
    model = load_model(REFERENCE).aeroelastic().with_setting(math.radians(12.0))
    assembly = assemble(model.structure)
    modes = modal_analysis(assembly, 32)
    kept = [i for i, label in enumerate(modes.labels) if label.symmetry.startswith("anti")]
    shapes = modes.shapes[:, kept]
    condition = condition_from_degrees(4.0)
    kappa = np.array([0.0, 0.5, 1.0, 2.0])
    base = linearisation_base(model, condition, "full", assembly)
    q_dlm = doublet_lattice_forces(base, assembly, shapes, kappa)
    cq_c, _ = linearisation_base(model, condition, "classical", assembly).linearise(shapes)
    assert np.linalg.norm(q_dlm[0].real - cq_c) > 0.25 * np.linalg.norm(cq_c)
    for linearization in ("classical", "full"):
        forces = unsteady_forces(model, condition, linearization, assembly, shapes, kappa)
        cq, _ = linearisation_base(model, condition, linearization,
                                   assembly).linearise(shapes)
        assert np.linalg.norm(forces.matrices[0] - cq) <= 1e-12 * np.linalg.norm(cq)
        if linearization == "classical":
            assert np.allclose(forces.matrices - forces.matrices[0],
                               q_dlm - q_dlm[0], rtol=0, atol=1e-12 * np.abs(q_dlm).max())


@pytest.mark.parametrize("alpha, phi_st", [(4.0, 6.0), (0.0, 12.0)])
def test_zero_structural_damping_no_longer_hides_the_flutter(alpha, phi_st, tmp_path, capsys):
    """The issue's commands: at zeta = 0 a 25 Hz stabilizer in-plane branch is unstable from
    zero speed (negative aerodynamic damping); it is named and set aside, and both engines
    give the fin flutter that zeta = 0.001 gives (before: p-k "no flutter up to 60 m/s", the
    quasi-steady sweep "flutter at 0.001 m/s").  The 0.001 of damping moves the speed by
    0.4-0.5 % at alpha 4 / phi_st 6 and 0.6-0.9 % at alpha 0 / phi_st 12, where the damping
    curve is flat: there the zeta = 0 sweep's damping ratio at the zeta = 0.001 speed is
    -0.001 (measured -0.00107 with p-k), which is what the structural damping buys, so the
    difference is physics, not a defect of the sweep; no crossing lies outside the table."""
    import json

    from tdesign.cli import main

    for aerodynamics in ("quasi_steady", "unsteady"):
        speeds, tables = {}, {}
        for zeta in ("0", "0.001"):
            out = tmp_path / f"{aerodynamics}_{zeta}"
            assert main(["flutter", REFERENCE, "--alpha-deg", str(alpha), "--phi-st-deg",
                         str(phi_st), "--symmetry", "antisymmetric", "--modes", "32",
                         "--damping", zeta, "--aerodynamics", aerodynamics, "--speed-max",
                         "20", "--speeds", "81", "--out", str(out), "--json"]) == 0
            result = json.loads(capsys.readouterr().out)
            assert "torsion of fin" in result["critical_mode"]
            assert (len(result["unstable_from_zero"]) == 1) == (zeta == "0")
            if aerodynamics == "unsteady":
                assert not result["outside_table"]
            speeds[zeta] = result["flutter_speed_mps"]
            tables[zeta] = (pd.read_csv(out / "vg.csv"), result["critical_branch"])
        assert speeds["0"] < speeds["0.001"] <= 1.01 * speeds["0"]
        if alpha == 4.0:
            assert speeds["0.001"] <= 1.005 * speeds["0"]
        table, branch = tables["0"]
        curve = table[table.branch == branch].sort_values("speed_mps")
        ratio = np.interp(speeds["0.001"], curve.speed_mps, curve.damping_ratio)
        assert ratio == pytest.approx(-0.001, rel=0.2), ratio
