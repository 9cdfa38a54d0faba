"""Pareto studies that need a front of their own (issues 9 and 21): an interrupted run
resumed, and the front against V_D with a failure case, every point verified.  Apart from
``test_pareto.py``, whose tests share one front, so that the two run beside it."""

from __future__ import annotations

import json

import pandas as pd
import pytest
import yaml

from tdesign.cli import main
from test_pareto import RUDDER, pareto_study


@pytest.mark.slow
def test_an_interrupted_pareto_run_completes_without_recomputing_finished_points(tmp_path):
    import os
    import signal
    import subprocess
    import sys
    import time

    path = pareto_study(tmp_path, required_speeds_mps=[20.0, 23.0, 26.0], actuator_sweep=None,
                        chains=1)
    out = tmp_path / "killed"
    process = subprocess.Popen([sys.executable, "-m", "tdesign.cli", "run", str(path), "--out",
                                str(out)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 300
    finished = []
    while time.time() < deadline and not finished:
        if (out / "cases").exists():
            finished = list((out / "cases").glob("*[0-9a-f].json"))
        time.sleep(0.05)
    os.kill(process.pid, signal.SIGKILL)
    process.wait()
    assert finished, "no front point finished before the deadline"
    kept = {p: p.stat().st_mtime_ns for p in (out / "cases").glob("*[0-9a-f].json")}
    assert main(["run", str(path), "--out", str(out)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["reused"] == len(kept) and summary["computed"] >= 1
    assert all(p.stat().st_mtime_ns == mtime for p, mtime in kept.items())
    front = pd.read_csv(out / "pareto.csv")
    assert len(front) == 3 and front.feasible.all()


@pytest.mark.slow
def test_a_front_against_v_d_carries_the_failure_case_and_every_point_is_verified(tmp_path):
    """The mass-vs-V_D front with the rudder actuator failed to a residual 2 N m/rad: at each
    point the nominal requirement is 1.15 V_D and the case's V_D, the failure case is part of
    every point's envelope, harder points cost more, and each point's optimum is re-analysed
    on a refined lattice and a larger basis and meets its requirements there (sized again
    where it did not)."""
    failure = {"name": "rudder actuator residual", "changes": {RUDDER: 2.0}}
    path = pareto_study(tmp_path, required_speeds_mps=None, actuator_sweep=None,
                        target_speed_mps=None, margin=0.0, dive_speeds_mps=[17.0, 19.0],
                        failure_cases=[failure])
    study = yaml.safe_load(path.read_text())
    study["outputs"] = {"convergence_mesh": {"refinements": [1, 2]}, "convergence_modes": 12}
    path.write_text(yaml.safe_dump(study))
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 0
    front = pd.read_csv(out / "pareto.csv")
    assert list(front.sweep) == ["dive_speed"] * 2 and front.feasible.all()
    assert front.required_flutter_speed_mps.tolist() == pytest.approx([1.15 * 17, 1.15 * 19])
    assert front.mass_kg.iloc[1] > front.mass_kg.iloc[0]
    constraints = pd.read_csv(out / "pareto_constraints.csv")
    for epsilon, rows in constraints.groupby("epsilon"):
        required = rows.set_index("case").required_speed_mps
        assert required["nominal"].tolist() == pytest.approx([1.15 * epsilon] * 2)
        assert required["rudder actuator residual"].tolist() == pytest.approx([epsilon] * 2)
        assert (rows.optimum_speed_mps >= rows.required_speed_mps * (1 - 1e-4)).all()
    checks = pd.read_csv(out / "sizing_mesh_convergence.csv")
    meshes = checks[checks.kind != "richardson"]
    assert set(meshes.run) == {"dive_speed_0", "dive_speed_1"}
    # every requirement verified: the failure case too, at its critical point at least
    for _, rows in meshes.groupby("run"):
        assert set(rows.case) == {"nominal", "rudder actuator residual"}
    assert (meshes.meets != False).all()                  # noqa: E712 (bools and None)
