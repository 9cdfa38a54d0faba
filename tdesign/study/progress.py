"""The progress of a study on stderr: a live bar on a terminal, one line per case in a log.

The bar (tqdm) counts work, not cases: each case weighs what its kind says it costs
(:meth:`AnalysisKind.work`: a sizing run many flutter cases, a refined lattice more than the
model's), so the ETA comes from the work done.  A case running in this process reports from
inside (a sizing run its designs: mass and worst margin) on the bar's status; cases in worker
processes report when they finish.  Off a terminal (a log, CI) there is no bar: one line per
finished case, with the same counts.
"""

from __future__ import annotations

import sys
import time

from tqdm import tqdm


class Progress:
    """``total`` work units to do; ``add(units)`` when checks or repairs add cases,
    ``done(record, units)`` when a case finishes, ``inner(text)`` from inside a case."""

    def __init__(self, total: float, stream=None, bar: bool | None = None) -> None:
        self.stream = stream or sys.stderr
        self.total, self.work, self.cases, self.start = float(total), 0.0, 0, time.perf_counter()
        live = self.stream.isatty() if bar is None else bar
        self.bar = tqdm(total=round(self.total, 3), file=self.stream, unit="work",
                        dynamic_ncols=True, leave=True,
                        bar_format="{l_bar}{bar}| {n:.0f}/{total:.0f} work [{elapsed}<"
                                   "{remaining}] {postfix}") if live else None

    def add(self, units: float) -> None:
        self.total += units
        if self.bar is not None:
            self.bar.total = round(self.total, 3)
            self.bar.refresh()

    def inner(self, text: str) -> None:
        if self.bar is not None:
            self.bar.set_postfix_str(text[:80])

    def done(self, record: dict, units: float = 1.0) -> None:
        self.cases += 1
        self.work += units
        self.total = max(self.total, self.work)
        if self.bar is not None:
            self.bar.total = round(self.total, 3)
            self.bar.set_postfix_str(f"case {record['index']}: {record['status']}")
            self.bar.update(units)
            return
        elapsed = time.perf_counter() - self.start
        eta = elapsed / self.work * (self.total - self.work) if self.work else 0.0
        self.stream.write(f"  [{100 * self.work / self.total:5.1f} % of the work] case "
                          f"{record['index']} ({self.cases} done): {record['status']}  "
                          f"elapsed {elapsed:6.1f} s  eta {eta:6.1f} s\n")
        self.stream.flush()

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
