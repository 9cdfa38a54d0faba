"""Tables and model files of a sizing study.

``sizing_runs`` (one row per driver and geometry), ``sizing_designs`` (variables: bounds,
baseline, each run's optimum), ``sizing_constraints`` (per run and envelope point: baseline and
optimum critical speed, margin, activity), ``sizing_history`` (every evaluated design) and
``sizing_mass_breakdown``; the optimum of every run as a model file in ``optimum_models/``
and the primary one -- the first feasible deformed-geometry run, else the first feasible run
-- as ``optimum_model.yaml``.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import yaml

from .. import __version__
from ..io.overrides import apply_overrides
from ..io.study_schema import LoadedStudy
from ..io.tables import read_table, write_table
from .base import ReportPage


def run_name(outputs: dict) -> str:
    omitted = outputs.get("without_case")
    return f"{outputs['driver']}_{outputs['geometry']}" + (
        f"_without_{omitted}" if omitted else "")


def requirement_rows(name: str, outputs: dict) -> list[dict]:
    """Per requirement of a run (the nominal speed, the damping margin, each failure case):
    what is required, the baseline's and the optimum's worst value over the envelope, the
    margin and whether it binds."""
    rows = []
    points = pd.DataFrame(outputs["points"])
    if "case" not in points:
        points["case"] = "nominal"
    kinds = dict(zip(points.case, points.get("case_kind", points.case)))
    labels = {"nominal": "critical speed", "tolerance": "tolerance end"}
    for case, group in points.groupby("case", sort=False):
        label = "critical speed" if case == "nominal" else \
            f"{labels.get(kinds[case], 'failure case')} {case}"
        rows.append({"run": name, "requirement": label, "case": case, "quantity": "speed_mps",
                     "required": float(group.required_speed_mps.iloc[0]),
                     "baseline": float(group.baseline_speed_mps.min()),
                     "optimum": float(group.optimum_speed_mps.min()),
                     "margin_pct": float(group.margin_pct.min()),
                     "binds": bool(group.active.any())})
    damping = pd.DataFrame(outputs.get("damping_points") or [])
    if len(damping):
        # a deformed run's margin is assessed on its optimum, not one of its constraints
        assessed = "constrained" in damping and not bool(damping.constrained.all())
        rows.append({"run": name, "requirement": "damping margin" + (
                         " (assessed, equilibrium at every speed)" if assessed else ""),
                     "case": "nominal", "quantity": "damping_ratio",
                     "required": float(damping.required_damping.iloc[0]),
                     "baseline": float(damping.baseline_damping.min()),
                     "optimum": float(damping.optimum_damping.min()),
                     "margin_pct": float(damping.margin_pct.min()),
                     "binds": bool(damping.active.any())})
    return rows


def assessed_short(outputs: dict) -> bool:
    """Whether a run's optimum misses a requirement assessed on it rather than constrained
    (a deformed run's damping margin): then it is not verified, whatever its checks say."""
    return any(not row.get("constrained", True)
               and row["optimum_damping"] < row["required_damping"] * (1.0 - 1e-4)
               for row in outputs.get("damping_points") or [])


def _case_costs(runs: list[dict], requirements: list[dict]) -> None:
    """The mass each failure case costs: a run's mass less that of the same driver's run
    sized without the case (``case_costs``), on the case's requirement rows."""
    by_name = {r["run"]: r for r in runs}
    for row in requirements:
        if row["case"] == "nominal":
            continue
        without = by_name.get(f"{row['run']}_without_{row['case']}")
        if without is not None and without.get("mass_kg") is not None and \
                by_name[row["run"]].get("mass_kg") is not None:
            row["mass_cost_kg"] = by_name[row["run"]]["mass_kg"] - without["mass_kg"]


def sizing_tables(records: list[dict], verified: dict[str, bool] | None = None
                  ) -> dict[str, pd.DataFrame]:
    """The sizing tables from the case records (runs that failed are listed in ``runs``);
    ``verified``: per checked run, whether its optimum met every requirement on the refined
    lattices and the larger basis (a feasible run that did not is ``not_verified``)."""
    verified = verified or {}
    runs, designs, constraints, history, breakdown = [], {}, [], [], []
    damping, requirements = [], []
    for record in records:
        outputs = record.get("outputs") or {}
        parameters = record.get("inputs", {}).get("parameters", {})
        name = run_name({**parameters, "without_case": parameters.get("without_case")})
        status = record["status"]
        checked = verified.get(name)
        if outputs and assessed_short(outputs):
            checked = False
        if status == "ok" and checked is False:
            status = "not_verified"
        runs.append({"run": name, "driver": parameters.get("driver"),
                     "geometry": parameters.get("geometry"), "status": status,
                     "verified": checked,
                     **{k: outputs.get(k) for k in (
                         "started_from", "refresh", "feasible", "mass_kg", "baseline_mass_kg",
                         "mass_change_pct",
                         "min_speed_mps", "required_speed_mps", "evaluations",
                         "designs_evaluated", "basis_updates", "static_solves",
                         "driver_converged", "driver_stopped", "driver_message")},
                     "message": record["message"]})
        if not outputs:
            continue
        for variable in outputs["variables"]:
            row = designs.setdefault(variable["name"], {
                "variable": variable["name"], "lower": variable["lower"],
                "upper": variable["upper"], "baseline": variable["baseline"]})
            row[name] = variable["optimum"]
            row[f"{name}_at_bound"] = variable["at_bound"]
        constraints.extend({"run": name, **{k: v for k, v in point.items()
                                            if k != "case_changes"}}
                           for point in outputs["points"])
        history.extend({"run": name, **{k: v for k, v in entry.items() if k != "values"}}
                       for entry in outputs["history"])
        damping.extend({"run": name, **row} for row in outputs.get("damping_points") or [])
        requirements.extend(requirement_rows(name, outputs))
        for which in ("baseline", "optimum"):
            if which == "baseline" and any(r["run"] == "baseline" for r in breakdown):
                continue
            label = "baseline" if which == "baseline" else name
            breakdown.extend({"run": label, **row}
                             for row in outputs["mass_breakdown"][which])
    _case_costs(runs, requirements)
    return {"sizing_runs": pd.DataFrame(runs),
            "sizing_designs": pd.DataFrame(list(designs.values())),
            "sizing_constraints": pd.DataFrame(constraints),
            "sizing_requirements": pd.DataFrame(requirements),
            **({"sizing_damping": pd.DataFrame(damping)} if damping else {}),
            "sizing_history": pd.DataFrame(history),
            "sizing_mass_breakdown": pd.DataFrame(breakdown)}


def primary_run(records: list[dict]) -> dict | None:
    """The record whose optimum is ``optimum_model.yaml``."""
    feasible = [r for r in records if r["status"] == "ok" and r.get("outputs")
                and not r["outputs"].get("without_case")]
    deformed = [r for r in feasible if r["outputs"]["geometry"] == "deformed"]
    return (deformed or feasible or [None])[0]


def write_optimum_model(study: LoadedStudy, record: dict, path: Path) -> Path:
    outputs = record["outputs"]
    data = apply_overrides(study.model_data, outputs["overrides"])
    header = (f"# {study.model.spec.name}: optimum of sizing study {study.spec.name}, driver "
              f"{outputs['driver']}, {outputs['geometry']} geometry (tdesign {__version__})\n"
              f"# mass {outputs['mass_kg']:.6g} kg (baseline {outputs['baseline_mass_kg']:.6g}"
              f" kg); lowest critical speed {outputs['min_speed_mps']:.6g} m/s, required "
              f"{outputs['required_speed_mps']:.6g} m/s\n# sized fields: "
              + ", ".join(f"{k} = {v:.6g}" for k, v in outputs["overrides"].items()) + "\n")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(header + yaml.safe_dump(data, sort_keys=False))
    return path


def write_sizing_outputs(study: LoadedStudy, out: Path, records: list[dict],
                         verified: dict[str, bool] | None = None) -> list[Path]:
    paths = []
    for name, frame in sizing_tables(records, verified).items():
        paths.extend(write_table(out, name, frame, study.spec.outputs.tables))
    for record in records:
        if record.get("outputs"):
            paths.append(write_optimum_model(study, record, out / "optimum_models" /
                                             f"{run_name(record['outputs'])}.yaml"))
    primary = primary_run(records)
    if primary is not None:
        paths.append(write_optimum_model(study, primary, out / "optimum_model.yaml"))
    return paths


def sizing_section(page: ReportPage) -> None:
    """Figures, summary lines and tables of a sizing study (from its CSV tables)."""
    lines, tables = _sizing_section(page.out, page.save)
    page.lines.extend(lines)
    page.tables.extend(tables)


def _sizing_section(out: Path, save) -> tuple[list[str], list[tuple[str, pd.DataFrame]]]:
    from ..report.plots import mass_breakdown_figure, sizing_boundary_figure  # lazy: matplotlib
    from ..report.plots import sizing_history_figure  # lazy: matplotlib only to draw

    runs = pd.read_csv(out / "sizing_runs.csv")
    tables = [("Sizing runs", runs)]
    lines = []
    for row in runs.itertuples():
        lines.append(f"{row.run}: {row.message}")
        refresh = getattr(row, "refresh", None)
        if pd.notna(refresh) and refresh > 0:
            lines.append(f"{row.run} sized again {int(row.refresh)} time(s) after its optimum "
                         "checks: the refined lattices or the larger basis found it short, so "
                         "the short points' required speeds were corrected by the measured "
                         "error of the sizing's model (`sizing_required_speed_mps`)")
        if isinstance(getattr(row, "driver_stopped", None), str):
            verdict = "converged" if str(row.driver_converged) == "True" else "NOT converged"
            lines.append(f"{row.run} driver {verdict}: {row.driver_stopped} (last optimiser "
                         f"message: {row.driver_message})")
    frames = {name: frame for name in ("sizing_designs", "sizing_constraints",
                                       "sizing_history", "sizing_mass_breakdown",
                                       "sizing_requirements", "sizing_damping")
              if (frame := read_table(out, name)) is not None}
    requirements = frames.get("sizing_requirements")
    if requirements is not None and len(requirements):
        lines += _requirement_lines(requirements)
        tables.append(("Requirements: baseline and optimum per requirement", requirements))
    if "sizing_damping" in frames:
        tables.append(("Damping margin per envelope point (lowest damping ratio up to V_D)",
                       frames["sizing_damping"]))
    constraints = frames.get("sizing_constraints")
    if constraints is not None and len(constraints):
        save(sizing_boundary_figure(constraints), "sizing_boundary",
             "Critical speed over the envelope: baseline and optima")
        lines += _deformed_comparison(runs, constraints)
        active = constraints[constraints["active"].astype(str) == "True"]
        tables.append(("Active envelope points (margin <= 0.2 %)",
                       active[["run", "alpha_deg", "phi_st_deg", "optimum_speed_mps",
                               "optimum_kind", "optimum_frequency_hz", "optimum_mode"]]))
        tables.append(("Constraint activity per envelope point", constraints))
    if "sizing_history" in frames and len(frames["sizing_history"]):
        save(sizing_history_figure(frames["sizing_history"]), "sizing_history",
             "Convergence history")
    if "sizing_mass_breakdown" in frames and len(frames["sizing_mass_breakdown"]):
        save(mass_breakdown_figure(frames["sizing_mass_breakdown"]), "sizing_mass",
             "Mass breakdown: baseline and optima")
        tables.append(("Mass breakdown", frames["sizing_mass_breakdown"]))
    if "sizing_designs" in frames:
        tables.insert(1, ("Optimum designs", frames["sizing_designs"]))
    return lines, tables


def _requirement_lines(requirements: pd.DataFrame) -> list[str]:
    """One line per run: each requirement's baseline and optimum worst value, which bind,
    and what each failure case costs in mass where a run without it was made."""
    lines = []
    for run, group in requirements.groupby("run", sort=False):
        parts = []
        for row in group.itertuples():
            unit = "m/s" if row.quantity == "speed_mps" else "damping ratio"
            cost = getattr(row, "mass_cost_kg", float("nan"))
            parts.append(f"{row.requirement}: required {row.required:.4g} {unit}, baseline "
                         f"{row.baseline:.4g}, optimum {row.optimum:.4g}"
                         + (" (binds)" if str(row.binds) == "True" else "")
                         + ("" if pd.isna(cost) else f", costs {cost:+.4g} kg"))
        lines.append(f"{run} requirements -- " + "; ".join(parts))
    return lines


def _deformed_comparison(runs: pd.DataFrame, constraints: pd.DataFrame) -> list[str]:
    """How the deformed-geometry optimum differs from the initial-geometry one."""
    lines = []
    done = runs[runs["status"].isin(["ok", "not_verified"])
                & ~runs["run"].str.contains("_without_")]
    for deformed in done[done["geometry"] == "deformed"].itertuples():
        initial = done[(done["geometry"] == "initial") & (done["driver"] == deformed.driver)]
        if not len(initial):
            initial = done[done["geometry"] == "initial"]
        if not len(initial):
            continue
        reference = initial.iloc[0]
        change = 100 * (deformed.mass_kg / reference.mass_kg - 1)
        points = constraints[(constraints["run"] == deformed.run)
                             & (constraints["active"].astype(str) == "True")]
        before = constraints[(constraints["run"] == reference.run)
                             & (constraints["active"].astype(str) == "True")]
        lines.append(
            f"deformed vs initial geometry ({deformed.run} vs {reference.run}): mass "
            f"{deformed.mass_kg:.4g} vs {reference.mass_kg:.4g} kg ({change:+.2f} %); active "
            "points with the static deformation: " + (", ".join(
                f"alpha {r.alpha_deg:+g} / phi_st {r.phi_st_deg:+g}" for r in
                points.itertuples()) or "none") + "; on the initial geometry: " + (", ".join(
                    f"alpha {r.alpha_deg:+g} / phi_st {r.phi_st_deg:+g}" for r in
                    before.itertuples()) or "none"))
        started = constraints[constraints["run"] == deformed.run]
        if getattr(deformed, "started_from", None) == reference.run and \
                "start_speed_mps" in started:
            # the warm start is the initial-geometry optimum: where it fails with the static
            # deformation is what moves the optimum
            short = started[started.start_speed_mps < started.required_speed_mps]
            lines.append(
                f"{reference.run}'s optimum with the static deformation: lowest critical speed "
                f"{started.start_speed_mps.min():.4g} m/s (required "
                f"{started.required_speed_mps.iloc[0]:.4g}); short at " + (", ".join(
                    f"alpha {r.alpha_deg:+g} / phi_st {r.phi_st_deg:+g} "
                    f"({r.start_speed_mps:.2f} m/s, "
                    f"{100 * (r.start_speed_mps / r.required_speed_mps - 1):+.1f} %)"
                    for r in short.sort_values("start_speed_mps").itertuples())
                    or "no point: it stays feasible"))
    return lines
