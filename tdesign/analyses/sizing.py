"""``sizing``: minimum mass with the critical speed above a target over an alpha x phi_st
envelope; one case per driver and geometry (a deformed-geometry run warm-started from an
initial-geometry optimum).  The design variables and the run itself: :mod:`.sizing_run`; the
tables, optimum model files and report section: :mod:`.sizing_tables`."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

import pandas as pd
from pydantic import Field, model_validator

from ..io.schema_types import Number, PositiveNumber
from ..io.study_schema import LoadedStudy
from . import convergence
from .base import (AnalysisKind, Case, CaseInput, CheckContext, Outcome, ReportPage,
                   RunContext, check_model_fields, make_case)
from ..design.parameters import ActuatorStiffness, BalanceMassValue
from .sizing_run import check_variables, run_sizing, variable_name, variable_parameter
from .sizing_schema import Driver, EnvelopeSizingSpec
from .sizing_tables import run_name, sizing_section, write_sizing_outputs


VERIFY_REFRESHES = 2      # re-sizings of an optimum its checks do not confirm
# designs a driver's run evaluates relative to SLSQP's, measured on the main job (SLSQP 23,
# IPOPT 76, SCP 95 from the baseline): the costliest run starts first
DRIVER_WORK = {"slsqp": 1.0, "trust-constr": 4.0, "ipopt": 3.0, "scp": 4.0}


class SizingAnalysisSpec(EnvelopeSizingSpec):
    """Minimum mass with the critical speed above the target over an alpha x phi_st grid."""

    kind: Literal["sizing"]
    dive_speed_mps: PositiveNumber | None = Field(
        None, description="V_D (m/s): the requirements of CS 25.629 -- nominal flutter-free "
        "to (1 + margin) V_D, margin 0.15 unless given; failure cases to V_D; the damping "
        "margin up to V_D -- instead of target_speed_mps")
    target_speed_mps: PositiveNumber = Field(description="V_target (m/s): the speed the "
                                             "margins multiply (V_D when dive_speed_mps "
                                             "is given)")
    margin: Annotated[Number, Field(ge=0.0, lt=1.0)] = Field(
        0.0, description="required V >= (1 + margin) V_target")
    damping_margin: Annotated[Number, Field(gt=0.0, lt=0.2)] | None = Field(
        None, description="damping ratio every branch keeps at every speed up to V_target "
        "in the nominal configuration (AC 25.629-1B: g = 0.03, 0.015), one aggregated "
        "constraint per envelope point on the initial geometry, assessed on the optimum "
        "(the static equilibrium at every grid speed) on the deformed one; below "
        "settings.damping")
    damping_speeds: Annotated[int, Field(ge=2, le=200)] = Field(
        12, description="speeds of the damping-margin grid, up to V_target")
    drivers: list[Driver] = Field(["slsqp"], min_length=1, description="slsqp, trust-constr, "
                                  "ipopt, scp: each sizes on the initial geometry")
    deformed_drivers: list[Driver] = Field(default_factory=list, description="drivers that "
                                           "also size with the static deformation included")
    case_costs: bool = Field(False, description="also size without each failure case (the "
                             "first driver, initial geometry), so that the report states what "
                             "each case costs in mass")
    deformed_start: Literal["initial_optimum", "baseline"] = Field(
        "initial_optimum", description="where a deformed-geometry run starts: the "
        "initial-geometry optimum of the same driver (of the first driver if that one does "
        "not size on the initial geometry), or the baseline")

    @model_validator(mode="before")
    @classmethod
    def _dive_speed(cls, data):
        # V_D is the speed every requirement of the rule is stated in: it becomes V_target,
        # with the rule's 15 % for the nominal configuration unless a margin is given
        if isinstance(data, dict) and data.get("dive_speed_mps") is not None:
            if data.get("target_speed_mps") not in (None, data["dive_speed_mps"]):
                raise ValueError("give dive_speed_mps or target_speed_mps, not both")
            data = {**data, "target_speed_mps": data["dive_speed_mps"],
                    "margin": data.get("margin", 0.15)}
        return data

    @model_validator(mode="after")
    def _speeds(self) -> "SizingAnalysisSpec":
        self._check_speed_max((1.0 + self.margin) * self.target_speed_mps)
        if self.case_costs and not self.failure_cases:
            raise ValueError("case_costs needs failure_cases")
        if len(set(self.drivers)) != len(self.drivers):
            raise ValueError("drivers: each driver once")
        return self


def warm_start(payload: dict, record: dict) -> dict:
    """``payload`` starting from the optimum of the finished run ``record`` (from the
    baseline if that run has no design)."""
    variables = (record.get("outputs") or {}).get("variables")
    return {**payload, "start": None if not variables else [v["optimum"] for v in variables]}


def refresh_unverified(context: RunContext, cases: list[Case], follow=None) -> list[Case]:
    """``cases`` (finished sizing runs) with each run whose optimum the checks do not confirm
    replaced by its refresh: sized again from that optimum, the short points' requirements
    corrected by the error the converged model measured
    (:func:`.convergence.requirement_corrections`), at most ``VERIFY_REFRESHES`` times; what
    is still short then is reported not_verified.  ``follow``: the checks of a finished run."""
    current = list(cases)
    for refresh in range(1, VERIFY_REFRESHES + 1):
        again = {}
        for position, case in enumerate(current):
            record = context.finished[case.key]
            if record["status"] != "ok":
                continue
            corrections = convergence.requirement_corrections(context, case,
                                                              record.get("outputs") or {})
            if corrections:
                again[position] = make_case(context.study, case.index, case.kind, {
                    **case.parameters, "refresh": refresh, "corrections": corrections})
        if not again:
            break
        context.add_work(list(again.values()))
        context.run(list(again.values()), {c.key: current[i].key for i, c in again.items()},
                    follow=follow)
        current = [again.get(i, c) for i, c in enumerate(current)]
    return current


class Sizing(AnalysisKind):
    name = "sizing"
    schema = SizingAnalysisSpec
    flutter_checks = True
    symmetric_modes_allowed = False
    setting_needs_surface = False
    scalar_outputs = ("feasible", "mass_kg", "baseline_mass_kg", "mass_change_pct",
                      "min_speed_mps", "required_speed_mps", "baseline_min_speed_mps",
                      "evaluations", "designs_evaluated", "basis_updates", "static_solves")

    def check(self, context: CheckContext) -> None:
        check_variables(context.data, context.spec.analysis.variables,
                        context.model.unit_families or {}, context.error, context.model_path)
        analysis = context.spec.analysis
        margin = getattr(analysis, "damping_margin", None)
        damping = context.spec.settings.damping
        if margin is not None and margin >= damping:
            raise context.error(f"expected a damping margin below the structural damping "
                                f"{damping:g} of settings.damping (every branch starts there "
                                "at zero speed)", ("analysis", "damping_margin"))
        if margin is not None and context.spec.settings.aerodynamics == "unsteady":
            raise context.error("the damping margin is available with quasi-steady "
                                "aerodynamics only (no unsteady settings)",
                                ("analysis", "damping_margin"))
        names = [variable_name(v) for v in analysis.variables]
        for index, band in enumerate(analysis.tolerances):
            where = ("analysis", "tolerances", index, "variable")
            if band.variable not in names:
                raise context.error(f"no design variable named {band.variable!r} (variables: "
                                    f"{', '.join(names)})", where)
            variable = analysis.variables[names.index(band.variable)]
            # the typed parameter says what the variable is (its paths were checked above)
            parameter = variable_parameter(context.data, variable,
                                           context.model.unit_families or {})
            if not isinstance(parameter, ActuatorStiffness) and not (
                    isinstance(parameter, BalanceMassValue) and parameter.quantity == "mass"):
                raise context.error(f"{band.variable!r} is not an actuator stiffness or a "
                                    "balance mass", where)
        for index, case in enumerate(context.spec.analysis.failure_cases):
            for path, value in case.changes.items():
                check_model_fields(context, {path: value},
                                   ("analysis", "failure_cases", index, "changes", path))

    def cases(self, study: LoadedStudy) -> list[Case]:
        spec = study.spec.analysis
        dump = spec.model_dump(mode="json")
        runs = [{"driver": driver, "geometry": "initial", "sizing": dump}
                for driver in spec.drivers]
        for driver in spec.deformed_drivers:
            # the run it warm-starts from is named, not its design: keys are known up front
            source = None if spec.deformed_start == "baseline" else (
                driver if driver in spec.drivers else spec.drivers[0])
            runs.append({"driver": driver, "geometry": "deformed", "sizing": dump,
                         "start_from": source})
        if spec.case_costs:
            # from the first optimum of the run with the case: the sizing without it is that
            # problem relaxed, so its optimum is a feasible start there, and what the case
            # costs is what relaxing it saves from the same design (half the designs of a
            # cold start, and never a different basin's mass)
            runs += [{"driver": spec.drivers[0], "geometry": "initial", "sizing": dump,
                      "without_case": failure.name, "start_from": spec.drivers[0]}
                     for failure in spec.failure_cases]
        return [make_case(study, index, "sizing", run) for index, run in enumerate(runs)]

    def work(self, parameters: dict, settings: dict) -> float:
        # measured in the main job: an SLSQP run costs some 17 initial flutter sweeps per
        # envelope point, eight times that with the static deformation; the other drivers
        # need more designs (DRIVER_WORK), a refresh about half of a first run's
        spec = parameters["sizing"]
        points = len(spec["alpha_deg"]) * len(spec["phi_st_deg"])
        deformed = 8.0 if parameters.get("geometry") == "deformed" else 1.0
        driver = DRIVER_WORK.get(parameters.get("driver"), 1.0)
        refresh = 0.5 if parameters.get("refresh") else 1.0
        return super().work(parameters, settings) * 17.0 * points * deformed * driver * refresh

    def evaluate(self, case: CaseInput) -> Outcome:
        """One sizing run (a sizing study's case or a Pareto front point's)."""
        p = case.parameters
        return Outcome(**run_sizing(case.model_data, case.model_path, p["sizing"],
                                    {**p, "start": case.start}, case.settings, case.log,
                                    case.report))

    def prepare(self, payload: dict, record: dict) -> dict:
        return warm_start(payload, record)

    def run(self, context: RunContext, cases: list[Case]) -> list[Case]:
        # a deformed-geometry run starts from an initial-geometry optimum, a run without a
        # failure case from the one with it
        initial = {c.parameters["driver"]: c.key for c in cases
                   if c.parameters["geometry"] == "initial"
                   and not c.parameters.get("without_case")}

        owners: dict[str, tuple[Case, dict]] = {}     # check key -> (its run, run record)

        def follow(record: dict) -> list[dict]:
            # each optimum's checks start as its run finishes, beside the runs still going,
            # and the refresh of an optimum they do not confirm as soon as its last check is
            # in (refresh_unverified below then finds it in the store)
            inputs = record.get("inputs", {})
            if inputs.get("kind") == "sizing":
                case = Case(index=record["index"], kind="sizing",
                            parameters=inputs["parameters"], key=record["key"])
                payloads = convergence.optimum_check_payloads(context, case, record)
                owners.update({p["key"]: (case, record) for p in payloads})
                return payloads
            if record["key"] not in owners:
                return []
            case, run = owners[record["key"]]
            refresh = case.parameters.get("refresh", 0) + 1
            if refresh > VERIFY_REFRESHES or run["status"] != "ok":
                return []
            corrections = convergence.requirement_corrections(
                context, case, run.get("outputs") or {},
                lambda key: record if key == record["key"] else context.finished.get(key))
            if not corrections:
                return []
            again = make_case(context.study, case.index, case.kind, {
                **case.parameters, "refresh": refresh, "corrections": corrections})
            return [warm_start(context.payload(again), run)]

        context.run(cases, {c.key: initial[c.parameters["start_from"]] for c in cases
                            if c.parameters.get("start_from")}, follow=follow)
        return refresh_unverified(context, cases, follow)

    def finish(self, context: RunContext, cases: list[Case], table: pd.DataFrame
               ) -> list[Path]:
        records = [context.finished[c.key] for c in cases]
        # the optima: each where its requirements bind or could, on refined lattices and a
        # larger basis (a run without a failure case too, so that what a case costs is the
        # difference of two verified designs); a feasible run whose optimum misses there is
        # not_verified
        optima = [(run_name(o), c, o) for c, r in zip(cases, records)
                  if (o := r.get("outputs") or {}).get("points")]
        checks = convergence.check_optima(context, optima)
        return write_sizing_outputs(context.study, context.out, records,
                                    convergence.verified_runs(context.out)) + checks

    def report(self, page: ReportPage) -> None:
        sizing_section(page)
        convergence.report_optima(page)


KIND = Sizing()
