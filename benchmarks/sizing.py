"""Wall time and flutter evaluations of ``studies/dsm_sizing.yaml`` per driver and geometry.

Run: ``python benchmarks/sizing.py [--deformed] [--drivers slsqp,scp]``.  Each driver sizes
the reference T-tail of the study (its variables, envelope and target) in this process, one
after the other, without the results store; it prints per run the wall time, the designs
evaluated (each one: the critical speed at every envelope point with its gradient), the
static solves, the mass reached and the time per evaluation as a ratio to one evaluation of
the baseline.  Goals: initial-geometry sizing under 5 minutes, deformed-geometry sizing under
30 minutes on this 2-core machine.  A deformed-geometry run starts, as in the study, from the
same driver's initial-geometry optimum (its time excludes that initial run's).

``--main-job`` instead runs the main job itself, ``tdesign run studies/dsm_sizing.yaml`` (its
two workers, the optimum checks on the refined lattices and 32 modes, the refreshes of an
optimum they do not confirm, the report) into a scratch folder (``--keep DIR``: into DIR),
twice: with its initial-geometry drivers alone (``deformed_drivers`` emptied; goal under 5
minutes on 2 cores) and whole (goal under 15 minutes); it prints each wall time and each
sizing run's evaluations, mass, whether its optimum was verified and its requirements
(required, baseline, optimum, binds).
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from tdesign.design.drivers import DriverSettings, run_driver
from tdesign.design.problem import SizingProblem
from tdesign.analyses.sizing_run import sizing_problem
from tdesign.study.study_file import load_study

STUDY = Path(__file__).parents[1] / "studies" / "dsm_sizing.yaml"


def problem_of(study, deformed: bool) -> SizingProblem:
    return sizing_problem(study.model_data, study.model_path,
                          study.spec.analysis.model_dump(mode="json"),
                          study.spec.settings.model_dump(mode="json"), deformed)[0]


def main_job(keep: str | None = None) -> None:
    import pandas as pd
    import yaml

    for label, goal, initial_only in (("initial-geometry drivers", 5.0, True),
                                      ("whole main job", 15.0, False)):
        with tempfile.TemporaryDirectory() as scratch:
            folder = scratch if keep is None else str(Path(keep) / (
                "initial" if initial_only else "whole"))
            Path(folder).mkdir(parents=True, exist_ok=True)
            study = yaml.safe_load(STUDY.read_text())
            study["model"] = str(STUDY.parent / study["model"])
            if initial_only:
                study["analysis"]["deformed_drivers"] = []
            path = Path(folder) / STUDY.name
            path.write_text(yaml.safe_dump(study, sort_keys=False))
            start = time.perf_counter()
            subprocess.run([sys.executable, "-m", "tdesign.cli", "run", str(path), "--out",
                            str(Path(folder) / "out")], check=True, stdout=subprocess.DEVNULL)
            wall = time.perf_counter() - start
            table = pd.read_csv(Path(folder) / "out" / "sizing_runs.csv")
            requirements = pd.read_csv(Path(folder) / "out" / "sizing_requirements.csv")
        print(f"{STUDY.name}, {label}: {wall:.1f} s = {wall / 60:.2f} min (goal under "
              f"{goal:g} min)")
        # (a refreshed run's evaluations are its last refresh's)
        for row in table.itertuples():
            refresh = 0 if pd.isna(row.refresh) else int(row.refresh)
            print(f"  {row.run:<56} {row.evaluations:4d} evaluations, {row.mass_kg:.4f} kg, "
                  f"{row.status}, verified {row.verified}, refreshes {refresh}")
            for need in requirements[requirements.run == row.run].itertuples():
                print(f"    {need.requirement}: required {need.required:.4g}, baseline "
                      f"{need.baseline:.4g}, optimum {need.optimum:.4g}"
                      + (" (binds)" if need.binds else ""))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--deformed", action="store_true", help="deformed geometry too")
    parser.add_argument("--drivers", default="slsqp,trust-constr,ipopt,scp")
    parser.add_argument("--main-job", action="store_true",
                        help="time `tdesign run studies/dsm_sizing.yaml` itself")
    parser.add_argument("--keep", help="with --main-job: keep both runs' outputs under DIR")
    args = parser.parse_args()
    if args.main_job:
        main_job(args.keep)
        return
    study = load_study(STUDY)
    analysis = study.spec.analysis
    geometries = [False, True] if args.deformed else [False]
    print(f"{STUDY.name}: {len(analysis.variables)} variables, "
          f"{len(analysis.alpha_deg) * len(analysis.phi_st_deg)} envelope points")
    optima = {}
    for deformed in geometries:
        baseline_problem = problem_of(study, deformed)
        start = time.perf_counter()
        baseline = baseline_problem.evaluate(baseline_problem.initial)
        first = time.perf_counter() - start          # includes the basis and aerodynamics
        start = time.perf_counter()
        baseline_problem.evaluate(baseline_problem.initial * (1 + 1e-6))
        one = time.perf_counter() - start
        geometry = "deformed" if deformed else "initial"
        print(f"\n{geometry} geometry: baseline {baseline.mass:.4f} kg, lowest critical speed "
              f"{baseline.speeds.min():.3f} m/s (required {baseline.required_speed:.3f}); "
              f"first evaluation {first:.2f} s (basis, aerodynamics), then {one:.2f} s each")
        for driver in args.drivers.split(","):
            problem = problem_of(study, deformed)
            # as in the study: a deformed run starts from the initial-geometry optimum
            warm = optima.get(driver) if deformed else None
            start = time.perf_counter()
            result = run_driver(problem, driver, DriverSettings(
                max_iterations=analysis.max_iterations, basis_updates=analysis.basis_updates),
                start=warm)
            wall = time.perf_counter() - start
            if not deformed:
                optima[driver] = result.values
            solves = sum(e.static_solves for e in problem.cache.values())
            print(f"  {driver:>12}: {wall:7.1f} s, {problem.evaluations:4d} evaluations "
                  f"({wall / max(problem.evaluations, 1) / one:.2f} x one evaluation each), "
                  f"{solves} static solves, {result.basis_updates + 1} bases, mass "
                  f"{result.evaluation.mass:.4f} kg, feasible {result.feasible}"
                  + (", from the initial-geometry optimum" if warm is not None else ""))


if __name__ == "__main__":
    main()
