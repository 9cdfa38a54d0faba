"""Sizing studies: design variables named by parameter paths, one case per driver and geometry.

A design variable is one number that sets one or several fields of the model file (``path`` or
``paths``: linked fields share the value; a mirrored unit is one field for both halves), or a
factor on explicit spar sections through a scaling law (``section_scale`` with ``law``).  The
fields a sizing variable may set are those whose effect on K, M and the mass is known in
closed form:

    structure.units.<unit>.spar.width_m | height_m             (a rectangular spar)
    structure.units.<unit>.spar[<i>].width_m | height_m        (one segment of a spar)
    structure.hinges.<control>.attachments[<i>].actuator_stiffness_nmprad
    structure.units.<unit>.balance_masses[<i>].mass_kg | arm_m
    structure.units.<unit>.rigid_sections[<i>].mass_kg         (ballast at its CG)
    structure.units.<unit>.rigid_sections[<i>].cg_offset_m[<k>] (where the ballast sits)

The evaluations of a run are appended to a log in the results store as they are made, so an
interrupted run replays them instead of recomputing (the drivers are deterministic).
"""

from __future__ import annotations

from collections.abc import MutableMapping
from dataclasses import replace

import numpy as np

from ..design.drivers import ACTIVE, DriverSettings, run_driver
from ..coupling.model import AeroelasticModel
from ..design.parameters import (SCALING_LAWS, ActuatorStiffness, BalanceMassValue,
                                 DesignParameter, RigidSectionValue, SparDimension,
                                 apply_parameter)
from ..design.problem import DesignCase, EnvelopePoint, SizingProblem, SizingSettings
from ..errors import InputError
from ..io.model_file import model_from_data
from ..io.model_paths import (SECTION_PROPERTIES, NotAModelField, model_parameter,
                              model_parameters, section_paths, section_scale)
from ..io.overrides import OverrideError, apply_overrides, read_value
from ..io.study_schema import UnsteadySpec
from ..structure.assembly import assemble
from ..structure.modes import mass_breakdown
from .sizing_schema import DesignVariableSpec

SIZING_FIELDS = ("structure.units.<unit>.spar.width_m / height_m",
                 "structure.units.<unit>.spar[<i>].width_m / height_m",
                 "structure.hinges.<control>.attachments[<i>].actuator_stiffness_nmprad",
                 "structure.units.<unit>.balance_masses[<i>].mass_kg / arm_m",
                 "structure.units.<unit>.rigid_sections[<i>].mass_kg / cg_offset_m[<k>]",
                 "a scaling law on explicit sections (section_scale)")


def design_parameter(data: dict, path: str, families: dict) -> DesignParameter:
    """The structural parameter a sizing path sets (an :class:`OverrideError` otherwise): a
    model field whose effect on K, M and the mass is known in closed form."""
    try:
        parameter = model_parameter(data, path, families)
    except NotAModelField:
        parameter = None
    ballast = isinstance(parameter, RigidSectionValue) and parameter.quantity in (
        "mass", "cg_offset")
    if not ballast and not isinstance(parameter, (SparDimension, ActuatorStiffness,
                                                  BalanceMassValue)):
        raise OverrideError(path, f"{path} is not a sizing variable; a sizing variable must "
                            f"be one of: {'; '.join(SIZING_FIELDS)}")
    return parameter


def variable_paths(variable) -> list[str]:
    """The model-file paths a variable names (for a scaling law: its spar sections)."""
    return list(variable.section_scale or variable.paths or [variable.path])


def variable_name(variable) -> str:
    return variable.name or variable_paths(variable)[0]


def resolve_variables(data: dict, variables, families: dict):
    """(parameters, lower, upper, initial) of the study's variables on model ``data``."""
    parameters, lower, upper, initial = [], [], [], []
    for variable in variables:
        parameters.append(variable_parameter(data, variable, families))
        start = variable_start(data, variable)
        lower.append(variable.min)
        upper.append(variable.max)
        initial.append(start)
    return tuple(parameters), np.array(lower), np.array(upper), np.array(initial)


def _link(kinds: list[DesignParameter], path: str) -> DesignParameter:
    """One parameter for linked paths of the same kind (their units or controls united)."""
    first = kinds[0]
    if len(kinds) == 1:
        return first
    if any(type(k) is not type(first) for k in kinds):
        raise OverrideError(path, "linked paths must set fields of the same kind")
    if isinstance(first, ActuatorStiffness):
        if any(k.node != first.node for k in kinds):
            raise OverrideError(path, "linked actuators must sit at the same node")
        return ActuatorStiffness(sum((k.controls for k in kinds), ()), first.node)
    if isinstance(first, BalanceMassValue):
        if any((k.node, k.quantity) != (first.node, first.quantity) for k in kinds):
            raise OverrideError(path, "linked balance masses must be the same quantity at the "
                                "same node")
        return BalanceMassValue(sum((k.units for k in kinds), ()), first.node, first.quantity)
    if isinstance(first, RigidSectionValue):
        if any((k.index, k.quantity, k.component) != (first.index, first.quantity,
                                                      first.component) for k in kinds):
            raise OverrideError(path, "linked ballasts must be the same quantity of the same "
                                "rigid section of their units")
        return RigidSectionValue(
            sum((k.units for k in kinds), ()), first.index, first.quantity, first.component,
            sum((k.signs or (1.0,) * len(k.units) for k in kinds), ()),
            sum((k.frames for k in kinds), ()))
    if any((k.dimension, k.elements) != (first.dimension, first.elements) for k in kinds):
        raise OverrideError(path, "linked spar fields must be the same dimension of the same "
                            "elements")
    return SparDimension(sum((k.units for k in kinds), ()), first.dimension, first.elements)


def variable_start(data: dict, variable) -> float:
    """Where a variable starts: its ``initial``, else the model's value (1 for a factor)."""
    if variable.initial is not None:
        return float(variable.initial)
    return 1.0 if variable.section_scale else float(
        read_value(data, variable_paths(variable)[0]))


def variable_parameter(data: dict, variable, families: dict) -> DesignParameter:
    """The typed parameter of one study variable on model ``data``."""
    if variable.section_scale:
        return section_scale(data, variable.section_scale, variable.law, families)
    paths = variable_paths(variable)
    return _link([design_parameter(data, path, families) for path in paths], paths[0])


def design_overrides(data: dict, variables, values) -> dict[str, float]:
    """{path: value} that puts design ``values`` into model file ``data``: a scaling law's
    factor as the six properties of each of its sections."""
    changes: dict[str, float] = {}
    for variable, value in zip(variables, values):
        if not variable.section_scale:
            changes.update({path: float(value) for path in variable_paths(variable)})
            continue
        exponents = SCALING_LAWS[variable.law]
        for segment in section_paths(data, variable.section_scale):
            for field, exponent in zip(SECTION_PROPERTIES, exponents):
                path = f"{segment}.{field}"
                changes[path] = float(read_value(data, path)) * float(value) ** exponent
    return changes


def sizing_problem(data: dict, source: str, spec: dict, settings: dict, deformed: bool,
                   cache: MutableMapping | None = None):
    """The :class:`SizingProblem` of a sizing analysis ``spec`` (its JSON dump) on model
    ``data``, with the study's ``settings`` (JSON dump); also returns the variable specs."""
    variables = [DesignVariableSpec(**v) for v in spec["variables"]]
    loaded = model_from_data(data, source)
    parameters, lower, upper, initial = resolve_variables(data, variables,
                                                          loaded.unit_families or {})

    base = loaded.aeroelastic()

    def build(values) -> AeroelasticModel:
        # the design's values set on the model through its typed parameters: no model file
        # is rebuilt per design
        structure = base.base_structure
        for parameter, value in zip(parameters, values):
            structure = apply_parameter(structure, parameter, value)
        return replace(base, base_structure=structure)

    families = loaded.unit_families or {}
    failures = spec.get("failure_cases") or []
    cases = tuple(DesignCase(failure["name"], tuple(
        (parameter, float(value)) for path, value in failure["changes"].items()
        for _, parameter in model_parameters(data, path, families)),
        (1.0 + failure["margin"]) * spec["target_speed_mps"]) for failure in failures)
    # each end of a tolerance band: the variable at (1 -+ band) times the design's value,
    # with the nominal requirement
    names = tuple(variable_name(v) for v in variables)
    cases += tuple(DesignCase(name, (), (1.0 + spec["margin"]) * spec["target_speed_mps"],
                              ((names.index(band["variable"]), factor),))
                   for band in spec.get("tolerances") or []
                   for name, factor in tolerance_ends(band))
    points = tuple(EnvelopePoint(np.radians(a), np.radians(p), case)
                   for case in range(len(cases) + 1) for p in spec["phi_st_deg"]
                   for a in spec["alpha_deg"])
    problem_settings = SizingSettings(
        target_speed=spec["target_speed_mps"], margin=spec["margin"],
        damping_margin=spec.get("damping_margin"), damping_speeds=spec.get("damping_speeds", 12),
        speed_max=spec.get("speed_max_mps"), n_speeds=spec["n_speeds"],
        n_modes=settings["n_modes"], damping=settings["damping"],
        density=settings["density_kgpm3"], linearization=spec["linearization"],
        deformed=deformed, tolerance=settings["tolerance"],
        aerodynamics=settings.get("aerodynamics", "quasi_steady"),
        unsteady=UnsteadySpec(**settings.get("unsteady", {})).settings())
    corrections = spec.get("corrections") or {}
    factors = tuple(corrections.get(str(i), 1.0) for i in range(len(points))) \
        if corrections else ()
    return SizingProblem(build, parameters, lower, upper, initial, points, problem_settings,
                         names, cache=cache, cases=cases, factors=factors), variables


def tolerance_ends(band: dict) -> list[tuple[str, float]]:
    """(case name, factor) of both ends of a tolerance band (its JSON dump)."""
    percent = f"{100 * band['band']:g} %"
    return [(f"{band['variable']} -{percent}", 1.0 - band["band"]),
            (f"{band['variable']} +{percent}", 1.0 + band["band"])]


def case_descriptions(spec: dict, variables, values) -> list[tuple[str, str, dict]]:
    """(name, kind, {path: value}) of every configuration besides the nominal one, for design
    ``values``: a failure case's changes, a tolerance end's variable at its scaled value."""
    described = [(f["name"], "failure", f["changes"]) for f in spec.get("failure_cases") or []]
    by_name = {variable_name(v): (v, x) for v, x in zip(variables, values)}
    for band in spec.get("tolerances") or []:
        variable, value = by_name[band["variable"]]
        described += [(name, "tolerance", {path: factor * float(value)
                                           for path in variable_paths(variable)})
                      for name, factor in tolerance_ends(band)]
    return described


def run_sizing(data: dict, source: str, spec: dict, run: dict, settings: dict,
               log: MutableMapping | None = None, progress=None) -> dict:
    """One sizing run of a sizing analysis ``spec``.

    ``run``: ``driver``, ``geometry`` and optionally ``start``, the design (n,) the driver
    starts from (a warm start; clipped to the bounds) instead of the baseline.
    """
    if run.get("without_case"):          # what the case costs: the sizing without it
        spec = {**spec, "failure_cases": [f for f in spec.get("failure_cases") or []
                                          if f["name"] != run["without_case"]]}
    if run.get("corrections"):          # a refresh after the optimum checks (see .sizing)
        spec = {**spec, "corrections": run["corrections"]}
    problem, variables = sizing_problem(data, source, spec, settings,
                                        run["geometry"] == "deformed",
                                        log)
    build, points, initial = problem.build, problem.points, problem.initial
    lower, upper, names = problem.lower, problem.upper, problem.names
    problem_settings = problem.settings
    baseline = problem.evaluate(initial)         # on the baseline's own modes
    start = None if run.get("start") is None else np.clip(run["start"], lower, upper)
    def observe(entry: dict) -> None:
        if progress is not None:
            progress(f"{run['driver']} {run['geometry']}: design {entry['evaluation']}, "
                     f"{entry['mass_kg']:.4g} kg, lowest speed {entry['min_speed_mps']:.4g} "
                     f"m/s ({100 * entry['violation']:.2f} % short)")

    result = run_driver(problem, run["driver"], DriverSettings(
        max_iterations=spec["max_iterations"], basis_updates=spec["basis_updates"]),
        start=start, observer=observe)
    optimum = result.evaluation
    required = problem_settings.required_speed
    # the design it started from, on this run's geometry and its own modes: for a deformed
    # run warm-started from an initial-geometry optimum, the points where that design falls
    # short are the ones that drive the change
    started = result.start
    failures = case_descriptions(spec, variables, result.values)
    table = []
    for index, point in enumerate(points):
        # a failure case's point names its case and carries the case's model changes (a
        # tolerance end's: its variable's value at the optimum, scaled)
        name, kind, changes = ("nominal", "nominal", {}) if point.case == 0 else \
            failures[point.case - 1]
        case = {} if not failures else {"case": name, "case_kind": kind,
                                        "case_changes": changes}
        table.append({
            "point": index, **case, "alpha_deg": float(np.degrees(point.alpha)),
            "phi_st_deg": float(np.degrees(point.phi_st)),
            "baseline_speed_mps": float(baseline.speeds[index]),
            "baseline_kind": baseline.kinds[index],
            "start_speed_mps": float(started.speeds[index]),
            "optimum_speed_mps": float(optimum.speeds[index]),
            "optimum_kind": optimum.kinds[index],
            "optimum_frequency_hz": float(optimum.frequencies_hz[index]),
            "optimum_mode": optimum.modes[index],
            "required_speed_mps": problem.required_speed(point),
            **({"sizing_required_speed_mps": float(optimum.requirements[index])}
               if problem.factors else {}),
            "margin_pct": float(100 * (optimum.speeds[index] / problem.required_speed(point)
                                       - 1)),
            "active": bool(optimum.constraints[index] <= ACTIVE),
            "converged": index not in optimum.unconverged})
    damping = damping_table(problem, baseline, optimum) if not problem_settings.deformed else \
        assessed_damping_table(problem, initial, result.values)
    binding = [table[i] if i < len(points) else damping[i - len(points)]
               for i in result.binding_points]
    where = ", ".join((f"{r['case']}: " if r.get("case") else "")
                      + f"alpha {r['alpha_deg']:+g} / phi_st {r['phi_st_deg']:+g} deg " + (
                          f"({r['optimum_speed_mps']:.2f} m/s)" if "optimum_speed_mps" in r
                          else f"(damping {r['optimum_damping']:.4f} at "
                          f"{r['optimum_damping_speed_mps']:.3g} m/s)") for r in binding)
    if result.feasible:
        message = (f"{run['driver']} ({run['geometry']} geometry): {optimum.mass:.4g} kg "
                   f"(baseline {baseline.mass:.4g} kg); active: {where or 'none'}")
    else:
        message = ("infeasible: no design within the bounds " + (
            f"reaches {required:.4g} m/s everywhere" if not failures else
            "meets every requirement") + f"; {run['driver']} ends "
            f"{100 * optimum.violation:.2f} % short "
                   f"at {where}")
    if optimum.unconverged:
        message += ("; the critical speed did not meet its tolerance at " + ", ".join(
            f"alpha {table[i]['alpha_deg']:+g} / phi_st {table[i]['phi_st_deg']:+g} deg"
            for i in optimum.unconverged))
    breakdown = {"baseline": mass_breakdown(assemble(build(initial).structure)).to_dict(
        orient="records"), "optimum": mass_breakdown(assemble(build(result.values).structure))
        .to_dict(orient="records")}
    outputs = {
        "driver": run["driver"], "geometry": run["geometry"], "feasible": result.feasible,
        **({"without_case": run["without_case"]} if run.get("without_case") else {}),
        **({"refresh": run["refresh"], "corrections": run["corrections"]}
           if run.get("refresh") else {}),
        "started_from": "baseline" if start is None else (
            f"{run['start_from']}_initial" if run.get("start_from") else "warm start"),
        "mass_kg": optimum.mass, "baseline_mass_kg": baseline.mass,
        "mass_change_pct": 100 * (optimum.mass / baseline.mass - 1),
        "min_speed_mps": float(optimum.speeds.min()), "required_speed_mps": required,
        "baseline_min_speed_mps": float(baseline.speeds.min()),
        "evaluations": problem.evaluations,
        "computed_evaluations": problem.computed_evaluations,
        "replayed_evaluations": problem.replayed_evaluations,
        "designs_evaluated": len(result.history), "basis_updates": result.basis_updates,
        "static_solves": int(sum(entry["static_solves"] for entry in problem.cache.values())),
        "driver_message": result.message, "driver_converged": result.converged,
        "driver_stopped": result.stopped,
        "variables": [{"name": name, "paths": variable_paths(v), "lower": float(lo),
                       "upper": float(hi), "baseline": float(x0), "optimum": float(x),
                       "at_bound": bool(min(x - lo, hi - x) <= 1e-6 * (hi - lo))}
                      for name, v, lo, hi, x0, x in zip(names, variables, lower, upper,
                                                        initial, result.values)],
        "overrides": design_overrides(data, variables, result.values),
        "points": table, "binding_points": result.binding_points, "history": result.history,
        **({"damping_points": damping} if damping else {}),
        "mass_breakdown": breakdown}
    return {"status": "ok" if result.feasible else "infeasible", "message": message,
            "outputs": outputs}


def damping_table(problem: SizingProblem, baseline, optimum) -> list[dict]:
    """One row per point with a damping-margin constraint: the lowest damping ratio of the
    baseline and the optimum up to V_D, where it is, and the aggregated margin."""
    rows = []
    required = problem.settings.damping_margin
    for k, index in enumerate(optimum.damping_points):
        point = problem.points[index]
        lowest, speed, frequency = optimum.damping_lowest[k]
        rows.append({
            "point": index, "case": "nominal", "alpha_deg": float(np.degrees(point.alpha)),
            "phi_st_deg": float(np.degrees(point.phi_st)), "required_damping": required,
            "baseline_damping": float(baseline.damping_lowest[k][0]),
            "optimum_damping": float(lowest), "optimum_damping_speed_mps": float(speed),
            "optimum_damping_frequency_hz": float(frequency),
            "margin_pct": float(100 * optimum.damping[k]),
            "active": bool(optimum.damping[k] <= ACTIVE), "constrained": True})
    return rows


def assessed_damping_table(problem: SizingProblem, baseline, optimum) -> list[dict]:
    """:func:`damping_table`'s rows for a deformed-geometry run, whose damping margin is
    assessed on its baseline and optimum designs (n,), the static equilibrium at every grid
    speed, not constrained (``constrained`` False; the margin is ``zeta_min / zeta_req - 1``,
    not the aggregate).  Empty without a damping margin."""
    required = problem.settings.damping_margin
    if required is None:
        return []
    rows = []
    for (index, before, _, _), (_, lowest, speed, frequency) in zip(
            problem.damping_assessment(baseline), problem.damping_assessment(optimum)):
        point = problem.points[index]
        rows.append({
            "point": index, "case": "nominal", "alpha_deg": float(np.degrees(point.alpha)),
            "phi_st_deg": float(np.degrees(point.phi_st)), "required_damping": required,
            "baseline_damping": before, "optimum_damping": lowest,
            "optimum_damping_speed_mps": speed, "optimum_damping_frequency_hz": frequency,
            "margin_pct": float(100 * (lowest / required - 1.0)),
            "active": False, "constrained": False})
    return rows


def check_variables(data: dict, variables, families: dict, error, model_path: str) -> None:
    """Validate the variables of a sizing study against its model: ``error(message,
    path)`` makes the one-line input error naming the study file's field."""
    for index, variable in enumerate(variables):
        where = ("analysis", "variables", index)
        field = "section_scale" if variable.section_scale else (
            "paths" if variable.paths else "path")
        try:
            variable_parameter(data, variable, families)
            value = variable_start(data, variable)
        except OverrideError as unknown:
            raise error(str(unknown), (*where, field)) from None
        if not variable.min <= value <= variable.max:
            raise error(f"initial value {value:g} is outside [{variable.min:g}, "
                        f"{variable.max:g}]", (*where, "initial")) from None
        for bound in (variable.min, variable.max):
            try:
                model_from_data(apply_overrides(data, design_overrides(
                    data, [variable], [bound])), model_path)
            except InputError as invalid:
                raise error(f"bound {bound:g} makes the model invalid: {invalid.field}: "
                            f"{invalid.message}", (*where, "min")) from None
