"""``flutter``, ``envelope`` and ``sweep``: the critical flutter speed (eq. 18-19) at one flight
condition, over an alpha x phi_st envelope, and over a design space of model parameters.

The three kinds share one case kind, ``flutter``: an envelope or a sweep is a list of flutter
cases (a sweep's with model overrides), so a flutter case is evaluated, stored and checked the
same way whichever study it belongs to.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import replace
from pathlib import Path
from typing import Annotated, Literal

import numpy as np
import pandas as pd
from pydantic import Field, model_validator

from ..aero.flight import FlightCondition, condition_from_degrees
from ..aeroelastic.analysis import FlutterResult, FlutterSettings, flutter_analysis
from ..coupling.model import AeroelasticModel
from ..io.schema_types import Count, Number, Strict
from ..io.study_schema import (Aerodynamics, AngleDeg, Geometry, Linearization, LoadedStudy,
                               UnsteadySpec)
from . import convergence
from .base import (AnalysisKind, Case, CaseInput, CheckContext, Outcome, ReportPage,
                   RunContext, check_model_change, make_case)
from .envelope_report import envelope_comparison, envelope_summary, reference_lines


class FlutterAnalysisSpec(Strict):
    """Critical flutter speed at one flight condition."""

    kind: Literal["flutter"]
    alpha_deg: AngleDeg = Field(0.0, description="angle of attack (deg)")
    beta_deg: AngleDeg = Field(0.0, description="sideslip (deg)")
    phi_st_deg: AngleDeg = Field(0.0, description="stabilizer setting (deg)")
    geometry: Geometry = Field("initial", description="initial or deformed (static "
                               "equilibrium at every speed)")
    linearization: Linearization = Field("full", description="full, classical, corrected or "
                                         "exact")
    deflections_deg: dict[str, Number] = Field(default_factory=dict, description="(deg)")


class EnvelopeAnalysisSpec(Strict):
    """Flutter speed over an alpha x phi_st envelope, per geometry and linearisation."""

    kind: Literal["envelope"]
    alpha_deg: list[AngleDeg] = Field(min_length=1, description="angles of attack (deg)")
    phi_st_deg: list[AngleDeg] = Field(min_length=1, description="stabilizer settings (deg)")
    layout: Literal["grid", "cross"] = Field(
        "grid", description="grid: every alpha with every phi_st; cross: alpha varied at "
                            "phi_st = phi_st_ref_deg and phi_st varied at alpha = alpha_ref_deg")
    alpha_ref_deg: AngleDeg = Field(0.0, description="alpha of the phi_st branch of a cross")
    phi_st_ref_deg: AngleDeg = Field(0.0, description="phi_st of the alpha branch of a cross")
    geometry: list[Geometry] = Field(["initial"], min_length=1, description="initial, deformed")
    linearization: list[Linearization] = Field(["full"], min_length=1,
                                               description="full, classical, corrected, exact")
    beta_deg: AngleDeg = Field(0.0, description="sideslip (deg)")
    aerodynamics: list[Aerodynamics] | None = Field(
        None, min_length=1, description="quasi_steady, unsteady or both side by side (default: "
        "settings.aerodynamics)")


class ParameterSpec(Strict):
    path: str = Field(min_length=1, description="model field to vary (see Parameter paths)")
    values: list[Number] | None = Field(None, min_length=1, description="values (grid)")
    min: Number | None = Field(None, description="lower bound (Latin hypercube)")
    max: Number | None = Field(None, description="upper bound (Latin hypercube)")


class SweepAnalysisSpec(Strict):
    """A design-space study: model parameters varied, a flutter evaluation per sample."""

    kind: Literal["sweep"]
    design: Literal["full_factorial", "latin_hypercube"] = Field(
        "full_factorial", description="full_factorial over `values` or latin_hypercube over "
                                      "[min, max]")
    samples: Count = Field(10, description="Latin hypercube samples")
    seed: Annotated[int, Field(ge=0)] = Field(0, description="Latin hypercube seed")
    parameters: list[ParameterSpec] = Field(min_length=1, description="varied parameters")
    alpha_deg: list[AngleDeg] = Field([0.0], min_length=1, description="alphas per sample")
    phi_st_deg: list[AngleDeg] = Field([0.0], min_length=1, description="settings per sample")
    geometry: Geometry = Field("initial", description="initial or deformed")
    linearization: Linearization = Field("full", description="full or classical")

    @model_validator(mode="after")
    def _parameters(self) -> "SweepAnalysisSpec":
        for index, parameter in enumerate(self.parameters):
            if self.design == "full_factorial" and parameter.values is None:
                raise ValueError(f"parameters[{index}]: a full_factorial design needs `values`")
            if self.design == "latin_hypercube" and (parameter.min is None or parameter.max is
                                                     None or parameter.min >= parameter.max):
                raise ValueError(f"parameters[{index}]: a latin_hypercube design needs "
                                 "min < max")
        return self


# results.csv columns of a case with unsteady aerodynamics (or of an envelope comparing them)
UNSTEADY_COLUMNS = ("aerodynamics", "reduced_frequency", "rfa_flutter_speed_mps",
                    "rfa_fit_error")


def flutter_settings(settings: dict, linearization: str, deformed: bool) -> FlutterSettings:
    """The solver settings of a flutter case from a study's ``settings`` (JSON dump)."""
    return FlutterSettings(
        speed_max=settings["speed_max_mps"], speed_min=settings["speed_min_mps"],
        n_speeds=settings["n_speeds"], n_modes=settings["n_modes"], damping=settings["damping"],
        density=settings["density_kgpm3"], linearization=linearization, deformed=deformed,
        tolerance=settings["tolerance"], symmetry=settings.get("symmetry", "all"),
        aerodynamics=settings.get("aerodynamics", "quasi_steady"),
        unsteady=UnsteadySpec(**settings.get("unsteady", {})).settings(),
        full_sweep=settings.get("full_sweep", False),
        dense_to=settings.get("dense_sweep_to_mps"))


def analyse(model: AeroelasticModel, condition: FlightCondition, phi_st: float,
            settings: FlutterSettings) -> FlutterResult:
    """The critical speed of ``model`` at stabilizer setting ``phi_st`` [rad]."""
    return flutter_analysis(model.with_setting(phi_st), condition, settings)


def flutter_status(result: FlutterResult) -> str:
    """``no_flutter``, ``diverged`` (static divergence below any flutter) or ``ok``: the
    :class:`~tdesign.aeroelastic.stability.Stability` word."""
    return result.stability.status


def flutter_parameters(alpha: float, phi: float, geometry: str, linearization: str,
                       beta: float = 0.0, deflections: dict | None = None,
                       aerodynamics: str | None = None) -> dict:
    """The parameters of one flutter case (angles in degrees; ``aerodynamics`` only when the
    analysis names it, else the study's setting applies)."""
    parameters = {"alpha_deg": alpha, "beta_deg": beta, "phi_st_deg": phi,
                  "geometry": geometry, "linearization": linearization,
                  "deflections_deg": dict(deflections or {})}
    if aerodynamics is not None:
        parameters["aerodynamics"] = aerodynamics
    return parameters


def _latin_hypercube(parameters, samples: int, seed: int) -> list[dict]:
    from scipy.stats import qmc   # scipy.stats takes a second to import; sweeps only

    unit = qmc.LatinHypercube(d=len(parameters), seed=seed).random(samples)
    lows = np.array([p.min for p in parameters])
    highs = np.array([p.max for p in parameters])
    points = qmc.scale(unit, lows, highs)
    return [{p.path: float(v) for p, v in zip(parameters, row)} for row in points]


class Flutter(AnalysisKind):
    """One flight condition; the envelope and the sweep below are lists of its cases."""

    name = "flutter"
    schema = FlutterAnalysisSpec
    flutter_checks = True
    scalar_outputs = ("flutter_speed_mps", "flutter_frequency_hz", "divergence_speed_mps",
                      "critical_mode", "static_solves", "iterations")

    def work(self, parameters: dict, settings: dict) -> float:
        # a deformed sweep solves a static equilibrium at every speed it visits (strided, to
        # the crossing): 7-10 initial sweeps on the model's lattice (dsm_envelope_deformed:
        # 3.9 s against 0.4-0.6 s, 12 equilibria a case), and its lattice solves grow as F^3
        # with the refinement (measured in the main job, whole sweeps: 5 s, 25 s, 402 s at
        # x1, x2, x4)
        if parameters.get("geometry") != "deformed":
            return super().work(parameters, settings)
        return 8.0 * float(settings.get("mesh_refinement", 1.0)) ** 3

    def cases(self, study: LoadedStudy) -> list[Case]:
        spec = study.spec.analysis
        return [make_case(study, 0, "flutter", flutter_parameters(
            spec.alpha_deg, spec.phi_st_deg, spec.geometry, spec.linearization,
            spec.beta_deg, spec.deflections_deg))]

    def evaluate(self, case: CaseInput) -> Outcome:
        p = case.parameters
        settings = flutter_settings(case.settings, p["linearization"],
                                    p["geometry"] == "deformed")
        condition = condition_from_degrees(p["alpha_deg"], p["beta_deg"],
                                           p.get("deflections_deg") or {},
                                           mach=settings.unsteady.mach)
        if "aerodynamics" in p:
            settings = replace(settings, aerodynamics=p["aerodynamics"])
        result = analyse(case.model.aeroelastic(), condition, math.radians(p["phi_st_deg"]),
                         settings)
        outputs = result.to_dict()
        outputs["vg"] = result.table.to_dict(orient="list")
        return Outcome(flutter_status(result), result.message, outputs)

    def row(self, case: Case, outputs: dict) -> dict:
        row = super().row(case, outputs)
        if "aerodynamics" in case.parameters or outputs.get("aerodynamics") == "unsteady":
            row.update({name: outputs.get(name) for name in UNSTEADY_COLUMNS})
        return row

    def finish(self, context: RunContext, cases: list[Case], table: pd.DataFrame
               ) -> list[Path]:
        return convergence.check_critical_case(context, cases)

    def report(self, page: ReportPage) -> None:
        from ..report.plots import vg_figure  # lazy: matplotlib only when a report is drawn

        flutter = page.table          # every case of these kinds is a flutter case
        self.figures(page, flutter)
        chosen = flutter.dropna(subset=["flutter_speed_mps"]).nsmallest(
            page.study.get("outputs", {}).get("vg_cases", 3), "flutter_speed_mps")
        for row in chosen.itertuples():
            record = page.records.get(row.key)
            if not record or not record["outputs"].get("vg"):
                continue
            title = (f"case {row.case}: alpha {row.alpha_deg:g} deg, phi_st {row.phi_st_deg:g}"
                     f" deg, {row.geometry}, {row.linearization}")
            page.save(vg_figure(pd.DataFrame(record["outputs"]["vg"]), title,
                                record["outputs"].get("flutter_speed_mps"),
                                record["outputs"].get("divergence_speed_mps"),
                                record["outputs"].get("critical_branch")),
                      f"vg_case_{row.case}", f"V-g / V-f, {title}")
        self.summary_lines(page, flutter)
        convergence.report_critical_case(page)

    def figures(self, page: ReportPage, flutter: pd.DataFrame) -> None:
        """Figures before the V-g plots (the envelope's and the sweep's)."""

    def summary_lines(self, page: ReportPage, flutter: pd.DataFrame) -> None:
        """Lines and tables after the V-g plots (the envelope's)."""


class Envelope(Flutter):
    name = "envelope"
    schema = EnvelopeAnalysisSpec

    def cases(self, study: LoadedStudy) -> list[Case]:
        spec = study.spec.analysis
        if spec.layout == "grid":
            points = [(a, p) for p in spec.phi_st_deg for a in spec.alpha_deg]
        else:
            points = [(a, spec.phi_st_ref_deg) for a in spec.alpha_deg]
            points += [(spec.alpha_ref_deg, p) for p in spec.phi_st_deg
                       if (spec.alpha_ref_deg, p) not in points]
        variants = itertools.product(spec.aerodynamics or [None], spec.geometry,
                                     spec.linearization, points)
        return [make_case(study, index, "flutter", flutter_parameters(
            alpha, phi, geometry, linearization, spec.beta_deg, aerodynamics=aerodynamics))
            for index, (aerodynamics, geometry, linearization, (alpha, phi))
            in enumerate(variants)]

    def figures(self, page: ReportPage, flutter: pd.DataFrame) -> None:
        from ..report.plots import envelope_figures  # lazy: matplotlib only when a report is drawn

        for name, (caption, figure) in envelope_figures(flutter).items():
            page.save(figure, name, caption)

    def summary_lines(self, page: ReportPage, flutter: pd.DataFrame) -> None:
        summary = envelope_summary(flutter)
        if len(summary):
            page.tables.append(("Flutter-speed spread along the envelope", summary))
        page.lines.extend(reference_lines(page.study.get("outputs", {}).get("reference"),
                                          flutter))
        if len(summary):
            page.lines.extend(envelope_comparison(summary, flutter))

    def finish(self, context: RunContext, cases: list[Case], table: pd.DataFrame
               ) -> list[Path]:
        files = super().finish(context, cases, table)
        summary = envelope_summary(table)
        if len(summary):
            path = context.out / "envelope_summary.csv"
            summary.to_csv(path, index=False)
            files.append(path)
        return files


class Sweep(Flutter):
    name = "sweep"
    schema = SweepAnalysisSpec

    def check(self, context: CheckContext) -> None:
        for index, parameter in enumerate(context.spec.analysis.parameters):
            probe = parameter.values[0] if parameter.values else parameter.min
            check_model_change(context, {parameter.path: probe},
                               ("analysis", "parameters", index, "path"))

    def cases(self, study: LoadedStudy) -> list[Case]:
        spec = study.spec.analysis
        if spec.design == "full_factorial":
            grids = [[(p.path, v) for v in p.values] for p in spec.parameters]
            samples = [dict(combination) for combination in itertools.product(*grids)]
        else:
            samples = _latin_hypercube(spec.parameters, spec.samples, spec.seed)
        runs = [(sample, phi, alpha) for sample in samples for phi in spec.phi_st_deg
                for alpha in spec.alpha_deg]
        return [make_case(study, index, "flutter", flutter_parameters(
            alpha, phi, spec.geometry, spec.linearization), sample)
            for index, (sample, phi, alpha) in enumerate(runs)]

    def figures(self, page: ReportPage, flutter: pd.DataFrame) -> None:
        from ..report.plots import sweep_figure  # lazy: matplotlib only when a report is drawn

        parameters = [p["path"] for p in page.study["analysis"].get("parameters", [])]
        page.save(sweep_figure(flutter, parameters), "sweep", "Design-space sensitivity")


FLUTTER, ENVELOPE, SWEEP = Flutter(), Envelope(), Sweep()
