"""The engineering team's report of a study: HTML and Markdown with figures and tables.

Built from the output folder alone (manifest, results table, case records), so
``tdesign report OUT_DIR`` can rebuild it at any time; the files need no tool to be read.  The
page is common to every kind; each kind adds its section (:meth:`AnalysisKind.report`).
"""

from __future__ import annotations

import html
import json
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import yaml

from ..analyses import KINDS
from ..analyses.base import ReportPage
from ..errors import InputError

_STYLE = ("body{font-family:sans-serif;max-width:1100px;margin:auto} "
          "table{border-collapse:collapse;font-size:12px} "
          "td,th{border:1px solid #ccc;padding:2px 6px} img{max-width:100%}")


def _records(out: Path) -> dict[str, dict]:
    """The store's case records by key; a file that is not one (truncated, stray, foreign)
    is passed over, as the store does."""
    records = {}
    for path in (out / "cases").glob("*.json"):
        try:
            record = json.loads(path.read_text())
        except (OSError, ValueError):
            continue
        if isinstance(record, dict) and isinstance(record.get("key"), str):
            records[record["key"]] = record
    return records


def _markdown_table(frame: pd.DataFrame, digits: int = 4) -> str:
    def cell(value) -> str:
        if isinstance(value, float):
            return "" if np.isnan(value) else f"{value:.{digits}g}"
        return str(value).replace("|", "/")

    header = "| " + " | ".join(map(str, frame.columns)) + " |"
    rule = "| " + " | ".join("---" for _ in frame.columns) + " |"
    rows = ["| " + " | ".join(cell(v) for v in row) + " |" for row in frame.itertuples(False)]
    return "\n".join([header, rule, *rows])


def write_report(out_dir: str | Path, formats: tuple[str, ...] = ("html", "markdown")
                 ) -> list[Path]:
    """Write ``report.html`` / ``report.md`` and their figures into the output folder."""
    out = Path(out_dir)
    try:
        manifest = json.loads((out / "manifest.json").read_text())
        study = yaml.safe_load((out / "study.yaml").read_text())
        table = pd.read_csv(out / "results.csv")
    except (OSError, ValueError, yaml.YAMLError, pd.errors.ParserError) as error:
        raise InputError(f"not a readable study output folder: {error}",
                         file=str(out)) from None
    missing = {"case", "kind", "status", "message"} - set(table.columns)
    if missing:
        raise InputError("not a readable study output folder: results.csv lacks "
                         + ", ".join(sorted(missing)), file=str(out))
    if not isinstance(manifest, dict) or not isinstance(study, dict):
        raise InputError("not a readable study output folder: manifest.json or study.yaml "
                         "is malformed", file=str(out))
    kind = study.get("analysis", {}).get("kind")
    figures_dir = out / "figures"
    figures_dir.mkdir(exist_ok=True)
    figures: list[tuple[str, Path]] = []

    def save(figure, name: str, caption: str) -> None:
        path = figures_dir / f"{name}.png"
        figure.savefig(path, dpi=110)
        figures.append((caption, path))
        plt.close(figure)

    counts = table.status.value_counts().to_dict()
    page = ReportPage(out=out, name=manifest["study"], study=study, table=table,
                      records=_records(out), save=save, lines=[
                          f"Study **{manifest['study']}** ({kind}), tdesign "
                          f"{manifest['tdesign_version']}",
                          f"{len(table)} cases: " + ", ".join(f"{v} {k}"
                                                              for k, v in counts.items())])
    if "flutter_speed_mps" in table and table.flutter_speed_mps.notna().any():
        lowest = table.loc[table.flutter_speed_mps.idxmin()]
        page.lines.append(f"lowest flutter speed {lowest.flutter_speed_mps:.3f} m/s "
                          f"(case {lowest.case}, {lowest.critical_mode})")
    if kind in KINDS:
        KINDS[kind].report(page)
    shown = table.drop(columns=[c for c in ("key", "message") if c in table])
    written = []
    if "markdown" in formats:
        parts = [f"# {manifest['study']}", "", *[f"- {line}" for line in page.lines], ""]
        for caption, path in figures:
            parts += [f"## {caption}", "", f"![{caption}]({path.relative_to(out)})", ""]
        for title, frame in page.tables:
            parts += [f"## {title}", "", _markdown_table(frame), ""]
        parts += ["## Cases", "", _markdown_table(shown), ""]
        failed = table[table.status == "error"]
        if len(failed):
            parts += ["## Failed cases", ""] + [f"- case {r.case}: {r.message}"
                                                  for r in failed.itertuples()] + [""]
        path = out / "report.md"
        path.write_text("\n".join(parts))
        written.append(path)
    if "html" in formats:
        body = [f"<h1>{html.escape(manifest['study'])}</h1>", "<ul>"]
        body += [f"<li>{html.escape(line).replace('**', '')}</li>" for line in page.lines]
        body.append("</ul>")
        for caption, path in figures:
            body += [f"<h2>{html.escape(caption)}</h2>",
                     f'<img src="{path.relative_to(out)}" alt="{html.escape(caption)}">']
        for title, frame in page.tables:
            body += [f"<h2>{html.escape(title)}</h2>", frame.to_html(index=False)]
        body += ["<h2>Cases</h2>", shown.to_html(index=False, float_format=lambda v: f"{v:.4g}")]
        page_text = ("<!DOCTYPE html><html><head><meta charset='utf-8'><title>"
                     f"{html.escape(manifest['study'])}</title><style>{_STYLE}</style>"
                     "</head><body>" + "\n".join(body) + "</body></html>")
        path = out / "report.html"
        path.write_text(page_text)
        written.append(path)
    return written + [path for _, path in figures]
