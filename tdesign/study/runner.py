"""Running a study: cases through an executor into the results store, then tables.

The runner knows no analysis kind: the kind lists the cases, runs them through the
:class:`~tdesign.analyses.base.RunContext` lent to it (the Pareto repair rounds add cases as
they go), and writes its own tables and checks afterwards.
"""

from __future__ import annotations

import json
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import pandas as pd

from .. import __version__
from ..analyses import kind as kind_of
from ..analyses.base import Case, RunContext
from ..io.study_schema import LoadedStudy
from ..io.tables import write_table
from .cases import case_payload
from .executors import run_cases
from .store import ResultsStore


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
    row.update(kind_of(case.kind).row(case, record.get("outputs", {})))
    row.update({"status": record["status"], "message": record["message"],
                "seconds": record["seconds"], "key": case.key})
    return row


class Progress:
    """One status line per finished case on stderr: count, percentage, elapsed, ETA."""

    def __init__(self, total: int, stream=None) -> None:
        self.total, self.done, self.start = total, 0, time.perf_counter()
        self.stream = stream or sys.stderr

    def add(self, count: int) -> None:
        """``count`` more cases will run (checks and repairs known only as the study goes)."""
        self.total += count

    def __call__(self, record: dict) -> None:
        self.done += 1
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
    store.refuse_foreign()
    with store.lock():
        return _run(study, out, store, workers, scheduler, fresh, progress)


def _run(study: LoadedStudy, out: Path, store: ResultsStore, workers: int | None,
         scheduler: str | None, fresh: bool, progress) -> StudyResult:
    store.open(study.spec.name, study.study_hash, study.model_hash,
               Path(study.path).read_text(), fresh)
    analysis = kind_of(study.spec.analysis.kind)
    cases = analysis.cases(study)
    finished = store.finished()
    computed_before = set(finished)
    executor = study.spec.executor
    workers = workers if workers is not None else executor.workers
    scheduler = scheduler if scheduler is not None else (
        executor.scheduler if executor.kind == "dask" else None)
    report = progress or Progress(sum(case.key not in finished for case in cases))

    def on_result(record: dict) -> None:
        store.record(record)
        finished[record["key"]] = record
        report(record)

    def payload(case: Case) -> dict:
        return case_payload(study, case, str(store.cases_dir))

    def run(batch: list[Case], after: dict[str, str] | None = None) -> None:
        run_cases((payload(case) for case in batch if case.key not in finished), workers,
                  scheduler, on_result, after=after, prepare=analysis.prepare,
                  finished=finished)

    def run_payloads(payloads: list[dict]) -> None:
        run_cases(payloads, workers, scheduler, on_result, finished=finished)

    context = RunContext(study=study, out=out, finished=finished, run=run,
                         run_payloads=run_payloads, payload=payload,
                         add_work=getattr(report, "add", lambda count: None))
    cases = analysis.run(context, cases)
    computed = sum(case.key not in computed_before for case in cases)
    table = pd.DataFrame([case_row(case, finished[case.key]) for case in cases])
    files = write_table(out, "results", table, study.spec.outputs.tables)
    for name, frame in analysis.tables([finished[c.key] for c in cases]).items():
        files.extend(write_table(out, name, frame, study.spec.outputs.tables))
    files.extend(analysis.finish(context, cases, table))
    summary = {"study": study.spec.name, "model": study.model.spec.name,
               "analysis": analysis.name, "tdesign_version": __version__,
               "cases": len(cases), "computed": computed, "reused": len(cases) - computed,
               "status": table.status.value_counts().to_dict()}
    if "flutter_speed_mps" in table:
        speeds = table.flutter_speed_mps.dropna()
        if len(speeds):
            lowest = table.loc[speeds.idxmin()]
            summary["lowest_flutter_speed_mps"] = float(lowest.flutter_speed_mps)
            summary["lowest_flutter_case"] = int(lowest.case)
    summary.update(analysis.summary(out, table))
    summary_path = out / "summary.json"
    summary_path.write_text(json.dumps(summary, indent=2, default=str) + "\n")
    return StudyResult(output_dir=out, table=table, files=(*files, summary_path),
                       summary=summary, computed=computed, reused=len(cases) - computed)
