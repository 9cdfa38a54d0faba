"""Convergence checks: a critical speed is only as good as the discretisation under it.

After the cases of a flutter, envelope or sweep study have run, the case with the lowest
flutter speed is run again on a larger modal basis (``outputs.convergence_modes``) and on
refined lattices and other vortex cores (``outputs.convergence_mesh``); the optima of a sizing
or Pareto study are run where each requirement binds or could on the same lattices and basis.
Each re-run is a case of the results store (its key adds what changed), so an interrupted
study does not redo it.  The mesh check fits ``V(h) = V_inf + C h^p`` (``h ~ 1 /
refinement``) through its three finest refinements: Richardson's estimate of the converged
speed with the observed order ``p``.
"""

from __future__ import annotations

import hashlib
import math
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.optimize import brentq

from ..geometry.mesh import mesh_geometry
from ..io.model_file import mesh_variant, model_from_data
from ..io.overrides import apply_overrides
from ..io.study_schema import LoadedStudy
from .base import Case, ReportPage, RunContext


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
               if finished[c.key]["status"] in ("ok", "diverged")
               and finished[c.key]["outputs"].get("flutter_speed_mps") is not None]
    if not flutter:
        return None
    speed, _, case = min(flutter, key=lambda item: item[:2])
    return speed, case


def _variant(context: RunContext, case: Case, change: dict, tag: str) -> dict:
    """The payload of ``case`` with ``change`` in its settings; its key adds ``tag``."""
    payload = context.payload(case)
    payload["settings"] = {**payload["settings"], **change}
    payload["key"] = hashlib.sha256(f"{case.key}:{tag}".encode()).hexdigest()[:32]
    return payload


def _run(context: RunContext, payloads: list[dict]) -> list[dict]:
    """The records of ``payloads``, running those not in the store yet (all at once)."""
    context.run_payloads([p for p in payloads if p["key"] not in context.finished])
    return [context.finished[p["key"]] for p in payloads]


def _where(case: Case) -> dict:
    return {"case": case.index, **{k: v for k, v in case.parameters.items()
                                    if not isinstance(v, (dict, list))}}


def check_critical_case(context: RunContext, cases: list[Case]) -> list[Path]:
    """The checks ``outputs.convergence_modes`` and ``outputs.convergence_mesh`` ask for, on
    the case with the lowest flutter speed of a flutter, envelope or sweep study."""
    outputs = context.study.spec.outputs
    critical = _critical(cases, context.finished)
    if critical is None:
        return []
    files = []
    if outputs.convergence_modes:
        files.append(check_modal_convergence(context, *critical))
    if outputs.convergence_mesh:
        files.append(check_mesh_convergence(context, *critical))
    return files


def check_modal_convergence(context: RunContext, speed: float, case: Case) -> Path:
    """The critical case again on ``outputs.convergence_modes`` modes (the load-dependent
    terms of the full linearisation need more modes than the structure's frequencies
    suggest); writes ``modal_convergence.csv``."""
    study = context.study
    modes = study.spec.outputs.convergence_modes
    check, = _run(context, [_variant(context, case, {"n_modes": modes}, f"modes={modes}")])
    checked = (check.get("outputs") or {}).get("flutter_speed_mps")
    row = {**_where(case), "n_modes": study.spec.settings.n_modes, "flutter_speed_mps": speed,
           "check_modes": modes, "check_speed_mps": checked,
           "change_pct": None if checked is None else 100 * (checked / speed - 1),
           "check_status": check["status"]}
    path = context.out / "modal_convergence.csv"
    pd.DataFrame([row]).to_csv(path, index=False)
    return path


def _study_core(study: LoadedStudy) -> float:
    core = study.spec.settings.vortex_core_fraction
    return study.model.core_fraction if core is None else core


def _panels(study: LoadedStudy, refinement: float) -> int:
    data = mesh_variant(study.model_data, refinement)
    return mesh_geometry(model_from_data(data, study.model_path).geometry).n_panels


def check_mesh_convergence(context: RunContext, speed: float, case: Case) -> Path:
    """The critical case on every refinement and vortex core of ``outputs.convergence_mesh``;
    writes ``mesh_convergence.csv``: one row per run (``kind`` refinement or core, the
    study's own run among them), then a ``richardson`` row with the estimate, its observed
    order and the study value's error against it."""
    study = context.study
    spec = study.spec.outputs.convergence_mesh
    own_refinement = study.spec.settings.mesh_refinement
    own_core = _study_core(study)
    runs = [("refinement", r, own_core, None if r == own_refinement else _variant(
        context, case, {"mesh_refinement": r}, f"mesh={r:g}"))
        for r in sorted(set(spec.refinements) | {own_refinement})]
    runs += [("core", own_refinement, c, None if c == own_core else _variant(
        context, case, {"vortex_core_fraction": c}, f"mesh={own_refinement:g}:core={c:g}"))
        for c in sorted(set(spec.core_fractions) | {own_core})]
    checks = iter(_run(context, [payload for *_, payload in runs if payload is not None]))
    rows = []
    for kind, refinement, core, payload in runs:
        record = context.finished[case.key] if payload is None else next(checks)
        outputs = record.get("outputs") or {}
        value = outputs.get("flutter_speed_mps")
        rows.append({**_where(case), "kind": kind, "refinement": refinement,
                     "panels": _panels(study, refinement), "core_fraction": core,
                     "flutter_speed_mps": value,
                     "flutter_frequency_hz": outputs.get("flutter_frequency_hz"),
                     "critical_mode": outputs.get("critical_mode"),
                     "change_pct": None if value is None else 100 * (value / speed - 1),
                     "status": record["status"], "observed_order": None})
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
    path = context.out / "mesh_convergence.csv"
    pd.DataFrame(rows).to_csv(path, index=False)
    return path


def report_critical_case(page: ReportPage) -> None:
    """The report lines and table of the critical case's checks."""
    modal = page.csv("modal_convergence")
    if modal is not None:
        page.lines.extend(_convergence_lines(modal))
    mesh = page.csv("mesh_convergence")
    if mesh is not None:
        page.lines.extend(mesh_convergence_lines(mesh))
        page.tables.append(("Mesh and vortex-core convergence of the critical case", mesh))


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


# a point with less margin than this on the sizing model is checked too: the sizing model's
# error (0.5-0.8 % measured on the calibrated T-tail) could take it below its requirement
CHECK_BAND = 0.02


def checked_points(points: list[dict], margin) -> list[dict]:
    """The envelope points of an optimum (``points``, each with its ``case``; ``margin``:
    point -> its critical speed over its requirement) that its checks re-analyse: the points
    whose constraint binds, every point with less than :data:`CHECK_BAND` of margin, and per
    requirement (the nominal configuration, each failure case) its critical point, so that
    every requirement is verified where it binds or could."""
    least = {}
    for point in points:
        case = point.get("case", "nominal")
        least[case] = min(least.get(case, math.inf), margin(point))
    return [p for p in points if p.get("active") or margin(p) <= 1.0 + CHECK_BAND
            or margin(p) == least[p.get("case", "nominal")]]


def optimum_checks(context: RunContext, case: Case, outputs: dict) -> list[tuple[dict, list]]:
    """The checks of one optimum (``outputs`` of its sizing run ``case``): per checked
    envelope point (:func:`checked_points`: where each requirement binds or could), its
    columns of ``sizing_mesh_convergence.csv`` and the flutter payloads ``[(kind,
    refinement, payload)]`` on each refinement of ``outputs.convergence_mesh`` and, with
    ``outputs.convergence_modes``, on that many modes (none if neither is asked for)."""
    study = context.study
    spec = study.spec.outputs.convergence_mesh
    modes = study.spec.outputs.convergence_modes
    if (spec is None and modes is None) or not outputs.get("points"):
        return []
    analysis = study.spec.analysis
    planned = []          # (where, [(kind, refinement, payload)])

    def margin(p: dict) -> float:
        return p["optimum_speed_mps"] / p.get("required_speed_mps",
                                              outputs["required_speed_mps"])

    critical = min(outputs["points"], key=margin)
    checked = checked_points(outputs["points"], margin)
    top = analysis.speed_max_mps or 1.5 * outputs["required_speed_mps"]
    count = max(analysis.n_speeds, 40)
    dive = getattr(analysis, "target_speed_mps", None)
    damped = getattr(analysis, "damping_margin", None) is not None and dive is not None
    if damped:
        # V_D on the grid (its top raised to the next multiple): the damping margin is
        # verified on the V-g table up to V_D, where the critical branch is least damped
        top = dive * count / max(math.floor(count * dive / top), 1)
    settings = {**study.spec.settings.model_dump(mode="json"), "speed_max_mps": top,
                "speed_min_mps": None, "n_speeds": count}
    own = study.spec.settings.mesh_refinement
    refinements = sorted(set(spec.refinements if spec else []) | {own})
    for point in checked:
        # the design, in the point's failure case if it is one
        data = apply_overrides(study.model_data, {**outputs["overrides"],
                                                  **point.get("case_changes", {})})
        required = point.get("required_speed_mps", outputs["required_speed_mps"])
        # a deformed sweep strides over well-damped speeds (each costs an equilibrium): where
        # the margin is verified (the nominal configuration), every grid speed up to V_D
        nominal = point.get("case", "nominal") == "nominal"
        dense = {"dense_sweep_to_mps": dive} if damped and nominal else {}
        parameters = {"alpha_deg": point["alpha_deg"], "beta_deg": 0.0,
                      "phi_st_deg": point["phi_st_deg"], "geometry": outputs["geometry"],
                      "linearization": analysis.linearization, "deflections_deg": {}}
        where = {"point": point["point"],
                 **({"case": point["case"]} if "case" in point else {}),
                 "alpha_deg": round(point["alpha_deg"], 9),
                 "phi_st_deg": round(point["phi_st_deg"], 9),
                 "sizing_speed_mps": point["optimum_speed_mps"],
                 "required_speed_mps": required}
        suffix = "" if point is critical else f":point={point['point']}"
        lattices = [("refinement", r, {"mesh_refinement": r},
                     f"{case.key}:optimum:mesh={r:g}{suffix}") for r in refinements]
        if modes:
            lattices.append(("modes", own, {"n_modes": modes},
                             f"{case.key}:optimum:modes={modes}{suffix}"))
        planned.append((where, [(kind, refinement, {
            "model_data": data, "model_path": study.model_path, "kind": "flutter",
            "parameters": parameters, "overrides": {},
            "settings": {**settings, **dense, **change},
            "index": case.index, "model_hash": study.model_hash, "checkpoint": None,
            "key": hashlib.sha256(tag.encode()).hexdigest()[:32]})
            for kind, refinement, change, tag in lattices]))
    return planned


def optimum_check_payloads(context: RunContext, case: Case, record: dict) -> list[dict]:
    """The flutter payloads of :func:`optimum_checks` for the finished run ``record``: what
    a sizing run hands the executor as it finishes, so the checks of one optimum run while
    the other runs go on."""
    return [payload for _, runs in optimum_checks(context, case, record.get("outputs") or {})
            for *_, payload in runs]


def requirement_corrections(context: RunContext, case: Case, outputs: dict,
                            lookup=None) -> dict[str, float] | None:
    """The corrections a sizing run's optimum needs (``outputs`` of run ``case``): at every
    checked point where the flutter analysis on a refined lattice or the larger basis finds
    the critical speed below the requirement, the factor on that point's required speed in
    the sizing's constraints (times the run's own factor) that makes the converged speed
    meet it, ``V_req / V_converged`` with 0.1 % to spare -- the error of the sizing's model,
    measured on the converged one.  Empty when the optimum is verified (or nothing is
    checked).  Runs the checks not in the store yet; with ``lookup`` (check key -> record or
    None) it runs nothing and returns None while a check has not finished."""
    planned = optimum_checks(context, case, outputs)
    payloads = [payload for _, runs in planned for *_, payload in runs]
    if lookup is None:
        records = iter(_run(context, payloads))
    else:
        found = [lookup(payload["key"]) for payload in payloads]
        if any(record is None for record in found):
            return None
        records = iter(found)
    own = outputs.get("corrections") or {}
    corrections = {}
    for where, runs in planned:
        speeds = [(next(records).get("outputs") or {}).get("flutter_speed_mps") for _ in runs]
        worst = min((v for v in speeds if v is not None), default=None)
        required = where["required_speed_mps"]
        if worst is not None and worst < required:
            point = str(where["point"])
            corrections[point] = own.get(point, 1.0) * required / worst * (1.0 + 1e-3)
    return {**own, **corrections} if corrections else {}


def check_optima(context: RunContext, optima: list[tuple[str, Case, dict]]) -> list[Path]:
    """Every optimum ``(label, case, outputs)`` of a sizing study (each run) or a Pareto study
    (the run of each front point) at its :func:`checked_points` (per requirement, where it
    binds or could), through the flutter analysis on each refinement of
    ``outputs.convergence_mesh`` and, with ``outputs.convergence_modes``, on that many modes:
    an optimum counts only if it still clears its requirements on a refined model, where
    another point may become the critical one.  Writes ``sizing_mesh_convergence.csv``:
    one row per optimum, point and lattice (``kind`` refinement, or modes), then a
    ``richardson`` row per optimum and point, with the margin on each.  Checks already run
    (handed on as each run finished) are taken from the store."""
    study = context.study
    planned = [({"run": run, **where}, runs) for run, case, outputs in optima
               for where, runs in optimum_checks(context, case, outputs)]
    checks = iter(_run(context, [payload for _, runs in planned for *_, payload in runs]))
    # a sizing's damping margin, verified on each check of a nominal point too: the lowest
    # damping ratio of the check's V-g table up to V_D (every grid speed up to V_D, V_D on
    # the grid; a deformed check strides above it only)
    analysis = study.spec.analysis
    damping = getattr(analysis, "damping_margin", None)
    dive = getattr(analysis, "target_speed_mps", None)
    rows = []
    for where, runs in planned:
        required = where["required_speed_mps"]
        values = []
        for kind, refinement, payload in runs:
            check = next(checks)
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
            if damping is not None and dive is not None and \
                    where.get("case", "nominal") == "nominal":
                lowest = lowest_damping(check.get("outputs") or {}, dive)
                rows[-1].update({"required_damping": damping, "lowest_damping": lowest,
                                 "meets_damping": None if lowest is None
                                 else bool(lowest >= damping * (1.0 - 1e-4))})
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
    path = context.out / "sizing_mesh_convergence.csv"
    pd.DataFrame(rows).to_csv(path, index=False)
    return [path]


def lowest_damping(outputs: dict, up_to: float) -> float | None:
    """The lowest damping ratio of the oscillatory branches in a flutter case's V-g table
    (``outputs["vg"]``) at its speeds up to ``up_to`` [m/s]; None without such rows."""
    table = pd.DataFrame(outputs.get("vg") or {})
    if not len(table):
        return None
    rows = table[(table.speed_mps <= up_to * (1.0 + 1e-9)) & (table.frequency_hz > 1e-3)]
    return float(rows.damping_ratio.min()) if len(rows) else None


def verified_runs(out: Path) -> dict[str, bool]:
    """Per checked run of ``sizing_mesh_convergence.csv`` in ``out``: whether its optimum
    meets its requirement at every checked point on every lattice and basis (a check that
    finds no flutter below its top speed meets it), its damping margin too where the study
    asks for one."""
    path = out / "sizing_mesh_convergence.csv"
    if not path.exists():
        return {}
    table = pd.read_csv(path)
    meshes = table[table.kind.isin(["refinement", "modes"])]
    damped = meshes.get("meets_damping", pd.Series(None, index=meshes.index))
    return {str(run): not (rows.meets == False).any()   # noqa: E712 (bools and None)
            and not (damped[rows.index] == False).any()   # noqa: E712
            for run, rows in meshes.groupby("run", sort=False)}


def report_optima(page: ReportPage) -> None:
    """The report lines and table of the optima's checks."""
    table = page.csv("sizing_mesh_convergence")
    if table is not None:
        page.lines.extend(sizing_mesh_lines(table))
        page.tables.append(("Each optimum at its critical point on refined lattices", table))


def sizing_mesh_lines(table: pd.DataFrame) -> list[str]:
    """One report line per sizing run: its optimum at each checked point on every lattice, and
    whether it meets the requirement on all of them (verified) or not."""
    lines = []
    for run, rows in table.groupby("run", sort=False):
        meshes = rows[rows.kind.isin(["refinement", "modes"])]
        required = rows.required_speed_mps.iloc[0]

        def speed(value, margin) -> str:
            return ("no flutter" if pd.isna(value) else f"{value:.4g} m/s ({margin:+.2f} %)")

        parts = []
        # a failure case's points are its own, with its own requirement
        cases = "case" in rows and rows.case.notna().any()
        keys = ["case", "alpha_deg", "phi_st_deg"] if cases else ["alpha_deg", "phi_st_deg"]
        for where, point in meshes.groupby(keys, sort=False):
            *case, alpha, phi = where
            same = (rows.alpha_deg == alpha) & (rows.phi_st_deg == phi)
            if cases:
                same &= rows.case == case[0]
            extrapolated = rows[(rows.kind == "richardson") & same].iloc[0]
            text = ((f"{case[0]} (required {point.required_speed_mps.iloc[0]:.4g} m/s), "
                     if cases else "") + f"alpha {alpha:+g} / phi_st {phi:+g} deg: " + ", ".join(
                (f"x{r.refinement:g}" if r.kind == "refinement" else f"{r.n_modes} modes")
                + f" {speed(r.flutter_speed_mps, r.margin_pct)}" for r in point.itertuples()))
            if pd.notna(extrapolated.flutter_speed_mps):
                text += (f", Richardson {speed(extrapolated.flutter_speed_mps, extrapolated.margin_pct)}"
                         f" (order {extrapolated.observed_order:.2g})")
            parts.append(text)
        failed = meshes[meshes.meets == False]   # noqa: E712 (a column of bools and None)
        if "meets_damping" in meshes:
            failed = pd.concat([failed, meshes[meshes.meets_damping == False]])  # noqa: E712
            lowest = meshes.lowest_damping.min()
            if pd.notna(lowest):
                parts.append(f"lowest damping ratio up to V_D {lowest:.4g} (required "
                             f"{meshes.required_damping.dropna().iloc[0]:.4g})")
        verdict = ("verified: meets the requirement on every lattice and basis" if failed.empty
                   else "NOT verified: misses it on " + ", ".join(sorted(
                       {f"x{r.refinement:g}" if r.kind == "refinement" else f"{r.n_modes} modes"
                        for r in failed.itertuples()})))
        lines.append(f"mesh convergence of the {run} optimum where its requirements bind or "
                     "could" + ("" if cases else f" (required {required:.4g} m/s)") + ": "
                     + "; ".join(parts) + f" -- {verdict}")
    return lines
