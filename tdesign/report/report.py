"""The engineering team's report of a study: HTML and Markdown with figures and tables.

Built from the output folder alone (manifest, results table, case records), so
``tdesign report OUT_DIR`` can rebuild it at any time; the files need no tool to be read.
"""

from __future__ import annotations

import html
import json
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from ..study.convergence import mesh_convergence_lines, sizing_mesh_lines
from .plots import (calibration_figure, envelope_figures, mass_breakdown_figure,
                    pareto_boundary_figure,
                    pareto_front_figure, pareto_trends_figure, polar_figure,
                    sizing_boundary_figure, sizing_history_figure, static_figure, sweep_figure,
                    vg_figure)


def _records(out: Path) -> dict[str, dict]:
    records = {}
    for path in (out / "cases").glob("*.json"):
        record = json.loads(path.read_text())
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


def envelope_summary(table: pd.DataFrame) -> pd.DataFrame:
    """Spread of the flutter speed along each branch of an envelope, per variant.

    One row per (linearisation, geometry, branch): the branch varies alpha at fixed phi_st or
    phi_st at fixed alpha; min, max, spread (m/s and % of the mean), the speeds at the ends, and
    the range of flutter frequencies.
    """
    rows = []
    for (linearization, geometry), group in table.groupby(["linearization", "geometry"]):
        for varied, fixed in (("alpha_deg", "phi_st_deg"), ("phi_st_deg", "alpha_deg")):
            for value, branch in group.groupby(fixed):
                if branch[varied].nunique() < 3:
                    continue
                branch = branch.sort_values(varied)
                speeds = branch.flutter_speed_mps
                if speeds.notna().sum() < 2:
                    continue
                rows.append({
                    "linearization": linearization, "geometry": geometry,
                    "varied": varied.removesuffix("_deg"), "at": f"{fixed} = {value:g}",
                    "at_deg": value,
                    "from_deg": branch[varied].iloc[0], "to_deg": branch[varied].iloc[-1],
                    "vf_min_mps": speeds.min(), "vf_max_mps": speeds.max(),
                    "spread_mps": speeds.max() - speeds.min(),
                    "spread_pct": 100 * (speeds.max() - speeds.min()) / speeds.mean(),
                    "vf_first_mps": speeds.iloc[0], "vf_last_mps": speeds.iloc[-1],
                    "f_min_hz": branch.flutter_frequency_hz.min(),
                    "f_max_hz": branch.flutter_frequency_hz.max()})
    return pd.DataFrame(rows)


def _reference_lines(reference: dict | None, table: pd.DataFrame) -> list[str]:
    if not reference:
        return []
    lines = []
    if reference.get("source"):
        lines.append(f"Published reference: {reference['source']}")
    limit = reference.get("speed_limit_mps")
    speeds = table.flutter_speed_mps.dropna()
    if limit and len(speeds):
        inside = (speeds <= limit).mean() * 100
        lines.append(f"{inside:.0f} % of the flutter speeds found lie within the tested "
                     f"{limit:g} m/s (range {speeds.min():.1f}-{speeds.max():.1f} m/s)")
    ranges = "; ".join(f"{low:.2f}-{high:.2f} Hz ({count} cases)"
                       for low, high, count in frequency_clusters(
                           table.flutter_frequency_hz.dropna().to_numpy()))
    published = ", ".join(f"{name} {low:g}-{high:g} Hz" for name, (low, high)
                          in reference.get("frequency_ranges_hz", {}).items())
    if ranges:
        lines.append(f"flutter frequencies: {ranges}"
                     + (f"; published: {published}" if published else ""))
    return lines


def frequency_clusters(frequencies: np.ndarray, gap: float = 1.5) -> list[tuple]:
    """(lowest, highest, count) of each group of flutter frequencies [Hz]: sorted, a new
    group starts where one frequency is more than ``gap`` times the one before (different
    flutter mechanisms sit far apart: fin bending-torsion near 1 Hz, stabilizer modes near
    10 Hz)."""
    values = np.sort(np.asarray(frequencies, dtype=float))
    if values.size == 0:
        return []
    starts = np.flatnonzero(values[1:] > gap * values[:-1]) + 1
    return [(float(group[0]), float(group[-1]), int(group.size))
            for group in np.split(values, starts)]


def envelope_comparison(summary: pd.DataFrame, table: pd.DataFrame) -> list[str]:
    """What a flutter engineer reads off an envelope against the paper: how strongly each
    angle moves the critical speed with the full linearisation and with the classical one,
    which way a nose-up angle moves it, and how the deformed geometry changes it."""
    lines = []
    for varied, name in (("alpha", "angle of attack"), ("phi_st", "stabilizer setting")):
        rows = summary[(summary.varied == varied) & (summary.geometry == "initial")]
        # on a grid, the line through the other angle's zero (else the first one)
        through_zero = rows[rows.at_deg == 0.0]
        rows = (through_zero if len(through_zero) else rows).drop_duplicates("linearization")
        rows = rows.set_index("linearization")
        if "full" not in rows.index:
            continue
        full = rows.loc["full"]
        line = table[(table.geometry == "initial") & (table.linearization == "full")
                     & (table[_OTHER[varied]] == full.at_deg)
                     ].sort_values(f"{varied}_deg")
        ends = line.dropna(subset=["flutter_speed_mps"])
        missing = len(line) - len(ends)
        text = (f"{name} {full.from_deg:g} to {full.to_deg:g} deg ({full['at']}), initial "
                f"geometry: full linearisation "
                + (f"{ends.flutter_speed_mps.iloc[0]:.1f} -> "
                   f"{ends.flutter_speed_mps.iloc[-1]:.1f} m/s, " if len(ends) else "")
                + f"spread {full.spread_mps:.1f} m/s ({full.spread_pct:.0f} %)"
                + (f", no flutter found at {missing} of {len(line)} angles" if missing else ""))
        if "classical" in rows.index:
            classical = rows.loc["classical"]
            text += (f"; classical {classical.spread_mps:.1f} m/s "
                     f"({classical.spread_pct:.0f} %)")
        if len(ends) >= 2:
            trend = ends.flutter_speed_mps.iloc[-1] - ends.flutter_speed_mps.iloc[0]
            text += (f"; a nose-up {name} {'lowers' if trend < 0 else 'raises'} the "
                     "critical speed")
        lines.append(text)
    flutter = table.dropna(subset=["flutter_speed_mps"])
    keys = ["alpha_deg", "phi_st_deg", "linearization"]
    initial = flutter[flutter.geometry == "initial"].set_index(keys).flutter_speed_mps
    deformed = flutter[flutter.geometry == "deformed"].set_index(keys).flutter_speed_mps
    both = pd.concat({"initial": initial, "deformed": deformed}, axis=1).dropna()
    both = both[both.index.get_level_values("linearization") == "full"]
    if len(both):
        change = 100 * (both.deformed / both.initial - 1)
        lines.append(f"deformed against initial geometry (full linearisation, {len(both)} "
                     f"points): critical speed {change.mean():+.1f} % on average, from "
                     f"{change.min():+.1f} % ({_point(change.idxmin())}) to "
                     f"{change.max():+.1f} % ({_point(change.idxmax())})")
    return lines


def _convergence_lines(checks: pd.DataFrame) -> list[str]:
    lines = []
    for row in checks.itertuples():
        where = ", ".join(f"{name.removesuffix('_deg')} {getattr(row, name):g} deg"
                          for name in ("alpha_deg", "phi_st_deg") if hasattr(row, name))
        variant = ", ".join(str(getattr(row, name)) for name in ("geometry", "linearization")
                            if hasattr(row, name))
        checked = (f"{row.check_speed_mps:.4g} m/s on {row.check_modes} modes "
                   f"({row.change_pct:+.2f} %)" if pd.notna(row.check_speed_mps)
                   else f"no flutter on {row.check_modes} modes ({row.check_status})")
        lines.append(f"modal convergence, case {row.case} ({', '.join(filter(None, (where, variant)))}): "
                     f"{row.flutter_speed_mps:.4g} m/s on {row.n_modes} modes, {checked}")
    return lines


_OTHER = {"alpha": "phi_st_deg", "phi_st": "alpha_deg"}


def _point(index: tuple) -> str:
    return f"alpha {index[0]:g}, phi_st {index[1]:g} deg"


def _sizing_section(out: Path, save) -> tuple[list[str], list[tuple[str, pd.DataFrame]]]:
    """Figures, summary lines and tables of a sizing study (from its CSV tables)."""
    runs = pd.read_csv(out / "sizing_runs.csv")
    tables = [("Sizing runs", runs)]
    lines = []
    for row in runs.itertuples():
        lines.append(f"{row.run}: {row.message}")
    paths = {name: out / f"{name}.csv" for name in ("sizing_designs", "sizing_constraints",
                                                     "sizing_history",
                                                     "sizing_mass_breakdown")}
    frames = {name: pd.read_csv(path) for name, path in paths.items()
              if path.exists() and path.stat().st_size > 1}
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


def _pareto_section(out: Path, save) -> tuple[list[str], list[tuple[str, pd.DataFrame]]]:
    """Front, envelope boundaries and variable trends of a Pareto study, and the table a
    reviewer pastes into a design note."""
    front = pd.read_csv(out / "pareto.csv")
    lines, tables = [], []
    if not len(front):
        return ["no front point finished"], tables
    baselines = {}
    for sweep, rows in front.groupby("sweep", sort=False):
        known = rows.dropna(subset=["baseline_epsilon"])
        if len(known):
            baselines[sweep] = (float(known.baseline_epsilon.iloc[-1]),
                                float(known.baseline_mass_kg.iloc[-1]))
        on = rows[rows.on_front.astype(bool)].sort_values("epsilon")
        knee = rows[rows.knee.astype(bool)]
        text = (f"{sweep.replace('_', ' ')} front: {len(on)} of {len(rows)} points on the "
                f"front, {int((~rows.feasible.astype(bool)).sum())} infeasible, "
                f"{int(rows.dominated.astype(bool).sum())} dominated")
        if len(on) >= 2:
            first, last = on.iloc[0], on.iloc[-1]
            slope = (last.mass_kg - first.mass_kg) / (last.epsilon - first.epsilon)
            unit = "m/s" if sweep == "required_speed" else "N m/rad"
            text += (f"; mass {first.mass_kg:.3f} -> {last.mass_kg:.3f} kg over "
                     f"{first.epsilon:g} -> {last.epsilon:g} {unit} ({slope:+.4g} kg per {unit}"
                     " on average)")
        if len(knee):
            text += f"; knee at {knee.epsilon.iloc[0]:g} ({knee.mass_kg.iloc[0]:.3f} kg)"
        lines.append(text)
    save(pareto_front_figure(front, baselines), "pareto_front",
         "Pareto fronts: minimum mass against each requirement (baseline marked)")
    constraints_path = out / "pareto_constraints.csv"
    if constraints_path.exists() and constraints_path.stat().st_size > 1:
        constraints = pd.read_csv(constraints_path)
        for sweep in dict.fromkeys(constraints.sweep):
            save(pareto_boundary_figure(constraints, sweep), f"pareto_boundary_{sweep}",
                 f"Critical speed over the envelope along the {sweep.replace('_', ' ')} front")
    designs_path = out / "pareto_designs.csv"
    if designs_path.exists() and designs_path.stat().st_size > 1:
        designs = pd.read_csv(designs_path)
        study = yaml.safe_load((out / "study.yaml").read_text())
        bounds = {v.get("name") or v.get("path") or v["paths"][0]: (v["min"], v["max"])
                  for v in study["analysis"]["variables"]}
        save(pareto_trends_figure(designs, bounds), "pareto_trends",
             "Design variables along the fronts (fraction of each range)")
        tables.append(("Front designs", designs))
    note = front[["sweep", "epsilon", "required_flutter_speed_mps", "mass_kg",
                  "mass_change_pct", "feasible", "on_front", "knee", "binding_points",
                  "model_yaml"]]
    tables.insert(0, ("Front points (for the design note)", note))
    return lines, tables


def _calibration_section(out: Path, save
                         ) -> tuple[list[str], list[tuple[str, pd.DataFrame]]]:
    """Figure, summary lines and tables of a calibration study (from its CSV tables)."""
    lines: list[str] = []
    tables: list[tuple[str, pd.DataFrame]] = []
    frequencies = pd.read_csv(out / "calibration_frequencies.csv")
    tables.append(("Calibrated frequencies", frequencies))
    if (out / "calibration_history.csv").exists():
        save(calibration_figure(frequencies, pd.read_csv(out / "calibration_history.csv")),
             "calibration", "Calibrated against published frequencies; convergence")
    if (out / "calibration_parameters.csv").exists():
        tables.append(("Calibrated parameters (values; factors for `scale` groups)",
                       pd.read_csv(out / "calibration_parameters.csv")))
    within = (frequencies.error_pct.abs() <= 5.0).sum()
    matched = (frequencies.computed_description == frequencies.description).sum()
    lines.append(f"{within} of {len(frequencies)} frequencies within 5 % of the published "
                 f"values (worst {frequencies.error_pct.abs().max():.2f} %); descriptions "
                 f"matched: {matched} of {len(frequencies)}")
    if (out / "calibration_unlisted.csv").exists():
        unlisted = pd.read_csv(out / "calibration_unlisted.csv")
        lines.append(
            f"{len(unlisted)} modes below the highest target of their symmetry that the "
            "published spectrum does not list" + ("" if unlisted.empty else ": " + ", ".join(
                f"{r.frequency_hz:.2f} Hz {r.symmetry}" for r in unlisted.itertuples())))
    if (out / "calibration_static.csv").exists():
        static = pd.read_csv(out / "calibration_static.csv").iloc[0]
        lines.append(f"static tip displacement {1000 * static.computed_m:.1f} mm against "
                     f"{1000 * static.target_m:.1f} mm ({static.error_pct:+.1f} %)")
    return lines, tables


def _deformed_comparison(runs: pd.DataFrame, constraints: pd.DataFrame) -> list[str]:
    """How the deformed-geometry optimum differs from the initial-geometry one."""
    lines = []
    done = runs[runs["status"] == "ok"]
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


def write_report(out_dir: str | Path, formats: tuple[str, ...] = ("html", "markdown")
                 ) -> list[Path]:
    """Write ``report.html`` / ``report.md`` and their figures into the output folder."""
    out = Path(out_dir)
    manifest = json.loads((out / "manifest.json").read_text())
    study = yaml.safe_load((out / "study.yaml").read_text())
    table = pd.read_csv(out / "results.csv")
    records = _records(out)
    analysis = study.get("analysis", {})
    kind = analysis.get("kind")
    figures_dir = out / "figures"
    figures_dir.mkdir(exist_ok=True)
    figures: list[tuple[str, Path]] = []

    def save(figure, name: str, caption: str) -> None:
        path = figures_dir / f"{name}.png"
        figure.savefig(path, dpi=110)
        figures.append((caption, path))
        import matplotlib.pyplot as plt
        plt.close(figure)

    if kind == "aero":
        save(polar_figure(table, manifest["study"]), "polar", "Lift and induced-drag polar")
    if kind == "static":
        save(static_figure(table, records), "static", "Static deformation")
    if kind in ("flutter", "envelope", "sweep"):
        flutter = table[table.kind == "flutter"]
        if kind == "envelope":
            for name, (caption, figure) in envelope_figures(flutter).items():
                save(figure, name, caption)
        if kind == "sweep":
            parameters = [p["path"] for p in analysis.get("parameters", [])]
            save(sweep_figure(flutter, parameters), "sweep", "Design-space sensitivity")
        vg_cases = study.get("outputs", {}).get("vg_cases", 3)
        chosen = flutter.dropna(subset=["flutter_speed_mps"]).nsmallest(
            vg_cases, "flutter_speed_mps")
        for row in chosen.itertuples():
            record = records.get(row.key)
            if not record or not record["outputs"].get("vg"):
                continue
            vg = pd.DataFrame(record["outputs"]["vg"])
            title = (f"case {row.case}: alpha {row.alpha_deg:g} deg, phi_st {row.phi_st_deg:g}"
                     f" deg, {row.geometry}, {row.linearization}")
            save(vg_figure(vg, title, record["outputs"].get("flutter_speed_mps"),
                           record["outputs"].get("divergence_speed_mps")),
                 f"vg_case_{row.case}", f"V-g / V-f, {title}")

    sizing_lines, sizing_tables = [], []
    if kind == "sizing":
        sizing_lines, sizing_tables = _sizing_section(out, save)
    if kind == "pareto":
        sizing_lines, sizing_tables = _pareto_section(out, save)

    shown = table.drop(columns=[c for c in ("key", "message") if c in table])
    counts = table.status.value_counts().to_dict()
    lines_summary = [f"Study **{manifest['study']}** ({kind}), tdesign {manifest['tdesign_version']}",
                     f"{len(table)} cases: " + ", ".join(f"{v} {k}" for k, v in counts.items())]
    if "flutter_speed_mps" in table and table.flutter_speed_mps.notna().any():
        lowest = table.loc[table.flutter_speed_mps.idxmin()]
        lines_summary.append(f"lowest flutter speed {lowest.flutter_speed_mps:.3f} m/s "
                             f"(case {lowest.case}, {lowest.critical_mode})")
    extra_tables = []
    if kind == "envelope":
        flutter = table[table.kind == "flutter"]
        summary = envelope_summary(flutter)
        if len(summary):
            extra_tables.append(("Flutter-speed spread along the envelope", summary))
            summary.to_csv(out / "envelope_summary.csv", index=False)
        lines_summary += _reference_lines(study.get("outputs", {}).get("reference"), flutter)
        if len(summary):
            lines_summary += envelope_comparison(summary, flutter)
    if (out / "modal_convergence.csv").exists():
        lines_summary += _convergence_lines(pd.read_csv(out / "modal_convergence.csv"))
    if (out / "mesh_convergence.csv").exists():
        mesh_table = pd.read_csv(out / "mesh_convergence.csv")
        lines_summary += mesh_convergence_lines(mesh_table)
        extra_tables.append(("Mesh and vortex-core convergence of the critical case",
                             mesh_table))
    if (out / "sizing_mesh_convergence.csv").exists():
        sizing_mesh = pd.read_csv(out / "sizing_mesh_convergence.csv")
        lines_summary += sizing_mesh_lines(sizing_mesh)
        extra_tables.append(("Each optimum at its critical point on refined lattices",
                             sizing_mesh))
    if kind == "calibration" and (out / "calibration_frequencies.csv").exists():
        calibration_lines, calibration_tables = _calibration_section(out, save)
        lines_summary += calibration_lines
        extra_tables += calibration_tables
    lines_summary += sizing_lines
    extra_tables += sizing_tables
    if kind == "modes" and (out / "modes.csv").exists():
        extra_tables.append(("Modes", pd.read_csv(out / "modes.csv")))
    written = []
    if "markdown" in formats:
        parts = [f"# {manifest['study']}", "", *[f"- {line}" for line in lines_summary], ""]
        for caption, path in figures:
            parts += [f"## {caption}", "", f"![{caption}]({path.relative_to(out)})", ""]
        for title, frame in extra_tables:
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
        body += [f"<li>{html.escape(line).replace('**', '')}</li>" for line in lines_summary]
        body.append("</ul>")
        for caption, path in figures:
            body += [f"<h2>{html.escape(caption)}</h2>",
                     f'<img src="{path.relative_to(out)}" alt="{html.escape(caption)}">']
        for title, frame in extra_tables:
            body += [f"<h2>{html.escape(title)}</h2>", frame.to_html(index=False)]
        body += ["<h2>Cases</h2>", shown.to_html(index=False, float_format=lambda v: f"{v:.4g}")]
        page = ("<!DOCTYPE html><html><head><meta charset='utf-8'><title>"
                f"{html.escape(manifest['study'])}</title><style>body{{font-family:sans-serif;"
                "max-width:1100px;margin:auto}} table{{border-collapse:collapse;font-size:12px}}"
                " td,th{{border:1px solid #ccc;padding:2px 6px}} img{{max-width:100%}}</style>"
                "</head><body>" + "\n".join(body) + "</body></html>")
        path = out / "report.html"
        path.write_text(page)
        written.append(path)
    return written + [path for _, path in figures]
