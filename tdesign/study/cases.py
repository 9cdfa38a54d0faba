"""The cases of a study and the evaluation of one case.

Cases are independent: each carries everything it needs (the model data with its overrides,
the kind, its parameters and the solver settings) so that any process -- a local worker or a
Dask worker on another machine -- can evaluate it.  ``evaluate_case`` never raises: a numerical
outcome (no flutter, divergence) or a failure is a status in its result.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .. import __version__
from .study_file import LoadedStudy


@dataclass(frozen=True)
class Case:
    """One independent evaluation of a study.

    Attributes
    ----------
    index : position in the study.
    kind : ``aero``, ``modes``, ``static`` or ``flutter``.
    parameters : the case's own inputs (angles in degrees, geometry, linearisation, speed).
    overrides : model parameters set for this case (sweeps), by parameter path.
    key : hash of everything the result depends on (inputs, model, settings, version).
    """

    index: int
    kind: str
    parameters: dict
    overrides: dict = field(default_factory=dict)
    key: str = ""


def _key(study: LoadedStudy, kind: str, parameters: dict, overrides: dict) -> str:
    payload = {"kind": kind, "parameters": parameters, "overrides": overrides,
               "model": study.model_hash,
               "settings": study.spec.settings.model_dump(mode="json"), "version": __version__}
    return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()[:32]


def _latin_hypercube(parameters, samples: int, seed: int) -> list[dict]:
    from scipy.stats import qmc

    unit = qmc.LatinHypercube(d=len(parameters), seed=seed).random(samples)
    lows = np.array([p.min for p in parameters])
    highs = np.array([p.max for p in parameters])
    points = qmc.scale(unit, lows, highs)
    return [{p.path: float(v) for p, v in zip(parameters, row)} for row in points]


def make_cases(study: LoadedStudy) -> list[Case]:
    """Every case of the study, in a fixed order."""
    analysis = study.spec.analysis
    raw: list[tuple[str, dict, dict]] = []
    if analysis.kind == "aero":
        for beta in analysis.beta_deg:
            for alpha in analysis.alpha_deg:
                raw.append(("aero", {"alpha_deg": alpha, "beta_deg": beta,
                                     "speed_mps": analysis.speed_mps,
                                     "density_kgpm3": analysis.density_kgpm3,
                                     "deflections_deg": dict(analysis.deflections_deg)}, {}))
    elif analysis.kind == "modes":
        raw.append(("modes", {"count": analysis.count, "phi_st_deg": analysis.phi_st_deg}, {}))
    elif analysis.kind == "static":
        for speed in analysis.speed_mps:
            raw.append(("static", {"speed_mps": speed, "alpha_deg": analysis.alpha_deg,
                                   "beta_deg": analysis.beta_deg,
                                   "phi_st_deg": analysis.phi_st_deg, "method": analysis.method,
                                   "deflections_deg": dict(analysis.deflections_deg)}, {}))
    elif analysis.kind == "flutter":
        raw.append(("flutter", {"alpha_deg": analysis.alpha_deg, "beta_deg": analysis.beta_deg,
                                "phi_st_deg": analysis.phi_st_deg,
                                "geometry": analysis.geometry,
                                "linearization": analysis.linearization,
                                "deflections_deg": dict(analysis.deflections_deg)}, {}))
    elif analysis.kind == "envelope":
        if analysis.layout == "grid":
            points = [(a, p) for p in analysis.phi_st_deg for a in analysis.alpha_deg]
        else:
            points = [(a, analysis.phi_st_ref_deg) for a in analysis.alpha_deg]
            points += [(analysis.alpha_ref_deg, p) for p in analysis.phi_st_deg
                       if (analysis.alpha_ref_deg, p) not in points]
        for geometry in analysis.geometry:
            for linearization in analysis.linearization:
                for alpha, phi in points:
                    raw.append(("flutter", {"alpha_deg": alpha, "beta_deg": analysis.beta_deg,
                                            "phi_st_deg": phi, "geometry": geometry,
                                            "linearization": linearization,
                                            "deflections_deg": {}}, {}))
    elif analysis.kind == "calibration":
        raw.append(("calibration", analysis.model_dump(mode="json"), {}))
    elif analysis.kind == "sizing":
        spec = analysis.model_dump(mode="json")
        for driver in analysis.drivers:
            raw.append(("sizing", {"driver": driver, "geometry": "initial", "sizing": spec},
                        {}))
        for driver in analysis.deformed_drivers:
            # the run it warm-starts from is named, not its design: keys are known up front
            source = None if analysis.deformed_start == "baseline" else (
                driver if driver in analysis.drivers else analysis.drivers[0])
            raw.append(("sizing", {"driver": driver, "geometry": "deformed", "sizing": spec,
                                   "start_from": source}, {}))
    elif analysis.kind == "pareto":
        from .pareto import chain_points

        return [pareto_case(study, point, index)
                for index, point in enumerate(chain_points(analysis.model_dump(mode="json")))]
    elif analysis.kind == "sweep":
        if analysis.design == "full_factorial":
            grids = [[(p.path, v) for v in p.values] for p in analysis.parameters]
            samples = [dict(combination) for combination in itertools.product(*grids)]
        else:
            samples = _latin_hypercube(analysis.parameters, analysis.samples, analysis.seed)
        for sample in samples:
            for phi in analysis.phi_st_deg:
                for alpha in analysis.alpha_deg:
                    raw.append(("flutter", {"alpha_deg": alpha, "beta_deg": 0.0,
                                            "phi_st_deg": phi, "geometry": analysis.geometry,
                                            "linearization": analysis.linearization,
                                            "deflections_deg": {}}, sample))
    return [Case(index=i, kind=kind, parameters=parameters, overrides=overrides,
                 key=_key(study, kind, parameters, overrides))
            for i, (kind, parameters, overrides) in enumerate(raw)]


def pareto_case(study: LoadedStudy, point, index: int) -> Case:
    """The case of one front point (a :class:`~.pareto.FrontPoint`) of a Pareto study; its
    key names the run it warm-starts from, not that run's design, so it is known before."""
    from .pareto import point_spec

    spec = study.spec.analysis.model_dump(mode="json")
    parameters = {"sweep": point.sweep, "point": point.point, "epsilon": point.epsilon,
                  "round": point.round, "warm_start": None if point.warm_start is None else
                  list(point.warm_start), "driver": spec["driver"], "geometry": spec["geometry"],
                  "sizing": point_spec(spec, point)}
    return Case(index=index, kind="pareto", parameters=parameters,
                key=_key(study, "pareto", parameters, {}))


def case_payload(study: LoadedStudy, case: Case, checkpoint_dir: str | None = None) -> dict:
    """Everything a worker needs to evaluate ``case`` (plain, picklable data).

    ``checkpoint_dir``: where a long case (sizing) logs its progress for a resume.
    """
    return {"model_data": study.model_data, "model_path": study.model_path,
            "kind": case.kind, "parameters": case.parameters, "overrides": case.overrides,
            "settings": study.spec.settings.model_dump(mode="json"), "key": case.key,
            "index": case.index, "model_hash": study.model_hash,
            "checkpoint": None if checkpoint_dir is None else
            str(Path(checkpoint_dir) / f"{case.key}.evaluations.jsonl")}


def _flutter(model, parameters: dict, settings: dict) -> dict:
    from ..aeroelastic.analysis import FlutterSettings, condition_from_degrees, flutter_analysis

    model = model.with_setting(np.radians(parameters["phi_st_deg"]))
    condition = condition_from_degrees(parameters["alpha_deg"], parameters["beta_deg"],
                                       parameters.get("deflections_deg") or {})
    result = flutter_analysis(model, condition, FlutterSettings(
        speed_max=settings["speed_max_mps"], speed_min=settings["speed_min_mps"],
        n_speeds=settings["n_speeds"], n_modes=settings["n_modes"], damping=settings["damping"],
        density=settings["density_kgpm3"], linearization=parameters["linearization"],
        deformed=parameters["geometry"] == "deformed", tolerance=settings["tolerance"]))
    output = result.to_dict()
    output["vg"] = result.table.to_dict(orient="list")
    if result.flutter_speed is None and result.divergence_speed is None:
        status = "no_flutter"
    elif result.divergence_speed is not None and (result.flutter_speed is None
                                                  or result.divergence_speed
                                                  < result.flutter_speed):
        status = "diverged"
    else:
        status = "ok"
    return {"status": status, "message": result.message, "outputs": output}


def _modes(model, parameters: dict) -> dict:
    from ..structure.modes import mass_breakdown, modal_analysis

    structure = model.with_setting(np.radians(parameters["phi_st_deg"])).structure
    result = modal_analysis(structure, parameters["count"])
    result.check_restrained()
    breakdown = mass_breakdown(result.assembly)
    return {"status": "ok", "message": f"{len(result.omega)} modes",
            "outputs": {"modes": result.to_dataframe().to_dict(orient="records"),
                        "total_mass_kg": float(breakdown.total_kg.sum()),
                        "mass_breakdown": breakdown.to_dict(orient="records")}}


def _static(model, parameters: dict, settings: dict) -> dict:
    from ..aeroelastic.analysis import condition_from_degrees
    from ..aeroelastic.static import static_equilibrium, static_equilibrium_full
    from ..structure.assembly import assemble
    from ..structure.modes import modal_analysis

    model = model.with_setting(np.radians(parameters["phi_st_deg"]))
    condition = condition_from_degrees(parameters["alpha_deg"], parameters["beta_deg"],
                                       parameters.get("deflections_deg") or {},
                                       parameters["speed_mps"], settings["density_kgpm3"])
    assembly = assemble(model.structure)
    if parameters["method"] == "full":
        result = static_equilibrium_full(model, condition, assembly)
    else:
        result = static_equilibrium(model, condition, modal_analysis(assembly,
                                                                     settings["n_modes"]))
    output = result.to_dict()
    output["section_rotations"] = result.section_rotations().to_dict(orient="list")
    return {"status": "ok" if result.converged else "diverged", "message": result.message,
            "outputs": output}


def _aero(model, parameters: dict) -> dict:
    from ..aero.analysis import steady_analysis
    from ..aeroelastic.analysis import condition_from_degrees

    condition = condition_from_degrees(parameters["alpha_deg"], parameters["beta_deg"],
                                       parameters.get("deflections_deg") or {},
                                       parameters["speed_mps"], parameters["density_kgpm3"])
    _, loads = steady_analysis(model.geometry, condition, model.core_fraction)
    return {"status": "ok", "message": "steady solution", "outputs": loads.to_dict()}


LABEL_MISMATCH = 1.0     # residual added when a target gets a mode of another description


def _match(modes, targets: list[dict]) -> list[tuple[dict, float | None, str | None, float]]:
    """Pair targets with distinct modes of the right symmetry (an assignment problem).

    The cost of a pair is the log frequency error plus a content mismatch: ``LABEL_MISMATCH``
    times how far the share of the mode's energy in the target's description falls short of
    the largest share of any other description (zero when the mode is labelled as the target
    wants).  A target takes the nearest mode of its own kind and falls back to another mode of
    its symmetry only when none of its kind is near; the shares vary smoothly with the
    parameters, so the residual does too while modes reorder and trade content.  Returns
    (target, frequency, description, mismatch) per target.
    """
    from scipy.optimize import linear_sum_assignment

    frequencies = np.asarray(modes.frequencies_hz)
    shares = modes.energy_shares
    mismatch = np.zeros((len(targets), len(frequencies)))
    for i, target in enumerate(targets):
        own = modes.share(target["description"])
        others = np.max([value for name, value in shares.items()
                         if name != target["description"]], axis=0, initial=0.0)
        mismatch[i] = LABEL_MISMATCH * np.clip(others - own, 0.0, None)
    cost = np.full((len(targets), len(frequencies)), 1e6)
    for i, target in enumerate(targets):
        for j, (f, label) in enumerate(zip(frequencies, modes.labels)):
            if target["symmetry"] not in ("any", label.symmetry) or f <= 0:
                continue
            cost[i, j] = abs(np.log(f / target["frequency_hz"])) + mismatch[i, j]
    rows, columns = linear_sum_assignment(cost)
    chosen = dict(zip(rows, columns))
    pairs = []
    for i, target in enumerate(targets):
        j = chosen.get(i)
        if j is None or cost[i, j] >= 1e6:
            pairs.append((target, None, None, LABEL_MISMATCH))
        else:
            pairs.append((target, float(frequencies[j]), modes.labels[j].description,
                          float(mismatch[i, j])))
    return pairs


def _calibrate(data: dict, source: str, spec: dict, settings: dict) -> dict:
    from scipy.optimize import least_squares

    from ..aeroelastic.analysis import condition_from_degrees
    from ..aeroelastic.static import static_equilibrium
    from ..structure.assembly import assemble
    from ..structure.modes import modal_analysis
    from .model_file import model_from_data
    from .overrides import apply_overrides, read_value

    paths = [p["path"] for p in spec["parameters"]]
    start = np.log([float(read_value(data, path)) for path in paths])
    lower = np.log([p["min"] for p in spec["parameters"]])
    upper = np.log([p["max"] for p in spec["parameters"]])
    start = np.clip(start, lower + 1e-12, upper - 1e-12)
    static = spec.get("static")
    history: list[float] = []

    # Targets measured on another configuration (a free hinge, Table 3) are matched on the
    # spectrum of that configuration, one modal analysis per configuration.
    configurations: dict[str, dict] = {}
    for target in spec["frequencies"]:
        configurations.setdefault(json.dumps(target.get("configuration") or {}, sort_keys=True),
                                  target.get("configuration") or {})

    def evaluate(log_values: np.ndarray):
        values = {path: float(v) for path, v in zip(paths, np.exp(log_values))}
        changed = apply_overrides(data, values)
        model = model_from_data(changed, source).aeroelastic()
        found = {}
        for key, configuration in configurations.items():
            structure = (model_from_data(apply_overrides(changed, configuration), source)
                         .aeroelastic().structure if configuration else model.structure)
            group = [t for t in spec["frequencies"] if json.dumps(
                t.get("configuration") or {}, sort_keys=True) == key]
            found.update({id(t): pair for t, pair in zip(group, _match(
                modal_analysis(assemble(structure), spec["n_modes"]), group))})
        pairs = [found[id(t)] for t in spec["frequencies"]]
        # The frequency error and the content mismatch are separate residuals: added into
        # one, a low frequency could cancel a wrong mode shape.
        residual = [value for t, f, label, mismatch in pairs for value in (
            np.log(10.0) if f is None else np.log(f / t["frequency_hz"]), mismatch)]
        deflection = None
        if static:
            at = model.with_setting(np.radians(static["phi_st_deg"]))
            structure_modes = modal_analysis(assemble(at.structure), settings["n_modes"])
            result = static_equilibrium(at, condition_from_degrees(
                static["alpha_deg"], 0.0, {}, static["speed_mps"], settings["density_kgpm3"]),
                structure_modes)
            tips = result.tip_displacements().set_index("surface")
            deflection = float(tips.loc[static["surface"], static["component"]])
            ratio = max(deflection / static["target_m"], 1e-6) if result.converged else 1e-6
            residual.append(static["weight"] * np.log(ratio))
        return np.array(residual), values, pairs, deflection

    def residuals(log_values: np.ndarray) -> np.ndarray:
        residual = evaluate(log_values)[0]
        history.append(float(np.sqrt(np.mean(residual**2))))
        return residual

    solution = least_squares(residuals, start, bounds=(lower, upper), x_scale=1.0,
                             max_nfev=spec["max_evaluations"], diff_step=1e-4)
    residual, values, pairs, deflection = evaluate(solution.x)
    table = [{"symmetry": t["symmetry"], "description": t["description"],
              "target_hz": t["frequency_hz"], "computed_hz": f, "computed_description": label,
              "error_pct": None if f is None else 100 * (f / t["frequency_hz"] - 1)}
             for t, f, label, _ in pairs]
    worst = max((abs(row["error_pct"]) for row in table if row["error_pct"] is not None),
                default=float("inf"))
    unmatched = sum(row["computed_hz"] is None or row["computed_description"]
                    != row["description"] for row in table)
    outputs = {"parameters": values, "frequencies": table, "worst_error_pct": worst,
               "unmatched": unmatched, "evaluations": int(solution.nfev),
               "rms_log_error": history[-1] if history else None, "history": history,
               "optimizer_message": solution.message}
    if static:
        outputs["static"] = {"computed_m": deflection, "target_m": static["target_m"],
                             "error_pct": None if deflection is None else
                             100 * (deflection / static["target_m"] - 1)}
    message = (f"worst frequency error {worst:.2f} % after {solution.nfev} evaluations"
               + (f", {unmatched} targets matched to a mode of another description or none"
                  if unmatched else ""))
    return {"status": "ok" if unmatched == 0 else "diverged", "message": message,
            "outputs": outputs}


def evaluate_case(payload: dict) -> dict:
    """Evaluate one case; returns a record with ``status``, ``message``, ``outputs``.

    BLAS runs single-threaded here, so a case gives bit-identical results in any process
    (local worker or Dask worker) whatever the machine's thread settings.
    """
    from threadpoolctl import threadpool_limits

    from ..errors import TdesignError
    from .model_file import model_from_data
    from .overrides import apply_overrides

    start = time.perf_counter()
    try:
        with threadpool_limits(limits=1, user_api="blas"):
            data = apply_overrides(payload["model_data"], payload["overrides"])
            loaded = model_from_data(data, payload["model_path"])
            kind, parameters, settings = payload["kind"], payload["parameters"], payload[
                "settings"]
            if kind == "aero":
                record = _aero(loaded, parameters)
            elif kind == "calibration":
                record = _calibrate(data, payload["model_path"], parameters, settings)
            elif kind in ("sizing", "pareto"):
                from .sizing import run_sizing

                record = run_sizing(data, payload["model_path"], parameters["sizing"],
                                    {**parameters, "start": payload.get("start")}, settings,
                                    payload.get("checkpoint"))
            else:
                model = loaded.aeroelastic()
                if kind == "modes":
                    record = _modes(model, parameters)
                elif kind == "static":
                    record = _static(model, parameters, settings)
                else:
                    record = _flutter(model, parameters, settings)
    except TdesignError as error:
        record = {"status": "error", "message": str(error), "outputs": {}}
    except Exception as error:   # a solver failure is recorded, and the study carries on
        record = {"status": "error", "message": f"{type(error).__name__}: {error}",
                  "outputs": {}}
    record.update({"key": payload["key"], "index": payload["index"],
                   "inputs": {"kind": payload["kind"], "parameters": payload["parameters"],
                              "overrides": payload["overrides"],
                              "settings": payload["settings"]},
                   "model_hash": payload.get("model_hash"), "tdesign_version": __version__,
                   "seconds": time.perf_counter() - start})
    return record
