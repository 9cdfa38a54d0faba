"""Requirements in the form CS 25.629 states them: V_D, the damping margin, failure cases.

The damping margin (``design/damping.py``) is checked against the roots of the quadratic
eigenproblem solved another way (the generalized companion pencil, no state matrix, no
inverse of M) and its design derivative against central differences, on a random system and
through the whole sizing problem of the representative T-tail.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy import linalg

from derivatives import central
from tdesign.cli import main
from tdesign.design.damping import damping_margin, damping_speeds
from tdesign.design.reduced import reduced_structure

ROOT = Path(__file__).parents[1]


def _system(seed: int = 1, m: int = 6):
    rng = np.random.default_rng(seed)
    a = rng.normal(size=(m, m))
    stiffness = a @ a.T + 50.0 * m * np.eye(m)
    b = rng.normal(size=(m, m))
    mass = b @ b.T / m + np.eye(m)
    cq = 2.0 * rng.normal(size=(m, m))
    cqdot = -0.5 * np.eye(m) + 0.1 * rng.normal(size=(m, m))
    d_k = rng.normal(size=(m, m))
    d_m = np.outer(rng.normal(size=m), rng.normal(size=m))
    return stiffness, mass, cq, cqdot, [(np.diag(10.0 * rng.normal(size=m)), np.zeros((m, m))),
                                        (d_k + d_k.T, d_m + d_m.T)]


def _companion_damping(stiffness, mass, damping, cq, cqdot, density, speed):
    """Damping ratios of the oscillatory roots of ``s^2 M + s (D - rho V Cqdot) + (K - rho
    V^2 Cq)``, from the generalized companion pencil ``A z = s B z``."""
    m = len(mass)
    k_eff = stiffness - density * speed**2 * cq
    d_eff = damping - density * speed * cqdot
    a = np.block([[np.zeros((m, m)), np.eye(m)], [-k_eff, -d_eff]])
    b = np.block([[np.eye(m), np.zeros((m, m))], [np.zeros((m, m)), mass]])
    roots = linalg.eigvals(a, b)
    roots = roots[roots.imag > 1e-6 * np.abs(roots)]
    return -roots.real / np.abs(roots)


def test_the_damping_margin_is_the_lowest_branch_damping_and_its_gradient_is_exact():
    stiffness, mass, cq, cqdot, derivatives = _system()
    reduced = reduced_structure(stiffness, mass, 0.02)
    speeds = damping_speeds(8.0, 8)
    assert speeds[0] == pytest.approx(1.0) and speeds[-1] == 8.0
    margin = damping_margin(reduced, cq, cqdot, 1.2, speeds, 0.015, derivatives)
    zetas = np.concatenate([_companion_damping(stiffness, mass, reduced.damping, cq, cqdot, 1.2,
                                               v) for v in speeds])
    assert margin.lowest == pytest.approx(zetas.min(), rel=1e-9)
    # the KS aggregate bounds the smallest margin from below, within log(count) / weight
    smallest = zetas.min() / 0.015 - 1.0
    assert smallest - math.log(len(zetas)) / 100.0 <= margin.value <= smallest + 1e-12
    for i, (d_k, d_m) in enumerate(derivatives):
        def at(step, d_k=d_k, d_m=d_m):
            moved = reduced_structure(stiffness + step * d_k, mass + step * d_m, 0.02)
            return damping_margin(moved, cq, cqdot, 1.2, speeds, 0.015, [(d_k, d_m)]).value
        assert margin.gradient[i] == pytest.approx(central(at, 1e-6), rel=1e-6)


def _problem(damping_margin=0.015):
    from test_sizing import dsm_problem

    problem = dsm_problem(targets=22.0, points=((4.0, 6.0),))
    from dataclasses import replace
    settings = replace(problem.settings, damping=0.02, damping_margin=damping_margin)
    return type(problem)(problem.build, problem.parameters, problem.lower, problem.upper,
                         problem.initial, problem.points, settings, problem.names)


@pytest.mark.slow
def test_the_deformed_damping_margin_is_the_deformed_flutter_analysis_lowest_damping():
    """On the deformed geometry the damping margin is assessed on a design, the static
    equilibrium solved at every speed of its grid: its lowest damping ratio up to V_D is
    the lowest of the V-g table of the flutter analysis with the deformation, on the same
    speeds (the whole grid, ``full_sweep``) and the design's own modes -- another path
    through the equilibria, the modal basis and the eigenvalues."""
    from dataclasses import replace

    from test_sizing import dsm_problem
    from tdesign.aero.flight import FlightCondition
    from tdesign.aeroelastic.analysis import FlutterSettings, flutter_analysis

    problem = dsm_problem(targets=17.5, points=((4.0, 6.0),), deformed=True, n_modes=10)
    settings = replace(problem.settings, damping=0.02, damping_margin=0.015,
                       damping_speeds=12)
    problem = type(problem)(problem.build, problem.parameters, problem.lower, problem.upper,
                            problem.initial, problem.points, settings, problem.names)
    assert not problem.evaluate(problem.initial).damping_points   # assessed, not constrained
    design = problem.initial * np.array([1.1, 0.9, 1.0, 1.0, 1.0])
    (index, lowest, speed, frequency), = problem.damping_assessment(design)
    model = problem.build(design).with_setting(np.radians(6.0))
    reference = flutter_analysis(model, FlightCondition(1.0, 1.225, np.radians(4.0), 0.0, {}),
                                 FlutterSettings(n_modes=10, n_speeds=12, speed_max=17.5,
                                                 damping=0.02, deformed=True,
                                                 full_sweep=True))
    table = reference.table
    assert np.allclose(np.unique(table.speed_mps), damping_speeds(17.5, 12))
    oscillatory = table[table.frequency_hz > 1e-3]
    worst = oscillatory.loc[oscillatory.damping_ratio.idxmin()]
    # stable to V_D, the aerodynamics taking much of the structural damping away
    assert index == 0 and 0.0 < lowest < 0.5 * 0.02
    assert lowest == pytest.approx(worst.damping_ratio, rel=1e-6)
    assert speed == pytest.approx(worst.speed_mps)
    assert frequency == pytest.approx(worst.frequency_hz, rel=1e-6)


def test_the_sizing_problem_carries_the_damping_margin_with_exact_derivatives():
    """On the representative T-tail: one damping constraint per nominal point after the
    speed constraints, its gradient the central difference of the whole evaluation."""
    problem = _problem()
    x0 = problem.initial.copy()
    x0[-1] = 0.05                       # the elevator balance mass off its bound at 0
    problem = problem.with_basis(x0)
    base = problem.evaluate(x0)
    assert base.damping_points == (0,) and len(base.constraints) == 2
    assert base.constraint_jacobian.shape == (2, problem.size)
    assert base.constraints[1] == base.damping[0]
    lowest, speed, frequency = base.damping_lowest[0]
    assert 0.0 < speed <= 22.0 and frequency > 0.0
    # a step of 1e-3 of each range: the stabilizer height's quotient carries 1e-9 of noise in
    # the margin below that (measured: 31.52542 at 1e-3, 31.5245 at 1e-4, 31.486 at 1e-6,
    # the exact 31.52518), while at 1e-3 the rudder spring's wide range leaves 2.5e-5 of
    # truncation (it agrees to 3e-9 at 1e-5)
    for i in range(problem.size):
        h = 1e-3 * (problem.upper[i] - problem.lower[i])
        direction = np.eye(problem.size)[i]
        fd = central(lambda t: problem.evaluate(x0 + t * direction).damping[0], h)
        assert base.damping_gradients[0, i] == pytest.approx(fd, rel=5e-5, abs=1e-9)
    again = type(base).from_dict(base.to_dict())            # through the evaluation log
    assert again.damping == base.damping and np.array_equal(again.constraints,
                                                             base.constraints)


def test_dive_speed_sets_the_rule_s_requirements(tmp_path):
    """``dive_speed_mps`` is V_D: V_target = V_D with the nominal margin 0.15 unless one is
    given, the failure cases' requirement V_D."""
    from tdesign.study.study_file import load_study

    source = yaml.safe_load((ROOT / "studies" / "dsm_sizing.yaml").read_text())
    source["model"] = str(ROOT / "studies" / "models" / "dsm_ttail_calibrated.yaml")
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(source))
    analysis = load_study(path).spec.analysis
    assert analysis.target_speed_mps == analysis.dive_speed_mps == 12.0
    assert analysis.margin == 0.15 and all(c.margin == 0.0 for c in analysis.failure_cases)
    source["analysis"]["margin"] = 0.2
    path.write_text(yaml.safe_dump(source))
    assert load_study(path).spec.analysis.margin == 0.2
    assert main(["validate", str(path)]) == 0


@pytest.mark.slow
def test_a_damping_margin_is_met_costs_mass_and_the_flutter_analysis_confirms_it(tmp_path):
    """The representative T-tail sized flutter-free to V_D = 23.1 m/s with and without a
    damping margin of 0.009 on every branch up to V_D (structural 0.01): with it the margin
    is met where the baseline misses it, the optimum is
    heavier, and ``tdesign flutter`` on the optimum model (its own 8 modes, the same speed
    grid) finds the same lowest damping ratio at each point as the sizing did."""
    import pandas as pd

    from test_sizing import sizing_study

    runs = {}
    # flutter-free to V_D = 23.1 m/s itself (margin 0), where the speed constraint binds: at
    # V_D the critical branch's damping is then only what the margin asks for (up to 22 m/s,
    # below the 1.05 x 22 m/s requirement, this T-tail's steep flutter onset leaves the
    # critical branch damped above 0.01 and the margin cannot bind)
    for name, extra in (("speed", {}), ("damping", {"damping_margin": 0.009})):
        path = sizing_study(tmp_path, name=name, target_speed_mps=23.1, margin=0.0, **extra)
        assert main(["run", str(path), "--out", str(tmp_path / name)]) == 0
        runs[name] = pd.read_csv(tmp_path / name / "sizing_runs.csv").iloc[0]
    out = tmp_path / "damping"
    damping = pd.read_csv(out / "sizing_damping.csv")
    assert list(damping.alpha_deg) == [0.0, 4.0]
    assert (damping.optimum_damping >= 0.009 * (1 - 1e-4)).all()
    assert (damping.baseline_damping < 0.009).all()          # the baseline misses it
    assert runs["damping"].feasible and runs["damping"].mass_kg > 1.001 * runs["speed"].mass_kg
    # without the margin the optimum flutters within 1 % above V_D: its critical branch is
    # barely damped there
    plain = pd.read_csv(tmp_path / "speed" / "sizing_constraints.csv")
    assert plain.margin_pct.min() < 1.0
    requirements = pd.read_csv(out / "sizing_requirements.csv").set_index("requirement")
    assert requirements.loc["damping margin", "optimum"] == pytest.approx(
        damping.optimum_damping.min())
    for row in damping.itertuples():
        table = tmp_path / f"vg_{row.point}"
        assert main(["flutter", str(out / "optimum_model.yaml"), "--alpha-deg",
                     str(row.alpha_deg), "--phi-st-deg", str(row.phi_st_deg), "--modes", "8",
                     "--speed-max", "23.1", "--speeds", "12", "--out", str(table)]) == 0
        vg = pd.read_csv(table / "vg.csv")
        lowest = vg[vg.frequency_hz > 0].damping_ratio.min()
        assert lowest == pytest.approx(row.optimum_damping, rel=1e-5)
    report = (out / "report.md").read_text()
    assert "damping margin: required 0.009 damping ratio" in report


@pytest.mark.slow
def test_the_damping_margin_is_verified_on_more_modes_and_assessed_on_the_deformed_optimum(
        tmp_path):
    """A damping margin is a constraint of the initial-geometry runs and verified by their
    optimum checks (the lowest damping ratio of each check's V-g table up to V_D, V_D on its
    grid); on the deformed geometry it is assessed on the optimum (the static equilibrium at
    every grid speed) and verified by its checks (every grid speed's equilibrium up to V_D).
    Here both runs are caught: the initial optimum keeps 0.009 on its sizing model (8 modes)
    but its critical branch is damped only 0.006 at V_D on 10 modes (its flutter speed 2 %
    lower there), and the deformed run, sized to the critical speed alone from it, ends with
    that branch barely damped at V_D; each is not_verified -- never silently feasible --, and
    ``tdesign flutter`` on the optimum models finds the same lowest damping ratios."""
    import pandas as pd

    from test_sizing import VARIABLES, sizing_study

    path = sizing_study(tmp_path, target_speed_mps=17.5, margin=0.0, damping_margin=0.009,
                        alpha_deg=[4.0], variables=[VARIABLES[1]], deformed_drivers=["slsqp"])
    study = yaml.safe_load(path.read_text())
    path.write_text(yaml.safe_dump({**study, "outputs": {"convergence_modes": 10}}))
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 0
    runs = pd.read_csv(out / "sizing_runs.csv").set_index("run")
    requirements = pd.read_csv(out / "sizing_requirements.csv")
    damping = requirements[requirements.quantity == "damping_ratio"].set_index("run")
    assert damping.loc["slsqp_initial", "requirement"] == "damping margin"
    assert damping.loc["slsqp_initial", "optimum"] >= 0.009 * (1 - 1e-4)
    assessed = damping.loc["slsqp_deformed"]
    assert assessed.requirement.startswith("damping margin (assessed")
    assert assessed.optimum < 0.009 and not assessed.binds
    assert runs.feasible.all()                                # on their constraints
    assert (runs.status == "not_verified").all()
    # the deformed run's assessment, through the deformed flutter analysis on every speed
    table = tmp_path / "vg"
    assert main(["flutter", str(out / "optimum_models" / "slsqp_deformed.yaml"),
                 "--alpha-deg", "4", "--phi-st-deg", "6", "--modes", "8", "--deformed",
                 "--full-sweep", "--speed-max", "17.5", "--speeds", "12", "--out",
                 str(table)]) == 0
    vg = pd.read_csv(table / "vg.csv")
    assert vg[vg.frequency_hz > 1e-3].damping_ratio.min() == pytest.approx(assessed.optimum,
                                                                          rel=1e-5)
    # the checks: every critical speed meets 17.5 m/s; the initial optimum keeps the damping
    # margin on its own 8 modes and not on 10, the deformed one on neither (its checks solve
    # every grid speed's equilibrium up to V_D, stride above)
    checks = pd.read_csv(out / "sizing_mesh_convergence.csv")
    checks = checks[checks.kind.isin(["refinement", "modes"])].set_index(["run", "kind"])
    assert checks.meets.all()
    assert checks.loc[("slsqp_initial", "refinement"), "meets_damping"]
    assert not checks.loc[("slsqp_initial", "modes"), "meets_damping"]
    assert checks.loc[("slsqp_initial", "modes"), "lowest_damping"] < 0.009
    assert not checks.loc["slsqp_deformed"].meets_damping.any()
    top = 17.5 * 40 / math.floor(40 * 17.5 / (1.5 * 17.5))       # V_D on the grid
    for run, extra in (("slsqp_initial", []), ("slsqp_deformed", ["--deformed", "--dense-to",
                                                                  "17.5"])):
        for modes, kind in ((8, "refinement"), (10, "modes")):
            table = tmp_path / f"check_vg_{run}_{modes}"
            assert main(["flutter", str(out / "optimum_models" / f"{run}.yaml"),
                         "--alpha-deg", "4", "--phi-st-deg", "6", "--modes", str(modes),
                         "--speed-max", str(top), "--speeds", "40", "--out", str(table),
                         *extra]) == 0
            vg = pd.read_csv(table / "vg.csv")
            assert np.isclose(vg.speed_mps, 17.5).any()
            below = vg[vg.speed_mps <= 17.5 * (1 + 1e-9)]
            assert below.speed_mps.nunique() == 40 * 17.5 / top       # every grid speed
            below = below[below.frequency_hz > 1e-3]
            # abs: a deformed equilibrium's iteration tolerance, on a ratio near zero
            assert checks.loc[(run, kind), "lowest_damping"] == pytest.approx(
                below.damping_ratio.min(), rel=1e-6, abs=1e-8)
    assert "lowest damping ratio up to V_D" in (out / "report.md").read_text()


@pytest.mark.slow
def test_an_optimum_the_converged_model_does_not_confirm_is_sized_again_or_not_verified(
        tmp_path, monkeypatch):
    """The calibrated T-tail sized on 24 modes at alpha +4 / phi_st +6 deg to 1.15 V_D: its
    optimum misses the requirement on 32 modes and on the twice-refined lattice (the
    sizing's model is 0.5 % optimistic there).  Without refreshes the run is reported
    ``not_verified``; with them (the default) the same store is sized again from that
    optimum with the point's requirement corrected by the measured error, and the new optimum
    meets it on every lattice and basis, at a small cost in mass."""
    import pandas as pd

    from tdesign.analyses import sizing

    study = yaml.safe_load((ROOT / "studies" / "dsm_sizing.yaml").read_text())
    study["model"] = str(ROOT / "studies" / "models" / "dsm_ttail_calibrated.yaml")
    study["analysis"].update(alpha_deg=[4.0], phi_st_deg=[6.0], drivers=["slsqp"],
                             deformed_drivers=[], failure_cases=[], case_costs=False)
    study["executor"] = {"workers": 1}
    study["outputs"] = {"convergence_mesh": {"refinements": [1, 2]}, "convergence_modes": 32}
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(study))
    out = tmp_path / "out"
    monkeypatch.setattr(sizing, "VERIFY_REFRESHES", 0)
    assert main(["run", str(path), "--out", str(out)]) == 0
    first = pd.read_csv(out / "sizing_runs.csv").iloc[0]
    checks = pd.read_csv(out / "sizing_mesh_convergence.csv")
    assert first.status == "not_verified" and not first.verified
    assert not checks[checks.kind != "richardson"].meets.all()
    assert "NOT verified" in (out / "report.md").read_text()
    monkeypatch.setattr(sizing, "VERIFY_REFRESHES", 2)
    assert main(["run", str(path), "--out", str(out)]) == 0
    final = pd.read_csv(out / "sizing_runs.csv").iloc[0]
    checks = pd.read_csv(out / "sizing_mesh_convergence.csv")
    assert final.status == "ok" and final.verified and final.refresh >= 1
    meshes = checks[checks.kind != "richardson"]
    assert meshes.meets.all() and (meshes.flutter_speed_mps >= 13.8).all()
    assert first.mass_kg < final.mass_kg < 1.01 * first.mass_kg
    constraints = pd.read_csv(out / "sizing_constraints.csv")
    assert (constraints.sizing_required_speed_mps > constraints.required_speed_mps).all()


def test_a_tolerance_end_is_the_design_with_its_variable_scaled_and_exact_in_gradient():
    """Both ends of a +-30 % band on the rudder actuator of the representative T-tail: each
    end's critical speed is the nominal one of the design with the actuator at 0.7 / 1.3 times
    its value (each on its own modes), and its gradient -- the scaled variable's derivative
    carries the factor -- matches central differences of the whole evaluation."""
    from tdesign.analyses.sizing_run import sizing_problem
    from tdesign.io.yaml_io import YamlDocument
    from test_sizing import MODEL, VARIABLES, assert_speed_gradients

    data = YamlDocument(MODEL).data
    spec = {"variables": VARIABLES, "alpha_deg": [4.0], "phi_st_deg": [6.0],
            "target_speed_mps": 22.0, "margin": 0.05, "speed_max_mps": None, "n_speeds": 30,
            "linearization": "full",
            "tolerances": [{"variable": "rudder_actuator", "band": 0.3}]}
    settings = {"n_modes": 8, "damping": 0.01, "density_kgpm3": 1.225, "tolerance": 1e-4}
    problem, _ = sizing_problem(data, str(MODEL), spec, settings, False)
    plain, _ = sizing_problem(data, str(MODEL), {**spec, "tolerances": []}, settings, False)
    assert [c.name for c in problem.cases] == ["rudder_actuator -30 %", "rudder_actuator +30 %"]
    x0 = problem.initial.copy()
    x0[-1] = 0.05                       # the elevator balance mass off its bound at 0
    problem = problem.with_basis(x0)
    base = problem.evaluate(x0)
    assert base.requirements == pytest.approx([23.1] * 3)
    rudder = 3
    for end, factor in ((1, 0.7), (2, 1.3)):
        scaled = x0.copy()
        scaled[rudder] *= factor
        assert base.speeds[end] == pytest.approx(
            plain.with_basis(scaled).evaluate(scaled).speeds[0], rel=1e-8)
    # (without the factor the rudder's derivative at the ends would be 30 % off)
    assert_speed_gradients(problem, x0, base)
