"""Running a study: cases through an executor into the results store, then tables."""

from __future__ import annotations

import json
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import pandas as pd

from .. import __version__
from .cases import Case, case_payload, make_cases
from .convergence import (check_mesh_convergence, check_modal_convergence,
                          check_sizing_mesh_convergence, mesh_convergence_runs)
from .executors import run_cases
from .store import ResultsStore
from .study_file import LoadedStudy

SCALAR_OUTPUTS = {
    "flutter": ("flutter_speed_mps", "flutter_frequency_hz", "divergence_speed_mps",
                "critical_mode", "static_solves", "iterations"),
    "static": ("converged", "iterations", "divergence_speed_mps"),
    "aero": ("CL", "CY", "CD_induced_nearfield", "CD_induced_trefftz", "Cl_roll", "Cm_pitch",
             "Cn_yaw", "lift_N", "side_force_N", "drag_nearfield_N", "n_panels"),
    "modes": ("total_mass_kg",),
    "calibration": ("worst_error_pct", "unmatched", "evaluations", "rms_log_error"),
    "pareto": ("feasible", "mass_kg", "min_speed_mps", "required_speed_mps", "evaluations",
               "basis_updates"),
    "sizing": ("feasible", "mass_kg", "baseline_mass_kg", "mass_change_pct", "min_speed_mps",
               "required_speed_mps", "baseline_min_speed_mps", "evaluations",
               "designs_evaluated", "basis_updates", "static_solves"),
}


@dataclass(frozen=True)
class StudyResult:
    """What a study run produced."""

    output_dir: Path
    table: pd.DataFrame
    files: tuple[Path, ...]
    summary: dict
    computed: int
    reused: int


def case_row(case: Case, record: dict) -> dict:
    """One row of the results table: inputs, status, the scalar outputs."""
    row = {"case": case.index, "kind": case.kind}
    for name, value in case.parameters.items():
        if not isinstance(value, (dict, list)):
            row[name] = value
    row.update(case.overrides)
    outputs = record.get("outputs", {})
    for name in SCALAR_OUTPUTS[case.kind]:
        row[name] = outputs.get(name)
    if case.kind == "static":
        for tip in outputs.get("tip_displacements", []):
            row[f"tip_dy_{tip['surface']}_m"] = tip["dy_m"]
    row.update({"status": record["status"], "message": record["message"],
                "seconds": record["seconds"], "key": case.key})
    return row


class Progress:
    """One status line per finished case on stderr: count, percentage, elapsed, ETA."""

    def __init__(self, total: int, stream=None) -> None:
        self.total, self.done, self.start = total, 0, time.perf_counter()
        self.stream = stream or sys.stderr

    def __call__(self, record: dict) -> None:
        self.done += 1
        # checks whose number is known only once the cases have run (the optima's active
        # points) extend the count
        self.total = max(self.total, self.done)
        elapsed = time.perf_counter() - self.start
        eta = elapsed / self.done * (self.total - self.done)
        self.stream.write(f"  [{self.done:>{len(str(self.total))}}/{self.total}] "
                          f"{100 * self.done / self.total:5.1f} %  elapsed "
                          f"{elapsed:6.1f} s  eta {eta:6.1f} s  case {record['index']}: "
                          f"{record['status']}\n")
        self.stream.flush()


def run_study(study: LoadedStudy, output_dir: str | Path, *, workers: int | None = None,
              scheduler: str | None = None, fresh: bool = False,
              progress: Callable[[dict], None] | None = None) -> StudyResult:
    """Run the cases that are not in the store yet, record each as it finishes, write tables.

    ``workers`` and ``scheduler`` override the study's executor.
    """
    out = Path(output_dir)
    store = ResultsStore(out)
    store.open(study.spec.name, study.study_hash, study.model_hash,
               Path(study.path).read_text(), fresh)
    cases = make_cases(study)
    finished = store.finished()
    computed_before = set(finished)
    pending = [case for case in cases if case.key not in finished]
    executor = study.spec.executor
    workers = workers if workers is not None else executor.workers
    scheduler = scheduler if scheduler is not None else (
        executor.scheduler if executor.kind == "dask" else None)
    report = progress or Progress(len(pending))

    def on_result(record: dict) -> None:
        store.record(record)
        finished[record["key"]] = record
        report(record)

    if study.spec.analysis.kind == "pareto":
        cases = _run_pareto(study, cases, store, finished, workers, scheduler, on_result,
                            report)
        pending = [case for case in cases if case.key not in computed_before]
    else:
        after = {}
        if study.spec.analysis.kind == "sizing":
            # a deformed-geometry run starts from an initial-geometry optimum
            initial = {c.parameters["driver"]: c.key for c in cases
                       if c.parameters["geometry"] == "initial"}
            after = {c.key: initial[c.parameters["start_from"]] for c in pending
                     if c.parameters.get("start_from")}
        run_cases((case_payload(study, case, str(store.cases_dir)) for case in pending),
                  workers, scheduler, on_result, after=after, prepare=warm_start,
                  finished=finished)
    table = pd.DataFrame([case_row(case, finished[case.key]) for case in cases])
    files = write_tables(study, out, table, [finished[c.key] for c in cases])
    outputs = study.spec.outputs
    if study.spec.analysis.kind in ("sizing", "pareto"):
        # the optima: each at its active points on refined lattices and a larger basis
        if outputs.convergence_mesh or outputs.convergence_modes:
            files.extend(check_sizing_mesh_convergence(study, out, cases, finished, store,
                                                       workers, scheduler, on_result))
    else:
        if outputs.convergence_modes:
            if isinstance(report, Progress):
                report.total += 1
            files.extend(check_modal_convergence(study, out, cases, finished, store, workers,
                                                 scheduler, on_result))
        if outputs.convergence_mesh:
            if isinstance(report, Progress):
                report.total += mesh_convergence_runs(study)
            files.extend(check_mesh_convergence(study, out, cases, finished, store, workers,
                                                scheduler, on_result))
    if study.spec.analysis.kind == "calibration":
        files.append(write_calibrated_model(study, out, finished[cases[0].key]))
    if study.spec.analysis.kind == "sizing":
        from .sizing_output import write_sizing_outputs

        files.extend(write_sizing_outputs(study, out, [finished[c.key] for c in cases]))
    if study.spec.analysis.kind == "pareto":
        from .pareto_output import write_pareto_outputs

        files.extend(write_pareto_outputs(study, out, [finished[c.key] for c in cases]))
    counts = table.status.value_counts().to_dict()
    summary = {"study": study.spec.name, "model": study.model.spec.name,
               "analysis": study.spec.analysis.kind, "tdesign_version": __version__,
               "cases": len(cases), "computed": len(pending),
               "reused": len(cases) - len(pending), "status": counts}
    if "flutter_speed_mps" in table:
        speeds = table.flutter_speed_mps.dropna()
        if len(speeds):
            lowest = table.loc[speeds.idxmin()]
            summary["lowest_flutter_speed_mps"] = float(lowest.flutter_speed_mps)
            summary["lowest_flutter_case"] = int(lowest.case)
    if study.spec.analysis.kind == "pareto" and (out / "pareto.csv").stat().st_size > 1:
        front = pd.read_csv(out / "pareto.csv")
        summary["fronts"] = {
            sweep: {"points": len(rows), "on_front": int(rows.on_front.sum()),
                    "infeasible": int((~rows.feasible).sum()),
                    "mass_kg": [float(rows.mass_kg.min()), float(rows.mass_kg.max())],
                    "knee_epsilon": (float(rows.epsilon[rows.knee].iloc[0])
                                     if rows.knee.any() else None)}
            for sweep, rows in front.groupby("sweep", sort=False)}
    summary_path = out / "summary.json"
    summary_path.write_text(json.dumps(summary, indent=2, default=str) + "\n")
    return StudyResult(output_dir=out, table=table, files=(*files, summary_path),
                       summary=summary, computed=len(pending), reused=len(cases) - len(pending))


def warm_start(payload: dict, record: dict) -> dict:
    """``payload`` starting from the optimum of the finished run ``record`` (from the
    baseline if that run has no design)."""
    variables = (record.get("outputs") or {}).get("variables")
    return {**payload, "start": None if not variables else [v["optimum"] for v in variables]}


def _run_pareto(study: LoadedStudy, cases: list[Case], store: ResultsStore,
                finished: dict, workers: int, scheduler: str | None, on_result,
                progress) -> list[Case]:
    """The chains of a Pareto study, then its repair rounds; returns every case run."""
    from .cases import pareto_case
    from .pareto import repair_points, runs_by_point

    spec = study.spec.analysis.model_dump(mode="json")
    by_point = {(c.parameters["sweep"], c.parameters["point"], c.parameters["round"]): c
                for c in cases}

    def run(batch: list[Case]) -> None:
        pending = [c for c in batch if c.key not in finished]
        after = {}
        for case in pending:
            source = case.parameters["warm_start"]
            if source is not None:
                after[case.key] = by_point[(case.parameters["sweep"], *source)].key
        run_cases((case_payload(study, c, str(store.cases_dir)) for c in pending), workers,
                  scheduler, on_result, after=after, prepare=warm_start, finished=finished)

    run(cases)
    for round_ in range(1, spec["repair_rounds"] + 1):
        runs = runs_by_point([finished[case.key] for case in cases])
        repairs = [pareto_case(study, point, len(cases) + i)
                   for i, point in enumerate(repair_points(spec, runs, round_))]
        if not repairs:
            break
        by_point.update({(c.parameters["sweep"], c.parameters["point"], round_): c
                         for c in repairs})
        if isinstance(progress, Progress):
            progress.total += sum(c.key not in finished for c in repairs)
        cases = cases + repairs
        run(repairs)
    return cases


def write_calibrated_model(study: LoadedStudy, out: Path, record: dict) -> Path:
    """The model with the calibrated parameters, as a model file (``calibrated_model.yaml``)."""
    import yaml

    from .overrides import apply_overrides

    values = (record.get("outputs") or {}).get("parameters", {})
    data = apply_overrides(study.model_data, values)
    header = (f"# {study.model.spec.name}, calibrated by study {study.spec.name} (tdesign "
              f"{__version__}): {record['message']}\n# calibrated fields: "
              + ", ".join(f"{k} = {v:.6g}" for k, v in values.items()) + "\n")
    path = out / "calibrated_model.yaml"
    path.write_text(header + yaml.safe_dump(data, sort_keys=False))
    outputs = record.get("outputs") or {}
    if outputs.get("frequencies"):
        pd.DataFrame(outputs["frequencies"]).to_csv(out / "calibration_frequencies.csv",
                                                    index=False)
    if outputs.get("searched"):
        pd.DataFrame({"parameter": list(outputs["searched"]),
                      "value": list(outputs["searched"].values())}).to_csv(
            out / "calibration_parameters.csv", index=False)
    if outputs.get("history"):
        pd.DataFrame({"evaluation": range(1, len(outputs["history"]) + 1),
                      "rms_log_error": outputs["history"]}).to_csv(
            out / "calibration_history.csv", index=False)
    if outputs.get("static"):
        pd.DataFrame([outputs["static"]]).to_csv(out / "calibration_static.csv", index=False)
    pd.DataFrame(outputs.get("unlisted_modes") or [], columns=["symmetry", "frequency_hz"]
                 ).to_csv(out / "calibration_unlisted.csv", index=False)
    return path


def write_tables(study: LoadedStudy, out: Path, table: pd.DataFrame,
                 records: list[dict]) -> list[Path]:
    """The results table (and the modes table of a modes study) in the requested formats."""
    tables = {"results": table}
    if study.spec.analysis.kind == "modes" and records and records[0]["outputs"]:
        tables["modes"] = pd.DataFrame(records[0]["outputs"]["modes"])
    paths = []
    for name, frame in tables.items():
        for kind in study.spec.outputs.tables:
            path = out / f"{name}.{kind}"
            if kind == "csv":
                frame.to_csv(path, index=False)
            else:
                frame.to_parquet(path, index=False)
            paths.append(path)
    return paths
