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

    ``checkpoint_dir``: where a long case (sizing, calibration) logs its progress for a
    resume.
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
        deformed=parameters["geometry"] == "deformed", tolerance=settings["tolerance"],
        symmetry=settings.get("symmetry", "all")))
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


def evaluate_case(payload: dict) -> dict:
    """Evaluate one case; returns a record with ``status``, ``message``, ``outputs``.

    BLAS runs single-threaded here, so a case gives bit-identical results in any process
    (local worker or Dask worker) whatever the machine's thread settings.
    """
    from threadpoolctl import threadpool_limits

    from ..errors import TdesignError
    from .model_file import mesh_variant, model_from_data
    from .overrides import apply_overrides

    start = time.perf_counter()
    try:
        with threadpool_limits(limits=1, user_api="blas"):
            kind, parameters, settings = payload["kind"], payload["parameters"], payload[
                "settings"]
            data = mesh_variant(apply_overrides(payload["model_data"], payload["overrides"]),
                                settings.get("mesh_refinement", 1.0),
                                settings.get("vortex_core_fraction"))
            loaded = model_from_data(data, payload["model_path"])
            if kind == "aero":
                record = _aero(loaded, parameters)
            elif kind == "calibration":
                from .calibration import calibrate

                record = calibrate(data, payload["model_path"], parameters, settings,
                                   payload.get("checkpoint"))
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
