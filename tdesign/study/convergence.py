"""Convergence checks of a study's critical case: more modes, refined meshes, other cores.

A critical speed is only as good as the discretisation under it.  After the cases of a
flutter, envelope or sweep study have run, the case with the lowest flutter speed is run
again on a larger modal basis (``outputs.convergence_modes``) and on refined lattices and
other vortex cores (``outputs.convergence_mesh``).  Each re-run is a case of the results store
(its key adds what changed), so an interrupted study does not redo it.  The mesh check fits
``V(h) = V_inf + C h^p`` (``h ~ 1 / refinement``) through its three finest refinements:
Richardson's estimate of the converged speed with the observed order ``p``.
"""

from __future__ import annotations

import hashlib
import math
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.optimize import brentq

from ..geometry.mesh import mesh_geometry
from .cases import Case, case_payload
from .executors import run_cases
from .model_file import mesh_variant, model_from_data
from .overrides import apply_overrides
from .pareto import best_run, runs_by_point
from .study_file import LoadedStudy


def richardson(refinements, values) -> tuple[float | None, float | None]:
    """Richardson estimate and observed order from the three finest of ``refinements``
    (mesh factors, any ratios) and their ``values``; ``(None, None)`` when the changes change
    sign or do not shrink (no asymptotic range), or fewer than three values are given.

    ``V(h) = V_inf + C h^p`` with ``h = 1 / refinement``; ``p`` solves
    ``(V1 - V2) / (V2 - V3) = (h1^p - h2^p) / (h2^p - h3^p)``.
    """
    pairs = sorted((float(r), float(v)) for r, v in zip(refinements, values)
                   if v is not None and math.isfinite(v))
    if len(pairs) < 3:
        return None, None
    (r1, v1), (r2, v2), (r3, v3) = pairs[-3:]
    h1, h2, h3 = 1.0 / r1, 1.0 / r2, 1.0 / r3
    d12, d23 = v1 - v2, v2 - v3
    if d23 == 0.0:
        return v3, None
    ratio = d12 / d23
    if ratio <= 0.0:
        return None, None

    def mismatch(p: float) -> float:
        return (h1**p - h2**p) / (h2**p - h3**p) - ratio

    try:
        order = brentq(mismatch, 0.05, 12.0)
    except ValueError:
        return None, None
    limit = v3 - d23 * h3**order / (h2**order - h3**order)
    return float(limit), float(order)


def _critical(cases: list[Case], finished: dict) -> tuple[float, Case] | None:
    flutter = [(finished[c.key]["outputs"]["flutter_speed_mps"], c.index, c) for c in cases
               if c.kind == "flutter" and finished[c.key]["status"] in ("ok", "diverged")
               and finished[c.key]["outputs"].get("flutter_speed_mps") is not None]
    if not flutter:
        return None
    speed, _, case = min(flutter, key=lambda item: item[:2])
    return speed, case


def _rerun(study: LoadedStudy, case: Case, store, finished: dict, scheduler, on_result,
           change: dict, tag: str) -> dict:
    """The record of ``case`` with ``change`` in its settings, run if not stored yet."""
    payload = case_payload(study, case, str(store.cases_dir))
    payload["settings"] = {**payload["settings"], **change}
    payload["key"] = hashlib.sha256(f"{case.key}:{tag}".encode()).hexdigest()[:32]
    if payload["key"] not in finished:
        run_cases([payload], 1, scheduler, on_result, finished=finished)
    return finished[payload["key"]]


def _where(case: Case) -> dict:
    return {"case": case.index, **{k: v for k, v in case.parameters.items()
                                    if not isinstance(v, (dict, list))}}


def check_modal_convergence(study: LoadedStudy, out: Path, cases: list[Case],
                            finished: dict, store, workers, scheduler,
                            on_result) -> list[Path]:
    """The critical case again on ``outputs.convergence_modes`` modes (the load-dependent
    terms of the full linearisation need more modes than the structure's frequencies
    suggest); writes ``modal_convergence.csv``."""
    critical = _critical(cases, finished)
    if critical is None:
        return []
    speed, case = critical
    modes = study.spec.outputs.convergence_modes
    check = _rerun(study, case, store, finished, scheduler, on_result, {"n_modes": modes},
                   f"modes={modes}")
    checked = (check.get("outputs") or {}).get("flutter_speed_mps")
    row = {**_where(case), "n_modes": study.spec.settings.n_modes, "flutter_speed_mps": speed,
           "check_modes": modes, "check_speed_mps": checked,
           "change_pct": None if checked is None else 100 * (checked / speed - 1),
           "check_status": check["status"]}
    path = out / "modal_convergence.csv"
    pd.DataFrame([row]).to_csv(path, index=False)
    return [path]


def mesh_convergence_runs(study: LoadedStudy) -> int:
    """How many cases the mesh check of a flutter, envelope or sweep study adds."""
    spec = study.spec.outputs.convergence_mesh
    own = study.spec.settings.mesh_refinement
    return (sum(r != own for r in spec.refinements)
            + sum(c != _study_core(study) for c in spec.core_fractions))


def _study_core(study: LoadedStudy) -> float:
    core = study.spec.settings.vortex_core_fraction
    return study.model.core_fraction if core is None else core


def _panels(study: LoadedStudy, refinement: float) -> int:
    data = mesh_variant(study.model_data, refinement)
    return mesh_geometry(model_from_data(data, study.model_path).geometry).n_panels


def check_mesh_convergence(study: LoadedStudy, out: Path, cases: list[Case], finished: dict,
                           store, workers, scheduler, on_result) -> list[Path]:
    """The critical case on every refinement and vortex core of ``outputs.convergence_mesh``;
    writes ``mesh_convergence.csv``: one row per run (``kind`` refinement or core, the
    study's own run among them), then a ``richardson`` row with the estimate, its observed
    order and the study value's error against it."""
    critical = _critical(cases, finished)
    if critical is None:
        return []
    speed, case = critical
    spec = study.spec.outputs.convergence_mesh
    own_refinement = study.spec.settings.mesh_refinement
    own_core = _study_core(study)
    own = finished[case.key]
    rows = []

    def add(kind: str, refinement: float, core: float, record: dict) -> None:
        outputs = record.get("outputs") or {}
        value = outputs.get("flutter_speed_mps")
        rows.append({**_where(case), "kind": kind, "refinement": refinement,
                     "panels": _panels(study, refinement), "core_fraction": core,
                     "flutter_speed_mps": value,
                     "flutter_frequency_hz": outputs.get("flutter_frequency_hz"),
                     "critical_mode": outputs.get("critical_mode"),
                     "change_pct": None if value is None else 100 * (value / speed - 1),
                     "status": record["status"], "observed_order": None})

    for refinement in sorted(set(spec.refinements) | {own_refinement}):
        record = own if refinement == own_refinement else _rerun(
            study, case, store, finished, scheduler, on_result,
            {"mesh_refinement": refinement}, f"mesh={refinement:g}")
        add("refinement", refinement, own_core, record)
    for core in sorted(set(spec.core_fractions) | {own_core}):
        record = own if core == own_core else _rerun(
            study, case, store, finished, scheduler, on_result,
            {"vortex_core_fraction": core}, f"mesh={own_refinement:g}:core={core:g}")
        add("core", own_refinement, core, record)
    refined = [r for r in rows if r["kind"] == "refinement"]
    limit, order = richardson([r["refinement"] for r in refined],
                              [r["flutter_speed_mps"] for r in refined])
    rows.append({**_where(case), "kind": "richardson", "refinement": math.inf,
                 "panels": None, "core_fraction": own_core, "flutter_speed_mps": limit,
                 "flutter_frequency_hz": None, "critical_mode": None,
                 "change_pct": None if limit is None else 100 * (limit / speed - 1),
                 "status": "ok" if limit is not None else "no_asymptotic_range",
                 "observed_order": order,
                 "mesh_error_pct": None if limit is None else 100 * (speed / limit - 1)})
    path = out / "mesh_convergence.csv"
    pd.DataFrame(rows).to_csv(path, index=False)
    return [path]


def mesh_convergence_lines(table: pd.DataFrame) -> list[str]:
    """Report lines of ``mesh_convergence.csv``: the speeds on each mesh and core, the
    Richardson estimate and the study value's mesh error."""
    if table.empty:
        return []
    first = table.iloc[0]
    where = ", ".join(f"{name.removesuffix('_deg')} {first[name]:g} deg"
                      for name in ("alpha_deg", "phi_st_deg") if name in table)
    variant = ", ".join(str(first[name]) for name in ("geometry", "linearization")
                        if name in table)

    def speed(value) -> str:
        return "no flutter" if pd.isna(value) else f"{value:.4g} m/s"

    meshes = table[table.kind == "refinement"]
    cores = table[table.kind == "core"]
    extrapolated = table[table.kind == "richardson"].iloc[0]
    line = (f"mesh convergence, case {int(first.case)} ({', '.join(filter(None, (where, variant)))}): "
            + ", ".join(f"x{r.refinement:g} ({int(r.panels)} panels) {speed(r.flutter_speed_mps)}"
                        for r in meshes.itertuples()))
    if pd.notna(extrapolated.flutter_speed_mps):
        line += (f"; Richardson {extrapolated.flutter_speed_mps:.4g} m/s (observed order "
                 f"{extrapolated.observed_order:.2g}): mesh error of the study's value "
                 f"{extrapolated.mesh_error_pct:+.2f} %")
    else:
        finest = meshes.flutter_speed_mps.to_numpy(dtype=float)[-2:]
        line += ("; no Richardson estimate: the changes do not shrink from one refinement to "
                 "the next (no asymptotic range), the two finest differ by "
                 f"{100 * abs(finest[1] / finest[0] - 1):.2f} %")
    lines = [line]
    if len(cores) > 1:
        values = cores.flutter_speed_mps.to_numpy(dtype=float)
        spread = 100 * (np.nanmax(values) / np.nanmin(values) - 1)
        lines.append("vortex core " + ", ".join(
            f"{r.core_fraction:g}: {speed(r.flutter_speed_mps)}" for r in cores.itertuples())
            + f" (spread {spread:.2f} %)")
    return lines


def _optima(study: LoadedStudy, cases: list[Case], finished: dict) -> list[tuple]:
    """``(label, case, outputs)`` of every optimum to check: each sizing run, or the run that
    stands for each point of a Pareto front."""
    by_key = {c.key: c for c in cases}
    if study.spec.analysis.kind == "sizing":
        return [(f"{o['driver']}_{o['geometry']}", c, o) for c in cases
                if (o := finished[c.key].get("outputs") or {}).get("points")]
    optima = []
    for (sweep, point), group in runs_by_point([finished[c.key] for c in cases]).items():
        record = best_run(group)
        if record is not None and (record.get("outputs") or {}).get("points"):
            optima.append((f"{sweep}_{point}", by_key[record["key"]], record["outputs"]))
    return optima


def check_sizing_mesh_convergence(study: LoadedStudy, out: Path, cases: list[Case],
                                  finished: dict, store, workers, scheduler,
                                  on_result) -> list[Path]:
    """Every optimum of a sizing study (each run) or a Pareto study (the run of each front
    point) at its active envelope points (those whose constraint binds; the critical point if
    none does), through the flutter analysis on each refinement of
    ``outputs.convergence_mesh`` and, with ``outputs.convergence_modes``, on that many modes:
    an optimum counts only if it still clears its requirement on a refined model, where another
    active point may become the critical one.  Writes ``sizing_mesh_convergence.csv``: one row
    per optimum, point and lattice (``kind`` refinement, or modes), then a ``richardson`` row
    per optimum and point, with the margin on each."""
    spec = study.spec.outputs.convergence_mesh
    modes = study.spec.outputs.convergence_modes
    analysis = study.spec.analysis
    rows = []
    for run, case, outputs in _optima(study, cases, finished):
        critical = min(outputs["points"], key=lambda p: p["optimum_speed_mps"])
        checked = [p for p in outputs["points"] if p.get("active")] or [critical]
        required = outputs["required_speed_mps"]
        top = analysis.speed_max_mps or 1.5 * required
        settings = {**study.spec.settings.model_dump(mode="json"), "speed_max_mps": top,
                    "speed_min_mps": None, "n_speeds": max(analysis.n_speeds, 40)}
        data = apply_overrides(study.model_data, outputs["overrides"])
        own = study.spec.settings.mesh_refinement
        refinements = sorted(set(spec.refinements if spec else []) | {own})
        for point in checked:
            parameters = {"alpha_deg": point["alpha_deg"], "beta_deg": 0.0,
                          "phi_st_deg": point["phi_st_deg"], "geometry": outputs["geometry"],
                          "linearization": analysis.linearization, "deflections_deg": {}}
            where = {"run": run, "alpha_deg": round(point["alpha_deg"], 9),
                     "phi_st_deg": round(point["phi_st_deg"], 9),
                     "sizing_speed_mps": point["optimum_speed_mps"],
                     "required_speed_mps": required}
            suffix = "" if point is critical else f":point={point['point']}"
            lattices = [("refinement", r, {"mesh_refinement": r},
                         f"{case.key}:optimum:mesh={r:g}{suffix}") for r in refinements]
            if modes:
                lattices.append(("modes", own, {"n_modes": modes},
                                 f"{case.key}:optimum:modes={modes}{suffix}"))
            values = []
            for kind, refinement, change, tag in lattices:
                payload = {"model_data": data, "model_path": study.model_path,
                           "kind": "flutter", "parameters": parameters, "overrides": {},
                           "settings": {**settings, **change}, "index": case.index,
                           "model_hash": study.model_hash, "checkpoint": None,
                           "key": hashlib.sha256(tag.encode()).hexdigest()[:32]}
                if payload["key"] not in finished:
                    run_cases([payload], 1, scheduler, on_result, finished=finished)
                check = finished[payload["key"]]
                speed = (check.get("outputs") or {}).get("flutter_speed_mps")
                if kind == "refinement":
                    values.append((refinement, speed))
                rows.append({**where, "kind": kind, "refinement": refinement,
                             "n_modes": payload["settings"]["n_modes"],
                             "panels": _panels(study, refinement), "flutter_speed_mps": speed,
                             "margin_pct": None if speed is None
                             else 100 * (speed / required - 1),
                             "meets": None if speed is None else bool(speed >= required),
                             "status": check["status"], "observed_order": None})
            limit, order = richardson(*zip(*values)) if len(values) >= 3 else (None, None)
            rows.append({**where, "kind": "richardson", "refinement": math.inf,
                         "n_modes": study.spec.settings.n_modes, "panels": None,
                         "flutter_speed_mps": limit,
                         "margin_pct": None if limit is None else 100 * (limit / required - 1),
                         "meets": None if limit is None else bool(limit >= required),
                         "status": "ok" if limit is not None else "no_asymptotic_range",
                         "observed_order": order})
    if not rows:
        return []
    path = out / "sizing_mesh_convergence.csv"
    pd.DataFrame(rows).to_csv(path, index=False)
    return [path]


def sizing_mesh_lines(table: pd.DataFrame) -> list[str]:
    """One report line per sizing run: its optimum at each active point on every lattice, and
    whether it meets the requirement on all of them (verified) or not."""
    lines = []
    for run, rows in table.groupby("run", sort=False):
        meshes = rows[rows.kind.isin(["refinement", "modes"])]
        required = rows.required_speed_mps.iloc[0]

        def speed(value, margin) -> str:
            return ("no flutter" if pd.isna(value) else f"{value:.4g} m/s ({margin:+.2f} %)")

        parts = []
        for (alpha, phi), point in meshes.groupby(["alpha_deg", "phi_st_deg"], sort=False):
            extrapolated = rows[(rows.kind == "richardson") & (rows.alpha_deg == alpha)
                                & (rows.phi_st_deg == phi)].iloc[0]
            text = (f"alpha {alpha:+g} / phi_st {phi:+g} deg: " + ", ".join(
                (f"x{r.refinement:g}" if r.kind == "refinement" else f"{r.n_modes} modes")
                + f" {speed(r.flutter_speed_mps, r.margin_pct)}" for r in point.itertuples()))
            if pd.notna(extrapolated.flutter_speed_mps):
                text += (f", Richardson {speed(extrapolated.flutter_speed_mps, extrapolated.margin_pct)}"
                         f" (order {extrapolated.observed_order:.2g})")
            parts.append(text)
        failed = meshes[meshes.meets == False]   # noqa: E712 (a column of bools and None)
        verdict = ("verified: meets the requirement on every lattice and basis" if failed.empty
                   else "NOT verified: misses it on " + ", ".join(sorted(
                       {f"x{r.refinement:g}" if r.kind == "refinement" else f"{r.n_modes} modes"
                        for r in failed.itertuples()})))
        lines.append(f"mesh convergence of the {run} optimum at its active points (required "
                     f"{required:.4g} m/s): " + "; ".join(parts) + f" -- {verdict}")
    return lines
