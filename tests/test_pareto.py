"""Pareto fronts by epsilon constraints (issue 9): the front's logic, a study end to end on
the reference T-tail, independent re-evaluation, Dask and bad input (an interrupted run and
the front against V_D: ``test_pareto_runs.py``)."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from figures import assert_drawn_figure
from tdesign.aero.flight import FlightCondition
from tdesign.aeroelastic.analysis import FlutterSettings, flutter_analysis
from tdesign.cli import main
from tdesign.io.model_file import load_model
from tdesign.design.pareto import (FrontPoint, chain_points, dominated, knee, point_spec,
                                  repair_points)

ROOT = Path(__file__).parents[1]
MODEL = ROOT / "studies" / "models" / "dsm_ttail.yaml"
RUDDER = "structure.hinges.rudder.attachments[1].actuator_stiffness_nmprad"
VARIABLES = [
    {"name": "fin_height", "path": "structure.units.fin.spar.height_m", "min": 0.004,
     "max": 0.015},
    {"name": "stab_height", "path": "structure.units.stabilizer.spar.height_m", "min": 0.005,
     "max": 0.02},
    {"name": "rudder_actuator", "path": RUDDER, "min": 5.0, "max": 500.0},
]
SPEEDS = [19.0, 21.0, 23.0, 25.0]
BOUNDS = [8.0, 100.0]


def pareto_study(directory: Path, name="pareto_test", **changes) -> Path:
    spec = {"kind": "pareto", "variables": VARIABLES, "alpha_deg": [0.0, 4.0],
            "phi_st_deg": [6.0], "n_speeds": 30, "required_speeds_mps": SPEEDS,
            "actuator_sweep": {"variables": ["rudder_actuator"], "max_nmprad": BOUNDS},
            "target_speed_mps": 22.0, "margin": 0.05, **changes}
    study = {"name": name, "model": str(MODEL), "analysis": spec, "settings": {"n_modes": 8},
             "executor": {"workers": 2}}
    path = directory / f"{name}.yaml"
    path.write_text(yaml.safe_dump(study, sort_keys=False))
    return path


# ------------------------------------------------------------------ the front's logic

def test_dominated_points_and_the_knee_of_a_known_front():
    # mass = 1 / (2 - cost) on a grid: convex, increasing; a copy of point 1 made heavier is
    # dominated by point 1, a point with point 2's mass at a lower cost is dominated by it
    costs = np.array([0.0, 0.5, 1.0, 1.5, 0.5, 0.9])
    masses = 1.0 / (2.0 - costs)
    masses[4] *= 1.01
    masses[5] = masses[2]
    feasible = np.array([True, True, True, True, True, True])
    assert dominated(masses, costs, feasible).tolist() == [False, False, False, False, True,
                                                           True]
    feasible[1] = False          # an infeasible point neither dominates nor is dominated
    assert dominated(masses, costs, feasible).tolist() == [False, False, False, False, False,
                                                           True]
    # the knee of a quarter circle traced corner-first is its 45-degree point
    angles = np.linspace(0.0, np.pi / 2, 9)
    assert knee(1.0 - np.cos(angles), np.sin(angles)) == 4
    assert knee(np.array([1.0, 2.0]), np.array([0.0, 1.0])) is None
    assert knee(np.array([0.0, 1.0, 2.0]), np.array([0.0, 1.0, 2.0])) is None   # a line


def test_chains_start_at_both_ends_and_repairs_take_lighter_or_untried_designs():
    spec = {"required_speeds_mps": [20.0, 26.0, 22.0, 24.0, 21.0], "chains": 2,
            "actuator_sweep": {"variables": ["k"], "max_nmprad": [50.0, 10.0, 20.0]},
            "variables": [{"name": "k", "max": 500.0, "min": 1.0, "initial": 300.0}],
            "margin": 0.0, "target_speed_mps": 20.0}
    points = chain_points(spec)
    speeds = [p for p in points if p.sweep == "required_speed"]
    # hardest first, 26, 24, 22 | and from the easy end up, 20, 21; each chain led by a run
    # from the baseline
    assert [p.epsilon for p in speeds] == [26.0, 24.0, 22.0, 20.0, 21.0]
    assert [p.warm_start for p in speeds] == [None, (1, 0), (3, 0), None, (0, 0)]
    bounds = [p for p in points if p.sweep == "actuator_bound"]
    assert [p.epsilon for p in bounds] == [10.0, 20.0, 50.0]
    assert [p.warm_start for p in bounds] == [None, (1, 0), None]
    assert point_spec(spec, bounds[0])["variables"][0] == {"name": "k", "max": 10.0,
                                                           "min": 1.0, "initial": 10.0}
    assert point_spec(spec, speeds[0])["target_speed_mps"] == 26.0

    def run(mass, speed, feasible=True, k=5.0, round_=0, warm_start=None):
        return {"outputs": {"mass_kg": mass, "min_speed_mps": speed, "feasible": feasible,
                            "variables": [{"name": "k", "optimum": k}]},
                "inputs": {"parameters": {"round": round_, "warm_start": warm_start}}}

    # round 0 as planned above: 26 -> 24 -> 22 from the baseline down, 20 -> 21 up
    runs = {("required_speed", 1): [run(10.0, 26.1)],
            ("required_speed", 3): [run(10.5, 24.0, warm_start=[1, 0])],
            ("required_speed", 2): [run(9.0, 22.0, warm_start=[3, 0])],
            ("required_speed", 0): [run(8.0, 20.5, feasible=False)],
            ("required_speed", 4): [run(9.5, 21.0, warm_start=[0, 0])]}
    repairs = {p.point: p.warm_start for p in repair_points(spec, runs, 1)}
    assert repairs == {
        0: (2, 0),   # infeasible: the lightest design that meets 20 m/s (22's)
        4: (2, 0),   # 22's design meets 21 m/s and is lighter
        3: (2, 0),   # 26's lighter design was its start already: a neighbour's instead
        2: (4, 0),   # nothing lighter meets 22 m/s; the neighbour not tried yet (21's)
        1: (3, 0)}   # the hardest point: its only neighbour
    runs = {("actuator_bound", 0): [run(9.0, 20.0, k=30.0)],
            ("actuator_bound", 1): [run(9.5, 20.0, k=10.0)],
            ("actuator_bound", 2): [run(8.5, 20.0, k=19.0, warm_start=[1, 0]),
                                    run(8.0, 20.0, k=18.0, round_=1, warm_start=[0, 0])]}
    repairs = repair_points(spec, runs, 2)
    # the 20 N m/rad design (k = 18) also fits under 50 and is lighter: it repairs that
    # point; 10's only neighbour is 20's best (round 1), not tried yet; 20 has tried both
    assert [(p.sweep, p.point, p.warm_start) for p in repairs] == [
        ("actuator_bound", 0, (2, 1)), ("actuator_bound", 1, (2, 1))]
    assert all(isinstance(p, FrontPoint) and p.round == 2 for p in repairs)


# ------------------------------------------------------------------ a study end to end

@pytest.fixture(scope="module")
def front_run(tmp_path_factory):
    directory = tmp_path_factory.mktemp("pareto")
    path = pareto_study(directory)
    out = directory / "out"
    assert main(["run", str(path), "--out", str(out)]) == 0
    return path, out


@pytest.mark.slow
def test_the_front_is_feasible_non_dominated_and_monotone(front_run):
    path, out = front_run
    front = pd.read_csv(out / "pareto.csv")
    for column in ("required_flutter_speed_mps", "mass_kg", "feasible", "status",
                   "model_yaml", "on_front", "dominated", "knee", "binding_points"):
        assert column in front
    speeds = front[front.sweep == "required_speed"].sort_values("epsilon")
    bounds = front[front.sweep == "actuator_bound"].sort_values("epsilon")
    assert len(speeds) == len(SPEEDS) and len(bounds) == len(BOUNDS)
    assert speeds.feasible.all() and bounds.feasible.all()
    baseline = speeds.baseline_mass_kg.iloc[0]
    # more required flutter speed never costs less mass; a looser actuator bound never more
    assert (np.diff(speeds.mass_kg) >= -1e-4 * baseline).all(), speeds.mass_kg.tolist()
    assert (np.diff(bounds.mass_kg) <= 1e-4 * baseline).all(), bounds.mass_kg.tolist()
    assert speeds.mass_kg.iloc[-1] > speeds.mass_kg.iloc[0] * 1.01     # the trade is real
    # no reported front point is dominated by another point of its sweep
    on = speeds[speeds.on_front]
    for row in on.itertuples():
        assert not ((on.mass_kg < row.mass_kg * (1 - 1e-4)) & (on.epsilon >= row.epsilon)
                    ).any()
    assert speeds.knee.sum() == 1
    # every front point, re-evaluated independently from its model file (own modes, the
    # full-order flutter solver), meets its requirement at every envelope point
    constraints = pd.read_csv(out / "pareto_constraints.csv")
    for row in front[front.on_front].itertuples():
        model = load_model(out / row.model_yaml).aeroelastic()
        points = constraints[(constraints.sweep == row.sweep) & (constraints.point == row.point)]
        assert sorted(points.envelope_point) == [0, 1]
        for point in points.itertuples():
            check = flutter_analysis(model.with_setting(np.radians(point.phi_st_deg)),
                                     FlightCondition(1.0, 1.225, np.radians(point.alpha_deg),
                                                     0.0, {}),
                                     FlutterSettings(n_modes=8, speed_max=60.0, n_speeds=60,
                                                     tolerance=1e-6))
            assert check.flutter_speed >= row.required_flutter_speed_mps * (1 - 1e-3), (
                row.sweep, row.epsilon, point.alpha_deg, check.flutter_speed)
            # and the table reports what the independent analysis finds
            assert check.flutter_speed == pytest.approx(point.optimum_speed_mps, rel=1e-3)
        assert row.mass_kg < row.baseline_mass_kg


@pytest.mark.slow
def test_the_report_shows_the_front_boundaries_trends_and_a_design_note_table(front_run):
    _, out = front_run
    report = (out / "report.md").read_text()
    for figure in ("pareto_front", "pareto_boundary_required_speed",
                   "pareto_boundary_actuator_bound", "pareto_trends"):
        assert_drawn_figure(out / "figures" / f"{figure}.png")
        assert f"figures/{figure}.png" in report
    assert "## Front points (for the design note)" in report
    assert "required speed front: " in report and "knee at" in report
    assert "<h2>Front designs</h2>" in (out / "report.html").read_text()


@pytest.mark.slow
def test_a_dask_cluster_computes_the_same_front(front_run, tmp_path):
    from distributed import LocalCluster

    path, out = front_run
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster:
        remote = tmp_path / "dask"
        assert main(["run", str(path), "--out", str(remote), "--scheduler",
                     cluster.scheduler_address]) == 0
    local, dask = pd.read_csv(out / "pareto.csv"), pd.read_csv(remote / "pareto.csv")
    np.testing.assert_allclose(dask.mass_kg, local.mass_kg, rtol=1e-9)
    assert dask.on_front.tolist() == local.on_front.tolist()


@pytest.mark.parametrize("change, field", [
    ({"actuator_sweep": {"variables": ["nothing"], "max_nmprad": [10.0, 20.0]}},
     "analysis"),
    ({"actuator_sweep": {"variables": ["fin_height"], "max_nmprad": [10.0, 20.0]}},
     "analysis.actuator_sweep.variables[0]"),
    ({"actuator_sweep": {"variables": ["rudder_actuator"], "max_nmprad": [4.0, 20.0]}},
     "analysis.actuator_sweep.max_nmprad[0]"),
    ({"required_speeds_mps": None, "actuator_sweep": None}, "analysis"),
    ({"required_speeds_mps": [20.0, 40.0], "speed_max_mps": 30.0}, "analysis"),
    ({"required_speeds_mps": [20.0, -1.0]}, "analysis.required_speeds_mps[1]"),
    ({"chains": 0}, "analysis.chains"),
])
def test_bad_pareto_input_is_one_line_naming_the_field(change, field, tmp_path, capsys):
    path = pareto_study(tmp_path, **change)
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 2
    error = capsys.readouterr().err.strip()
    assert "\n" not in error and "Traceback" not in error
    assert str(path) in error and f": {field}: " in error, error


@pytest.mark.slow
def test_every_front_point_is_checked_on_a_refined_lattice_and_basis(front_run, tmp_path):
    """``outputs.convergence_mesh`` and ``convergence_modes`` on a Pareto study: the run that
    stands for each front point, at each of its active points, on its own lattice (where it
    is the sizing's speed), a refined one and a larger basis; nothing of the front is
    recomputed."""
    path, out = front_run
    study = yaml.safe_load(path.read_text())
    study["outputs"] = {"convergence_mesh": {"refinements": [1, 2]}, "convergence_modes": 12}
    checked = tmp_path / "checked.yaml"
    checked.write_text(yaml.safe_dump(study))
    shutil.copytree(out, tmp_path / "out")
    assert main(["run", str(checked), "--out", str(tmp_path / "out")]) == 0
    table = pd.read_csv(tmp_path / "out" / "sizing_mesh_convergence.csv")
    front = pd.read_csv(out / "pareto.csv")
    assert set(table.run) == {f"{sweep}_{k}" for sweep, points in front.groupby("sweep")
                              for k in range(len(points))}
    own = table[(table.kind == "refinement") & (table.refinement == 1.0)]
    np.testing.assert_allclose(own.flutter_speed_mps, own.sizing_speed_mps, rtol=2e-3)
    assert set(table.kind) == {"refinement", "modes", "richardson"}
    assert (table[table.kind == "modes"].n_modes == 12).all()
    report = (tmp_path / "out" / "report.md").read_text()
    assert "optimum where its requirements bind or could" in report
