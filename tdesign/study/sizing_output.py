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
from .overrides import apply_overrides
from .study_file import LoadedStudy


def run_name(outputs: dict) -> str:
    return f"{outputs['driver']}_{outputs['geometry']}"


def sizing_tables(records: list[dict]) -> dict[str, pd.DataFrame]:
    """The sizing tables from the case records (runs that failed are listed in ``runs``)."""
    runs, designs, constraints, history, breakdown = [], {}, [], [], []
    for record in records:
        outputs = record.get("outputs") or {}
        parameters = record.get("inputs", {}).get("parameters", {})
        name = f"{parameters.get('driver')}_{parameters.get('geometry')}"
        runs.append({"run": name, "driver": parameters.get("driver"),
                     "geometry": parameters.get("geometry"), "status": record["status"],
                     **{k: outputs.get(k) for k in (
                         "started_from", "feasible", "mass_kg", "baseline_mass_kg", "mass_change_pct",
                         "min_speed_mps", "required_speed_mps", "evaluations",
                         "designs_evaluated", "basis_updates", "static_solves")},
                     "message": record["message"]})
        if not outputs:
            continue
        for variable in outputs["variables"]:
            row = designs.setdefault(variable["name"], {
                "variable": variable["name"], "lower": variable["lower"],
                "upper": variable["upper"], "baseline": variable["baseline"]})
            row[name] = variable["optimum"]
            row[f"{name}_at_bound"] = variable["at_bound"]
        constraints.extend({"run": name, **point} for point in outputs["points"])
        history.extend({"run": name, **{k: v for k, v in entry.items() if k != "values"}}
                       for entry in outputs["history"])
        for which in ("baseline", "optimum"):
            if which == "baseline" and any(r["run"] == "baseline" for r in breakdown):
                continue
            label = "baseline" if which == "baseline" else name
            breakdown.extend({"run": label, **row}
                             for row in outputs["mass_breakdown"][which])
    return {"sizing_runs": pd.DataFrame(runs),
            "sizing_designs": pd.DataFrame(list(designs.values())),
            "sizing_constraints": pd.DataFrame(constraints),
            "sizing_history": pd.DataFrame(history),
            "sizing_mass_breakdown": pd.DataFrame(breakdown)}


def primary_run(records: list[dict]) -> dict | None:
    """The record whose optimum is ``optimum_model.yaml``."""
    feasible = [r for r in records if r["status"] == "ok" and r.get("outputs")]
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


def write_sizing_outputs(study: LoadedStudy, out: Path, records: list[dict]) -> list[Path]:
    paths = []
    for name, frame in sizing_tables(records).items():
        for kind in study.spec.outputs.tables:
            path = out / f"{name}.{kind}"
            if kind == "csv":
                frame.to_csv(path, index=False)
            else:
                frame.astype({c: str for c in frame.columns
                              if frame[c].dtype == object}).to_parquet(path, index=False)
            paths.append(path)
    for record in records:
        if record.get("outputs"):
            paths.append(write_optimum_model(study, record, out / "optimum_models" /
                                             f"{run_name(record['outputs'])}.yaml"))
    primary = primary_run(records)
    if primary is not None:
        paths.append(write_optimum_model(study, primary, out / "optimum_model.yaml"))
    return paths
