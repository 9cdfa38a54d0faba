"""Minimum-mass sizing: derivatives against finite differences, drivers, studies (issue 8)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml

from figures import assert_drawn_figure
from derivatives import central
from tdesign.aeroelastic.analysis import FlutterSettings, flutter_analysis
from tdesign.aero.flight import FlightCondition
from tdesign.aeroelastic.stability import critical_speed
from tdesign.design.critical import speed_gradient
from tdesign.design.drivers import run_driver
from tdesign.design.parameters import matrix_derivatives
from tdesign.design.problem import EnvelopePoint, SizingProblem, SizingSettings
from tdesign.errors import InputError
from tdesign.design.reduced import damping_derivative, reduced_structure
from tdesign.io.model_file import model_from_data
from tdesign.io.overrides import apply_overrides
from tdesign.analyses.sizing_run import design_overrides, resolve_variables
from tdesign.analyses.sizing_schema import DesignVariableSpec
from tdesign.io.yaml_io import YamlDocument

ROOT = Path(__file__).parents[1]
MODEL = ROOT / "studies" / "models" / "dsm_ttail.yaml"
VARIABLES = [
    {"name": "fin_width", "path": "structure.units.fin.spar.width_m", "min": 0.03, "max": 0.2},
    {"name": "fin_height", "path": "structure.units.fin.spar.height_m", "min": 0.004,
     "max": 0.015},
    {"name": "stab_height", "path": "structure.units.stabilizer.spar.height_m", "min": 0.005,
     "max": 0.02},
    {"name": "rudder_actuator",
     "path": "structure.hinges.rudder.attachments[1].actuator_stiffness_nmprad", "min": 5.0,
     "max": 500.0},
    {"name": "elevator_balance",
     "path": "structure.units.elevator.balance_masses[0].mass_kg", "min": 0.0, "max": 0.3},
]


def dsm_problem(targets=24.0, variables=VARIABLES, points=((0.0, 0.0), (4.0, 6.0)),
                deformed=False, n_modes=8, aerodynamics="quasi_steady",
                unsteady=None) -> SizingProblem:
    data = YamlDocument(MODEL).data
    specs = [DesignVariableSpec(**v) for v in variables]
    loaded = model_from_data(data, str(MODEL))
    parameters, lower, upper, initial = resolve_variables(data, specs, loaded.unit_families)

    def build(values):
        return model_from_data(apply_overrides(data, design_overrides(data, specs, values)),
                               str(MODEL)).aeroelastic()

    return SizingProblem(build, parameters, lower, upper, initial,
                         tuple(EnvelopePoint(np.radians(a), np.radians(p)) for a, p in points),
                         SizingSettings(target_speed=targets, n_modes=n_modes, n_speeds=30,
                                        deformed=deformed, aerodynamics=aerodynamics,
                                        **({} if unsteady is None else {"unsteady": unsteady})),
                         names=tuple(v["name"] for v in variables))


def test_modal_damping_derivative_matches_central_differences():
    """d(D~) from the Cholesky and square-root derivatives, with a repeated frequency."""
    rng = np.random.default_rng(3)
    basis = np.linalg.qr(rng.normal(size=(6, 6)))[0]
    stiffness = basis @ np.diag([1.0, 4.0, 4.0, 9.0, 16.0, 30.0]) @ basis.T
    mass = np.eye(6) + 0.1 * (lambda a: a @ a.T)(rng.normal(size=(6, 6)))
    d_stiffness = (lambda a: a + a.T)(rng.normal(size=(6, 6)))
    d_mass = (lambda a: a + a.T)(0.1 * rng.normal(size=(6, 6)))
    reduced = reduced_structure(stiffness, mass, 0.02)
    analytic = damping_derivative(reduced, d_stiffness, d_mass)
    numeric = central(lambda h: reduced_structure(stiffness + h * d_stiffness,
                                                  mass + h * d_mass, 0.02).damping, 1e-6)
    assert np.abs(analytic - numeric).max() <= 1e-6 * np.abs(numeric).max()
    # modal damping: Psi^T D~ Psi = 2 zeta Omega exactly
    psi = reduced.vectors
    assert np.allclose(psi.T @ reduced.damping @ psi, np.diag(0.04 * reduced.omega), atol=1e-12)


@pytest.mark.parametrize("mach", [0.0, 0.6])
def test_reduced_flutter_on_own_modes_equals_the_flutter_analysis(mach):
    """One stability engine: the sizing's reduced design on its own modes and the flutter
    analysis find the same crossing, polished to round-off (not to the search tolerance),
    at M 0 and at M 0.6 (the sizing's flight conditions carry the study's Mach)."""
    from tdesign.aeroelastic.unsteady_settings import UnsteadySettings

    problem = dsm_problem(n_modes=10, unsteady=UnsteadySettings(mach=mach))
    model = problem.build(problem.initial).with_setting(np.radians(6.0))
    condition = FlightCondition(1.0, 1.225, np.radians(4.0), 0.0, {}, mach)
    reference = flutter_analysis(model, condition, FlutterSettings(n_modes=10))
    evaluation = problem.evaluate(problem.initial)
    if mach:
        incompressible = flutter_analysis(model, FlightCondition(1.0, 1.225, np.radians(4.0)),
                                          FlutterSettings(n_modes=10))
        assert abs(reference.flutter_speed / incompressible.flutter_speed - 1.0) > 0.01
    assert reference.stability.kind == "flutter" and reference.converged
    # both are Newton-polished; what is left is the modes' round-off: the Ritz eigenproblem
    # and the modal solver reach the same modes by different routes, and the low frequencies
    # of a structure this stiff in places carry ~1e-8 of it (3e-9 in the speed across
    # OpenBLAS's kernels), four orders below the search tolerance
    assert evaluation.speeds[1] == pytest.approx(reference.flutter_speed, rel=1e-8)
    assert evaluation.frequencies_hz[1] == pytest.approx(reference.flutter_frequency_hz,
                                                         rel=2e-8)


@pytest.mark.slow
def test_deformed_flutter_analysis_and_the_sizings_matched_point_find_one_root():
    """One algorithm for one root on the deformed geometry: the flutter analysis brackets the
    crossing on its strided sweep of equilibria and finishes it as the sizing does, by the
    matched point ``V(u) = u`` of coefficients held fixed at each speed ``u``; on the sizing's
    own modes the two agree far inside the search tolerance (1e-4)."""
    problem = dsm_problem(n_modes=10, points=((4.0, 6.0),), deformed=True)
    evaluation = problem.evaluate(problem.initial)
    model = problem.build(problem.initial).with_setting(np.radians(6.0))
    reference = flutter_analysis(model, FlightCondition(1.0, 1.225, np.radians(4.0), 0.0, {}),
                                 FlutterSettings(n_modes=10, n_speeds=30, deformed=True,
                                                 speed_max=problem.settings.speeds()[-1]))
    assert reference.stability.kind == "flutter" and reference.converged
    assert evaluation.speeds[0] == pytest.approx(reference.flutter_speed, rel=1e-6)


def assert_speed_gradients(problem, x0, base, relative=1e-4, step=1e-4):
    """Every variable's dV/dx of ``base`` (the evaluation at ``x0``) against central
    differences of the polished critical speeds (``step`` of each variable's range),
    relative to their largest."""
    for i in range(problem.size):
        direction = np.eye(problem.size)[i]
        h = step * (problem.upper[i] - problem.lower[i])
        numeric = central(lambda t: problem.evaluate(x0 + t * direction).speeds, h)
        scale = np.abs(numeric).max()
        assert np.abs(base.speed_gradients[:, i] - numeric).max() <= relative * scale, \
            problem.names[i]


def test_flutter_speed_and_mass_gradients_match_central_differences():
    """Semi-analytic dV/dx (eigenvalue derivatives and the crossing) vs central differences
    of the polished critical speed, for every kind of variable; the mass is exactly
    quadratic, so its gradient is exact too."""
    problem = dsm_problem()
    x0 = problem.initial.copy()
    x0[4] = 0.05                           # a balance mass away from its zero bound
    problem = problem.with_basis(x0)
    base = problem.evaluate(x0)
    assert set(base.kinds) == {"flutter"}
    assert_speed_gradients(problem, x0, base)
    for i in range(problem.size):
        direction = np.eye(problem.size)[i]
        h = 1e-4 * (problem.upper[i] - problem.lower[i])
        assert base.mass_gradient[i] == pytest.approx(
            central(lambda t: problem.evaluate(x0 + t * direction).mass, h), rel=1e-6,
            abs=1e-9)


@pytest.mark.slow
def test_unsteady_sizing_speeds_and_gradients():
    """With unsteady aerodynamics the sizing's critical speed is the rational approximation's
    state-space crossing on the basis: on the design's own modes it is the flutter analysis'
    RFA speed (to 1e-8) and within 1 % of its p-k speed, and its semi-analytic gradient
    matches central differences to 1e-4, as the quasi-steady one does."""
    problem = dsm_problem(aerodynamics="unsteady")
    x0 = problem.initial.copy()
    x0[4] = 0.05
    problem = problem.with_basis(x0)
    base = problem.evaluate(x0)
    assert set(base.kinds) == {"flutter"} and base.unconverged == ()
    model = problem.build(x0).with_setting(np.radians(6.0))
    analysis = flutter_analysis(model, FlightCondition(1.0, 1.225, np.radians(4.0), 0.0, {}),
                                FlutterSettings(n_modes=8, aerodynamics="unsteady",
                                                speed_max=problem.settings.top_speed,
                                                n_speeds=30))
    # the round-off of the two routes to the same modes, as in the quasi-steady test above:
    # 5e-9 with this machine's default OpenBLAS kernel (AVX-512), 1e-10 with Zen's or Haswell's
    assert base.speeds[1] == pytest.approx(analysis.extra["rfa_flutter_speed_mps"], rel=1e-8)
    assert base.speeds[1] == pytest.approx(analysis.flutter_speed, rel=0.01)
    quasi = dsm_problem().with_basis(x0).evaluate(x0)
    assert np.all(np.abs(base.speeds / quasi.speeds - 1.0) > 1e-3)   # the forces differ
    assert_speed_gradients(problem, x0, base)


@pytest.mark.slow
def test_deformed_geometry_gradient_includes_the_change_of_the_static_deformation():
    """Matched-point speed on the deformed geometry: the gradient with the equilibrium's
    sensitivity agrees with central differences of the whole matched solve (which carries the
    static iteration's 1e-4 tolerance, hence the looser bound).  The stabilizer spar acts on the
    deformed geometry mostly through the deformation (a stiffer stabilizer deflects less under
    load): its gradient there is many times its initial-geometry one (measured: 62 against
    4.5 m/s per unit)."""
    problem = dsm_problem(variables=VARIABLES[1:3], points=((4.0, 6.0),), deformed=True)
    x0 = problem.initial
    base = problem.evaluate(x0)
    initial = dsm_problem(variables=VARIABLES[1:3], points=((4.0, 6.0),)).evaluate(x0)
    assert base.speeds[0] != pytest.approx(initial.speeds[0], rel=1e-3)
    for i in range(problem.size):
        direction = np.eye(problem.size)[i]
        numeric = central(lambda t: problem.evaluate(x0 + t * direction).speeds[0],
                          1e-3 * (problem.upper[i] - problem.lower[i]))
        assert base.speed_gradients[0, i] == pytest.approx(numeric, rel=0.03), problem.names[i]
    assert abs(base.speed_gradients[0, 1]) > 5.0 * abs(initial.speed_gradients[0, 1])


def test_divergence_speed_gradient_matches_central_differences():
    """A reduced model with only an aerodynamic stiffness: static divergence is critical."""
    stiffness = np.diag([2.0, 5.0, 9.0])
    mass = np.eye(3)
    # a symmetric aerodynamic stiffness with aerodynamic damping: no flutter, divergence only
    cq = np.diag([0.004, -0.001, 0.0005]) + 0.0005 * (np.ones((3, 3)) - np.eye(3))
    cqdot = -0.01 * np.eye(3)
    d_stiffness = np.diag([1.0, 0.3, 0.1])
    speeds = np.linspace(1.0, 60.0, 60)

    def point(t):
        reduced = reduced_structure(stiffness + t * d_stiffness, mass, 0.0)
        return reduced, critical_speed(reduced, cq, cqdot, 1.0, speeds)

    reduced, critical = point(0.0)
    assert critical.kind == "divergence"
    lowest = 1.0 / np.sqrt(np.linalg.eigvals(np.linalg.solve(stiffness, cq)).real.max())
    assert critical.speed == pytest.approx(lowest, rel=1e-12)
    analytic = speed_gradient(critical, reduced, cq, cqdot, 1.0,
                              [(d_stiffness, np.zeros((3, 3)))])[0]
    numeric = central(lambda h: point(h)[1].speed, 1e-5)
    assert analytic == pytest.approx(numeric, rel=1e-6)


def test_parameter_derivatives_of_linked_mirrored_units_add_both_halves():
    problem = dsm_problem()
    assembly = __import__("tdesign.structure.assembly", fromlist=["assemble"]).assemble(
        problem.build(problem.initial).structure)
    stab = problem.parameters[2]
    assert stab.units == ("stabilizer_right", "stabilizer_left")
    d_stiffness, _ = matrix_derivatives(stab, assembly)
    for unit in stab.units:
        dofs = assembly.unit_dofs(unit)
        assert np.abs(d_stiffness[np.ix_(dofs, dofs)]).max() > 0.0


@pytest.mark.slow
def test_the_four_drivers_reach_the_same_optimum_that_an_independent_analysis_confirms():
    problem = dsm_problem(targets=24.0, variables=VARIABLES[1:])
    baseline = problem.evaluate(problem.initial)
    assert baseline.violation > 0.0          # the baseline misses the target
    results = {driver: run_driver(problem, driver) for driver in
               ("slsqp", "trust-constr", "ipopt", "scp")}
    masses = {driver: r.evaluation.mass for driver, r in results.items()}
    assert all(r.feasible for r in results.values()), {d: r.message for d, r in
                                                       results.items()}
    best = min(masses.values())
    assert max(masses.values()) <= 1.01 * best, masses
    assert best < baseline.mass
    # independent re-evaluation: the flutter analysis of the optimum model, own modes
    optimum = results["slsqp"]
    for point, speed in zip(problem.points, optimum.evaluation.speeds):
        model = problem.build(optimum.values).with_setting(point.phi_st)
        check = flutter_analysis(model, FlightCondition(1.0, 1.225, point.alpha, 0.0, {}),
                                 FlutterSettings(n_modes=8, speed_max=60.0, n_speeds=60,
                                                 tolerance=1e-6))
        assert check.flutter_speed >= 24.0 * (1 - 1e-3)
        assert check.flutter_speed == pytest.approx(speed, rel=1e-4)


@pytest.mark.slow
def test_a_driver_started_at_an_optimum_stays_there_at_a_fraction_of_a_cold_start():
    """IPOPT started at a previous optimum (a pass after the first, a refresh) starts there
    with least-squares multipliers and a small barrier, and SCP with a small trust region:
    each re-finds its optimum in a fraction of the designs its cold start from the baseline
    took (a cold IPOPT start pushes the design into the interior first; measured on the
    main job's refresh: 75 designs warm 30).  The multipliers make the Lagrangian stationary
    at SLSQP's optimum."""
    from tdesign.design.drivers import _multipliers, _Scaled

    for driver in ("ipopt", "scp"):
        cold_problem = dsm_problem(targets=24.0, variables=VARIABLES[1:])
        cold = run_driver(cold_problem, driver)
        warm_problem = dsm_problem(targets=24.0, variables=VARIABLES[1:])
        warm = run_driver(warm_problem, driver, start=cold.values)
        assert cold.feasible and warm.feasible
        assert warm.evaluation.mass == pytest.approx(cold.evaluation.mass, rel=2e-3)
        assert warm_problem.evaluations <= 0.5 * cold_problem.evaluations, (
            driver, warm_problem.evaluations, cold_problem.evaluations)
    problem = dsm_problem(targets=24.0, variables=VARIABLES[1:])
    optimum = run_driver(problem, "slsqp")
    scaled = _Scaled(problem.with_basis(optimum.values), [], 0, None)
    u = scaled.scaled(optimum.values)
    low, high = np.zeros_like(u), np.ones_like(u)
    lam_x, lam_g = _multipliers(scaled, u, low, high)
    assert np.all(lam_g <= 0.0) and lam_g.min() < 0.0    # a binding constraint carries one
    residual = scaled.gradient(u) + scaled.jacobian(u).T @ lam_g + lam_x
    assert np.linalg.norm(residual) <= 1e-2 * np.linalg.norm(scaled.gradient(u))


def test_an_slsqp_pass_stops_once_its_feasible_designs_settle_and_only_on_buffered_ones():
    """An SLSQP pass ends once 4 designs in a row meet the buffered constraints with masses
    within 1e-5 of each other (a line search shrinking onto its iterate through round-off,
    which SLSQP would repeat after a reset); a design inside the 1e-3 buffer neither counts
    towards that nor becomes the design a stopped pass hands on."""
    from tdesign.design.drivers import BUFFER, SETTLE, _Scaled, _Stalled

    base = dsm_problem(targets=24.0, points=((4.0, 6.0),))
    speed = base.evaluate(base.initial).speeds[0]
    for margin, counted in ((5 * BUFFER, True), (0.5 * BUFFER, False)):
        problem = dsm_problem(targets=speed / (1.0 + margin), points=((4.0, 6.0),))
        scaled = _Scaled(problem, [], 0, None, stall=25)
        u = scaled.scaled(problem.initial)
        for k in range(SETTLE - 1):
            scaled.evaluation(u * (1.0 + 1e-9 * k))     # new designs, the same mass to 1e-8
        if counted:
            with pytest.raises(_Stalled, match="4 feasible designs in a row"):
                scaled.evaluation(u * (1.0 + 1e-9 * SETTLE))
            assert scaled.best is not None
        else:
            scaled.evaluation(u * (1.0 + 1e-9 * SETTLE))        # inside the buffer: goes on
            assert scaled.best is None


# ------------------------------------------------------------------ sizing studies

from tdesign.cli import main  # noqa: E402

STUDY_VARIABLES = [VARIABLES[1], VARIABLES[2], VARIABLES[3]]


def sizing_study(directory: Path, name="sizing_test", **analysis) -> Path:
    spec = {"kind": "sizing", "target_speed_mps": 22.0, "margin": 0.05,
            "alpha_deg": [0.0, 4.0], "phi_st_deg": [6.0], "drivers": ["slsqp"],
            "variables": STUDY_VARIABLES, "n_speeds": 30, **analysis}
    study = {"name": name, "model": str(MODEL), "analysis": spec,
             "settings": {"n_modes": 8}}
    path = directory / f"{name}.yaml"
    path.write_text(yaml.safe_dump(study, sort_keys=False))
    return path


@pytest.mark.slow
def test_sizing_study_writes_tables_report_and_an_optimum_model_that_reevaluates(tmp_path,
                                                                                 capsys):
    path = sizing_study(tmp_path, drivers=["slsqp", "scp"], deformed_drivers=["slsqp"])
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 0
    runs = __import__("pandas").read_csv(out / "sizing_runs.csv")
    assert list(runs.run) == ["slsqp_initial", "scp_initial", "slsqp_deformed"]
    assert runs.feasible.all() and (runs.mass_kg < runs.baseline_mass_kg).all()
    initial = runs.set_index("run").mass_kg
    assert abs(initial["scp_initial"] / initial["slsqp_initial"] - 1) < 0.01
    for name in ("sizing_designs", "sizing_constraints", "sizing_history",
                 "sizing_mass_breakdown"):
        assert (out / f"{name}.csv").stat().st_size > 50
    report = (out / "report.md").read_text()
    assert "deformed vs initial geometry" in report and "sizing_boundary.png" in report
    # per driver: whether it converged and why it stopped, agreeing with its feasibility
    for row in runs.itertuples():
        assert isinstance(row.driver_stopped, str) and row.driver_stopped
        assert (not row.driver_converged) or row.feasible
        verdict = "converged" if row.driver_converged else "NOT converged"
        assert f"{row.run} driver {verdict}: {row.driver_stopped}" in report
    for figure in ("sizing_boundary", "sizing_history", "sizing_mass"):
        assert_drawn_figure(out / "figures" / f"{figure}.png")
    # the optimum model file, re-evaluated independently with `tdesign flutter`
    optimum = yaml.safe_load((out / "optimum_model.yaml").read_text())
    assert optimum["structure"]["units"][0]["spar"]["height_m"] != 0.0069
    constraints = __import__("pandas").read_csv(out / "sizing_constraints.csv")
    deformed = constraints[constraints.run == "slsqp_deformed"]
    capsys.readouterr()
    for row in deformed.itertuples():
        code = main(["flutter", str(out / "optimum_model.yaml"), "--alpha-deg",
                     str(row.alpha_deg), "--phi-st-deg", str(row.phi_st_deg), "--modes", "8",
                     "--deformed", "--speed-max", "40", "--speeds", "40", "--json"])
        assert code == 0
        result = json.loads(capsys.readouterr().out)
        assert result["flutter_speed_mps"] >= 22.0 * 1.05 * (1 - 2e-3), row
        assert result["flutter_speed_mps"] == pytest.approx(row.optimum_speed_mps, rel=2e-3)
    # the deformed run starts from the initial-geometry optimum, and says where that design
    # falls short once the static deformation is included (checked with `tdesign flutter`)
    assert runs.set_index("run").started_from["slsqp_deformed"] == "slsqp_initial"
    records = {(r["inputs"]["parameters"]["driver"], r["inputs"]["parameters"]["geometry"]): r
               for r in map(json.loads, (p.read_text() for p in (out / "cases").glob("*.json")))}
    first = records[("slsqp", "deformed")]["outputs"]["history"][0]["values"]
    chosen = [v["optimum"] for v in records[("slsqp", "initial")]["outputs"]["variables"]]
    assert first == pytest.approx(chosen, rel=1e-12)
    row = deformed.iloc[0]
    assert main(["flutter", str(out / "optimum_models" / "slsqp_initial.yaml"), "--alpha-deg",
                 str(row.alpha_deg), "--phi-st-deg", str(row.phi_st_deg), "--modes", "8",
                 "--deformed", "--speed-max", "40", "--speeds", "40", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["flutter_speed_mps"] == pytest.approx(row.start_speed_mps, rel=2e-3)
    assert "slsqp_initial's optimum with the static deformation" in report


@pytest.mark.slow
def test_an_unreachable_target_is_reported_infeasible_with_the_binding_points(tmp_path):
    path = sizing_study(tmp_path, target_speed_mps=80.0, margin=0.0, speed_max_mps=130.0,
                        variables=[VARIABLES[2]], max_iterations=15, basis_updates=2)
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 0
    record = next(json.loads(p.read_text()) for p in (out / "cases").glob("*.json"))
    assert record["status"] == "infeasible"
    assert record["message"].startswith("infeasible: no design within the bounds reaches 80")
    assert "alpha +4 / phi_st +6 deg" in record["message"]
    assert record["outputs"]["binding_points"]


@pytest.mark.slow
def test_an_interrupted_sizing_run_replays_its_evaluations(tmp_path):
    import os
    import signal
    import subprocess
    import sys
    import time

    path = sizing_study(tmp_path)
    out = tmp_path / "killed"
    process = subprocess.Popen([sys.executable, "-m", "tdesign.cli", "run", str(path), "--out",
                                str(out)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 240
    log = None
    while time.time() < deadline:
        logs = list((out / "cases").glob("*.evaluations.jsonl")) if (out / "cases").exists() \
            else []
        if logs and len(logs[0].read_text().splitlines()) >= 6:
            log = logs[0]
            break
        time.sleep(0.05)
    os.kill(process.pid, signal.SIGKILL)
    process.wait()
    assert log is not None and not list((out / "cases").glob("*[0-9a-f].json"))
    kept = len(log.read_text().splitlines())
    assert main(["run", str(path), "--out", str(out)]) == 0
    resumed = next(json.loads(p.read_text()) for p in (out / "cases").glob("*[0-9a-f].json"))
    reference_out = tmp_path / "uninterrupted"
    assert main(["run", str(path), "--out", str(reference_out)]) == 0
    reference = next(json.loads(p.read_text())
                     for p in (reference_out / "cases").glob("*[0-9a-f].json"))
    outputs, expected = resumed["outputs"], reference["outputs"]
    # the resumed run counts every evaluation, the replayed ones among them
    assert outputs["evaluations"] == expected["evaluations"]
    assert outputs["replayed_evaluations"] >= kept - 1
    assert outputs["computed_evaluations"] <= expected["evaluations"] - kept + 1
    assert outputs["computed_evaluations"] + outputs["replayed_evaluations"] == \
        outputs["evaluations"]
    assert outputs["mass_kg"] == pytest.approx(expected["mass_kg"], rel=1e-9)
    assert outputs["designs_evaluated"] == expected["designs_evaluated"]


@pytest.mark.parametrize("change, field", [
    ({"variables": [{"path": "structure.units.fin.rigid_sections[0].inertia_kgm2[0]",
                     "min": 0.0, "max": 0.1}]}, "analysis.variables[0].path"),
    ({"variables": [{"section_scale": ["structure.units.fin.spar"], "min": 0.5, "max": 2.0}]},
     "analysis.variables[0].section_scale"),
    ({"variables": [{"section_scale": ["structure.units.fin.spar"], "law": "skin",
                     "min": 0.5, "max": 2.0}]}, "analysis.variables[0].law"),
    ({"variables": [{"section_scale": ["structure.units.fin.spar"], "min": 0.0,
                     "max": 2.0}]}, "analysis.variables[0]"),
    ({"variables": [{"path": "structure.units.fin.spar.height_m", "min": 0.01, "max": 0.02}]},
     "analysis.variables[0].initial"),
    ({"variables": [{"path": "structure.units.fin.spar.height_m", "paths": ["x"], "min": 0.001,
                     "max": 0.02}]}, "analysis.variables[0]"),
    ({"speed_max_mps": 20.0}, "analysis"),
    ({"drivers": ["newton"]}, "analysis.drivers[0]"),
    ({"failure_cases": [{"name": "lost", "changes": {
        "structure.hinges.tail.attachments[0].actuator_stiffness_nmprad": 0.0}}]},
     "analysis.failure_cases[0].changes"),
    ({"failure_cases": [{"name": "lost", "changes": {
        "structure.hinges.elevator.attachments[2].actuator_stiffness_nmprad": -1.0}}]},
     "analysis.failure_cases[0].changes"),
    ({"failure_cases": [{"name": "lost", "changes": {}}]}, "analysis.failure_cases[0].changes"),
])
def test_bad_sizing_input_is_one_line_naming_the_field(change, field, tmp_path, capsys):
    path = sizing_study(tmp_path, **change)
    assert main(["validate", str(path)]) == 2
    error = capsys.readouterr().err.strip().splitlines()
    assert len(error) == 1 and str(path) in error[0] and field in error[0], error


@pytest.mark.slow
def test_sizing_optimum_is_checked_on_refined_lattices(tmp_path):
    """``outputs.convergence_mesh`` on a sizing study: the optimum at its critical point
    through the flutter analysis on each lattice; on the study's own lattice it is the
    sizing's speed, and the margin on the refined ones is reported with a Richardson
    estimate."""
    import pandas as pd

    path = sizing_study(tmp_path, alpha_deg=[4.0])
    study = yaml.safe_load(path.read_text())
    study["outputs"] = {"convergence_mesh": {"refinements": [1, 2, 3]}}
    path.write_text(yaml.safe_dump(study))
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 0
    table = pd.read_csv(out / "sizing_mesh_convergence.csv")
    constraints = pd.read_csv(out / "sizing_constraints.csv")
    active = constraints[constraints.active]
    for point, rows in table[table.kind == "refinement"].groupby(["alpha_deg", "phi_st_deg"]):
        meshes = rows.set_index("refinement")
        assert list(meshes.index) == [1.0, 2.0, 3.0]
        own = meshes.loc[1.0]
        assert own.flutter_speed_mps == pytest.approx(own.sizing_speed_mps, rel=2e-3)
        assert own.flutter_speed_mps >= 22.0 * 1.05 * (1 - 2e-3)
        assert meshes.panels.is_monotonic_increasing
    # every active point of the optimum is checked, every point with less than 2 % of margin
    # (where the requirement could fail on the refined model) and the critical one
    margin = constraints.optimum_speed_mps / constraints.required_speed_mps
    near = constraints.active | (margin <= 1.02) | (margin == margin.min())
    assert len(table[table.kind == "richardson"]) == near.sum() >= max(len(active), 1)
    report = (out / "report.md").read_text()
    assert ("mesh convergence of the slsqp_initial optimum where its requirements bind or "
            "could") in report
    # a second run computes nothing
    assert main(["run", str(path), "--out", str(out)]) == 0


def test_a_design_set_through_its_parameters_is_the_model_its_model_file_gives():
    """The value path (typed parameters on the model) and the model file with the design's
    values written into it give the same structure, field for field -- including linked
    mirrored halves, segments of a spar, actuators and balance masses."""
    from tdesign.analyses.sizing_run import sizing_problem
    from tdesign.study.study_file import load_study

    study = load_study(ROOT / "studies" / "dsm_sizing_representative.yaml")
    data = json.loads(json.dumps(study.model_data))
    fin = next(u for u in data["structure"]["units"] if u["name"] == "fin")
    fin["spar"] = [{**fin["spar"], "elements": 4}, {**fin["spar"], "elements": 6}]
    spec = study.spec.analysis.model_dump(mode="json")
    spec["variables"] = [v for v in spec["variables"] if not v["path"].startswith(
        "structure.units.fin.spar")] + [
        {"name": "fin_root_height", "path": "structure.units.fin.spar[0].height_m",
         "min": 0.004, "max": 0.015, "paths": None, "initial": None},
        {"name": "fin_tip_width", "path": "structure.units.fin.spar[1].width_m",
         "min": 0.03, "max": 0.2, "paths": None, "initial": None}]
    problem, variables = sizing_problem(data, study.model_path, spec,
                                        study.spec.settings.model_dump(mode="json"), False)
    rng = np.random.default_rng(7)
    for _ in range(3):
        values = problem.lower + rng.random(problem.size) * (problem.upper - problem.lower)
        typed = problem.build(values).base_structure
        from_file = model_from_data(apply_overrides(data, design_overrides(
            data, variables, values)), study.model_path).aeroelastic().base_structure
        assert typed == from_file
        assert typed != problem.build(problem.initial).base_structure


def test_an_iteration_cut_short_is_reported_not_silent(monkeypatch):
    """Newton's polish of the crossing converges in 3-4 steps; allowed one, it stops short:
    the point says so (``converged`` false), the evaluation lists it, and the speed it gives
    differs from the converged one by more than the polish's own tolerance."""
    from tdesign.aeroelastic import stability

    problem = dsm_problem(points=((4.0, 6.0),))
    converged = problem.evaluate(problem.initial)
    assert converged.unconverged == ()
    monkeypatch.setattr(stability, "POLISH_STEPS", 1)
    cut = dsm_problem(points=((4.0, 6.0),)).evaluate(problem.initial)
    assert cut.unconverged == (0,)
    assert abs(cut.speeds[0] - converged.speeds[0]) > 1e-13 * converged.speeds[0]
    again = type(cut).from_dict(cut.to_dict())            # through the evaluation log
    assert again.unconverged == (0,)


CALIBRATED = ROOT / "studies" / "models" / "dsm_ttail_calibrated.yaml"
# physical variables of the calibrated reference T-tail's explicit sections: the fin's root
# box by its wall thickness, the stabilizer's box by its depth, a tip ballast on the
# stabilizer (both halves) and where it sits chordwise, and the elevator actuator
SECTION_VARIABLES = [
    {"name": "fin_root_wall", "section_scale": ["structure.units.fin.spar[0]",
                                                "structure.units.fin.spar[1]"],
     "law": "wall_thickness", "min": 0.5, "max": 2.0},
    {"name": "stabilizer_depth", "section_scale": ["structure.units.stabilizer.spar[*]"],
     "law": "depth", "min": 0.5, "max": 2.0},
    {"name": "stabilizer_tip_ballast",
     "path": "structure.units.stabilizer.rigid_sections[10].mass_kg", "min": 0.001,
     "max": 0.5},
    {"name": "stabilizer_tip_ballast_position",
     "path": "structure.units.stabilizer.rigid_sections[10].cg_offset_m[0]", "min": -0.1,
     "max": 0.1},
    {"name": "elevator_actuator",
     "path": "structure.hinges.elevator.attachments[2].actuator_stiffness_nmprad",
     "min": 0.1, "max": 10.0}]


def calibrated_problem(variables=SECTION_VARIABLES, points=((4.0, 6.0),)):
    from tdesign.analyses.sizing_run import sizing_problem

    data = YamlDocument(CALIBRATED).data
    spec = {"variables": variables, "alpha_deg": [a for a, _ in points],
            "phi_st_deg": sorted({p for _, p in points}), "target_speed_mps": 24.0,
            "margin": 0.0, "speed_max_mps": None, "n_speeds": 30, "linearization": "full"}
    settings = {"n_modes": 8, "damping": 0.0, "density_kgpm3": 1.225, "tolerance": 1e-4}
    return sizing_problem(data, str(CALIBRATED), spec, settings, False)


def test_explicit_sections_are_sized_through_scaling_laws_with_exact_gradients():
    """A wall-thickness and a depth factor on explicit sections, a ballast's mass and its
    chordwise position, on the calibrated reference T-tail: the typed design is the model
    file with the design written into it (each section's six properties scaled by the law),
    and the critical speed's and the mass's gradients match central differences."""
    problem, variables = calibrated_problem()
    data = YamlDocument(CALIBRATED).data
    tip = data["structure"]["units"][2]["rigid_sections"][10]
    assert list(problem.initial) == [1.0, 1.0, pytest.approx(tip["mass_kg"]), pytest.approx(
        tip["cg_offset_m"][0]), pytest.approx(
        data["structure"]["hinges"][1]["attachments"][2]["actuator_stiffness_nmprad"])]
    x0 = np.array([1.2, 0.9, 0.05, -0.03, problem.initial[4]])
    typed = problem.build(x0).base_structure
    overrides = design_overrides(data, variables, x0)
    assert overrides["structure.units.stabilizer.spar[2].EI_flap_Nm2"] == pytest.approx(
        0.81 * data["structure"]["units"][2]["spar"][2]["EI_flap_Nm2"], rel=1e-12)
    assert overrides["structure.units.fin.spar[1].mass_per_length_kgpm"] == pytest.approx(
        1.2 * data["structure"]["units"][0]["spar"][1]["mass_per_length_kgpm"], rel=1e-12)
    assert typed == model_from_data(apply_overrides(data, overrides),
                                    str(CALIBRATED)).structure
    problem = problem.with_basis(x0)
    base = problem.evaluate(x0)
    assert set(base.kinds) == {"flutter"}
    # a step of 1e-3 of the range: the depth factor moves the speed by only 0.16 m/s per
    # unit, and at 1e-4 the differences carry the polished speed's own 1e-9 (measured: the
    # difference quotient drifts by 3e-4 from 1e-3 to 1e-4 to 1e-5, the gradient agrees with
    # the 1e-3 one to 2e-5)
    assert_speed_gradients(problem, x0, base, step=1e-3)
    for i in range(problem.size):
        h = 1e-4 * (problem.upper[i] - problem.lower[i])
        direction = np.eye(problem.size)[i]
        assert base.mass_gradient[i] == pytest.approx(
            central(lambda t: problem.evaluate(x0 + t * direction).mass, h), rel=1e-6)


ELEVATOR_ACTUATOR = "structure.hinges.elevator.attachments[2].actuator_stiffness_nmprad"


@pytest.mark.slow
def test_a_failure_case_is_part_of_the_envelope_and_costs_mass(tmp_path):
    """A failure case (the elevator actuator down to a residual 2 N m/rad, flutter-free to
    V_target where the nominal configuration needs 1.05 V_target) is sized over the whole
    envelope with its own requirement: the optimum meets both, the case's points bind, it
    costs mass against the sizing without it, and the flutter analysis of the optimum model
    with the case's changes confirms each of its active points on the study's lattice."""
    import pandas as pd

    failure = {"name": "elevator actuator residual", "changes": {ELEVATOR_ACTUATOR: 2.0}}
    # case_costs: the same study sizes once more without the case
    path = sizing_study(tmp_path, name="with", failure_cases=[failure], case_costs=True)
    study = yaml.safe_load(path.read_text())
    study["outputs"] = {"convergence_mesh": {"refinements": [1, 2]}}
    path.write_text(yaml.safe_dump(study))
    assert main(["run", str(path), "--out", str(tmp_path / "with")]) == 0
    table = pd.read_csv(tmp_path / "with" / "sizing_runs.csv").set_index("run")
    assert list(table.index) == ["slsqp_initial",
                                 "slsqp_initial_without_elevator actuator residual"]
    runs = {"with": table.iloc[0], "without": table.iloc[1]}
    # the run without the case is the same problem relaxed: it starts from the run with it
    assert runs["without"].started_from == "slsqp_initial"
    constraints = pd.read_csv(tmp_path / "with" / "sizing_constraints.csv")
    constraints = constraints[constraints.run == "slsqp_initial"]
    assert list(constraints.case) == ["nominal"] * 2 + ["elevator actuator residual"] * 2
    assert list(constraints.required_speed_mps) == pytest.approx([23.1, 23.1, 22.0, 22.0])
    assert (constraints.optimum_speed_mps >= constraints.required_speed_mps * (1 - 1e-4)).all()
    active = constraints[constraints.active]
    assert set(active.case) == {"elevator actuator residual"}
    assert runs["with"].feasible and runs["with"].mass_kg > 1.01 * runs["without"].mass_kg
    # the requirements table: per requirement baseline and optimum, which binds, the cost
    requirements = pd.read_csv(tmp_path / "with" / "sizing_requirements.csv")
    mine = requirements[requirements.run == "slsqp_initial"].set_index("requirement")
    failed = mine.loc["failure case elevator actuator residual"]
    assert bool(failed.binds) and not bool(mine.loc["critical speed", "binds"])
    assert failed.mass_cost_kg == pytest.approx(runs["with"].mass_kg - runs["without"].mass_kg,
                                                rel=1e-9)
    assert failed.optimum == pytest.approx(constraints[constraints.case == failed.case]
                                           .optimum_speed_mps.min())
    # the independent check: each active point's model is the optimum with the case's change;
    # the nominal requirement, which does not bind, is checked at its critical point
    checks = pd.read_csv(tmp_path / "with" / "sizing_mesh_convergence.csv")
    checks = checks[(checks.kind == "refinement") & (checks.refinement == 1.0)
                    & (checks.run == "slsqp_initial")]
    assert set(checks.case) == {"elevator actuator residual", "nominal"}
    failed = checks[checks.case == "elevator actuator residual"]
    assert len(failed) == len(active)
    nominal = constraints[constraints.case == "nominal"]
    critical = nominal.loc[nominal.optimum_speed_mps.idxmin()]
    assert checks[checks.case == "nominal"].alpha_deg.tolist() == [critical.alpha_deg]
    for row in checks.itertuples():
        required = 22.0 if row.case == "elevator actuator residual" else 23.1
        assert row.required_speed_mps == pytest.approx(required)
        assert row.flutter_speed_mps == pytest.approx(row.sizing_speed_mps, rel=2e-3)
        assert row.meets or row.flutter_speed_mps >= required * (1 - 2e-3)
    # the report names the case and its requirement at each checked point
    report = (tmp_path / "with" / "report.md").read_text()
    assert "elevator actuator residual (required 22 m/s), alpha" in report


def test_a_failure_case_holds_the_variable_it_sets():
    """A variable the failure case sets is held there (its speed derivative in the case is
    zero, as the finite difference of the whole evaluation is); a case that sets part of a
    linked variable is refused."""
    from tdesign.design.parameters import ActuatorStiffness
    from tdesign.design.problem import DesignCase

    variables = [VARIABLES[1], {"name": "elevator_actuator", "path": ELEVATOR_ACTUATOR,
                                "min": 5.0, "max": 100.0}]
    problem = dsm_problem(variables=variables, points=((4.0, 6.0),))
    held = problem.parameters[1]
    case = DesignCase("elevator actuator residual", ((held, 2.0),), 22.0)
    points = problem.points + (EnvelopePoint(problem.points[0].alpha,
                                             problem.points[0].phi_st, 1),)
    failed = SizingProblem(problem.build, problem.parameters, problem.lower, problem.upper,
                           problem.initial, points, problem.settings, problem.names,
                           cases=(case,))
    base = failed.evaluate(failed.initial)
    assert base.requirements == pytest.approx([problem.settings.required_speed, 22.0])
    assert base.speed_gradients[1, 1] == 0.0 and base.speed_gradients[0, 1] != 0.0
    step = np.array([0.0, 1.0])
    assert failed.evaluate(failed.initial + step).speeds[1] == base.speeds[1]
    assert base.speeds[1] < base.speeds[0]          # the residual stiffness flutters earlier
    one_half = ActuatorStiffness(held.controls[:1], held.node)      # elevator_right's alone
    with pytest.raises(InputError, match="part of a linked design variable"):
        DesignCase("x", ((one_half, 2.0),), 22.0).holds(held)
