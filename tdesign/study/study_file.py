"""The study YAML file: which model, which analysis, settings, executor and outputs.

Every analysis kind is a member of a union tagged by ``kind``.  A study is validated whole --
including its model, its parameter overrides and the control names it uses -- before anything
runs.
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Literal, Union

from pydantic import Field, field_validator, model_validator

from ..aero.analysis import check_geometry_clearance
from ..errors import InputError
from .model_file import LoadedModel, model_from_data
from .overrides import apply_overrides, OverrideError, scaled_fields
from .schema_types import Count, Number, PositiveNumber, Strict
from .yaml_io import YamlDocument

AngleDeg = Annotated[Number, Field(gt=-89.0, lt=89.0)]
Geometry = Literal["initial", "deformed"]
Linearization = Literal["full", "classical", "corrected", "exact"]
SizingLinearization = Literal["full", "classical", "corrected"]


class SettingsSpec(Strict):
    speed_max_mps: PositiveNumber = Field(60.0, description="upper end of the flutter sweep")
    speed_min_mps: PositiveNumber | None = Field(None, description="lower end of the sweep "
                                                 "(default speed_max / n_speeds)")
    n_speeds: Annotated[int, Field(ge=2, le=2000)] = Field(60, description="sweep points")
    n_modes: Count = Field(16, description="modes in the modal basis")
    damping: Annotated[Number, Field(ge=0.0, lt=1.0)] = Field(
        0.01, description="structural damping ratio of every mode")
    density_kgpm3: PositiveNumber = Field(1.225, description="air density (kg/m^3)")
    tolerance: Annotated[Number, Field(gt=0.0, lt=0.1)] = Field(
        1e-4, description="relative tolerance of the critical speed")
    symmetry: Literal["all", "antisymmetric", "symmetric"] = Field(
        "all", description="flutter of all modes, or of the modes of one symmetry about 0xy "
        "among the n_modes (exact in a symmetric condition: no sideslip, no deflection)")
    mesh_refinement: Annotated[Number, Field(gt=0.0, le=8.0)] = Field(
        1.0, description="every panel count of the model times this factor (rounded)")
    vortex_core_fraction: Annotated[Number, Field(gt=0.0, le=0.25)] | None = Field(
        None, description="vortex-core radius as a fraction of the smaller panel dimension "
        "(default: the model's)")

    @model_validator(mode="after")
    def _range(self) -> "SettingsSpec":
        if self.speed_min_mps is not None and self.speed_min_mps >= self.speed_max_mps:
            raise ValueError("speed_min_mps must be below speed_max_mps")
        return self


class AeroAnalysisSpec(Strict):
    """Steady vortex-lattice analysis over a grid of flight conditions (a polar)."""

    kind: Literal["aero"] = "aero"
    speed_mps: PositiveNumber = Field(description="freestream speed (m/s)")
    density_kgpm3: PositiveNumber = Field(1.225, description="air density (kg/m^3)")
    alpha_deg: list[AngleDeg] = Field(min_length=1, description="angles of attack (deg)")
    beta_deg: list[AngleDeg] = Field([0.0], min_length=1, description="sideslip angles (deg)")
    deflections_deg: dict[str, Number] = Field(default_factory=dict,
                                               description="control deflections (deg) by name")


class ModesAnalysisSpec(Strict):
    """Natural modes and mass breakdown."""

    kind: Literal["modes"]
    count: Count = Field(12, description="number of modes")
    phi_st_deg: AngleDeg = Field(0.0, description="stabilizer setting (deg)")


class StaticAnalysisSpec(Strict):
    """Static aeroelastic equilibrium at one or more speeds."""

    kind: Literal["static"]
    speed_mps: list[PositiveNumber] = Field(min_length=1, description="speeds (m/s)")
    alpha_deg: AngleDeg = Field(0.0, description="angle of attack (deg)")
    beta_deg: AngleDeg = Field(0.0, description="sideslip (deg)")
    phi_st_deg: AngleDeg = Field(0.0, description="stabilizer setting (deg)")
    method: Literal["modal", "full"] = Field("modal", description="modal or all FE DOFs")
    deflections_deg: dict[str, Number] = Field(default_factory=dict, description="(deg)")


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


class FrequencyTargetSpec(Strict):
    symmetry: Literal["symmetric", "antisymmetric", "any"] = Field(
        "any", description="symmetry about 0xy of the mode to match")
    description: str = Field(min_length=1, description="mode description as tdesign labels "
                             "it, e.g. `bending of fin`, `in-plane of stabilizer`")
    frequency_hz: PositiveNumber = Field(description="target frequency (Hz)")
    configuration: dict[str, float] = Field(
        default_factory=dict, description="model changes (parameter paths) under which this "
        "target was measured, e.g. an actuator stiffness of 0 for the free-hinge spectrum")
    tuned_by: str | None = Field(None, description="name of the calibration parameter that "
                                 "mainly sets this frequency (for the guided stage)")
    tuned_power: float = Field(0.5, description="d log f / d log(parameter) assumed by the "
                               "guided stage: +0.5 for a stiffness, -0.5 for a mass or inertia")


class StaticTargetSpec(Strict):
    speed_mps: PositiveNumber = Field(description="speed of the static solution (m/s)")
    alpha_deg: AngleDeg = Field(0.0, description="angle of attack (deg)")
    phi_st_deg: AngleDeg = Field(0.0, description="stabilizer setting (deg)")
    surface: str = Field(min_length=1, description="surface whose tip displacement is matched")
    component: Literal["dx_m", "dy_m", "dz_m"] = Field("dy_m", description="tip component")
    target_m: Number = Field(description="target tip displacement (m)")
    weight: PositiveNumber = Field(1.0, description="weight against one frequency")
    method: Literal["modal", "full"] = Field(
        "full", description="static solution the target is met on: full (all FE DOFs, the "
        "converged one: in-plane stabilizer deformation needs many modes) or modal "
        "(settings.n_modes modes)")
    fit_by: str | None = Field(None, description="name of a `scale` parameter that scales "
                               "every stiffness and mass together: frequencies cannot see "
                               "it, so it is left out of the frequency fit and set "
                               "afterwards to meet this target (a few static solves)")


class CalibrationParameterSpec(Strict):
    """One searched number: a model field itself, or a factor on a group of fields."""

    name: str | None = Field(None, description="name in reports (default: the path)")
    path: str | None = Field(None, min_length=1, description="model field (parameter path), "
                             "> 0, searched between min and max")
    scale: list[str] | None = Field(None, min_length=1, description="model fields (paths, "
                                    "`[*]` allowed) multiplied by one factor, searched between "
                                    "min and max; their distribution is kept")
    min: PositiveNumber = Field(description="lower bound (of the value, or of the factor)")
    max: PositiveNumber = Field(description="upper bound")

    @model_validator(mode="after")
    def _one_kind(self) -> "CalibrationParameterSpec":
        if (self.path is None) == (self.scale is None):
            raise ValueError("give either `path` or `scale`")
        if self.scale is not None and not self.min <= 1.0 <= self.max:
            raise ValueError("a scale factor starts at 1: min <= 1 <= max")
        return self


class GlobalSearchSpec(Strict):
    """A differential-evolution stage before the least-squares polish."""

    generations: Count = Field(30, description="generations at most")
    population: Count = Field(6, description="population per searched number")
    seed: int = Field(0, description="random seed (the search is reproducible)")


class CalibrationAnalysisSpec(Strict):
    """Least squares on model parameters to published frequencies (and a static deflection)."""

    kind: Literal["calibration"]
    parameters: list[CalibrationParameterSpec] = Field(min_length=1, description="varied "
                                                       "fields, searched on a log scale")
    frequencies: list[FrequencyTargetSpec] = Field(min_length=1, description="targets; the "
                                                   "k-th target with a description matches "
                                                   "the k-th such mode")
    static: StaticTargetSpec | None = Field(None, description="static tip-deflection target")
    complete: bool = Field(False, description="the targets list every mode of their "
                           "symmetry up to the highest of them (as a modal test would): any "
                           "other mode below it adds log(top / f) to a residual per symmetry")
    guided_steps: Annotated[int, Field(ge=0)] = Field(
        0, description="steps of the guided stage before the polish: each frequency target "
        "with a `tuned_by` parameter scales it by (target / computed)^(1 / tuned_power), "
        "damped; the best design by the least-squares objective, the start included, is "
        "kept")
    guided_damping: Annotated[Number, Field(gt=0.0, le=1.0)] = Field(
        0.6, description="fraction of the full step the guided stage takes")
    global_search: GlobalSearchSpec | None = Field(
        None, description="differential evolution over the bounds first (mode matching makes "
        "the residual jump where modes trade places, so a local search stalls)")
    n_modes: Count = Field(24, description="modes computed for the matching")
    max_evaluations: Count = Field(300, description="model evaluations at most")

    @model_validator(mode="after")
    def _bounds(self) -> "CalibrationAnalysisSpec":
        for index, parameter in enumerate(self.parameters):
            if parameter.min >= parameter.max:
                raise ValueError(f"parameters[{index}]: min must be below max")
        names = {p.name for p in self.parameters if p.name}
        for index, target in enumerate(self.frequencies):
            if target.tuned_by is not None and target.tuned_by not in names:
                raise ValueError(f"frequencies[{index}].tuned_by: no parameter named "
                                 f"{target.tuned_by!r}")
            if target.tuned_power == 0.0:
                raise ValueError(f"frequencies[{index}].tuned_power must not be 0")
        fit_by = self.static.fit_by if self.static else None
        if fit_by is not None and not any(p.name == fit_by and p.scale
                                          for p in self.parameters):
            raise ValueError(f"static.fit_by: no `scale` parameter named {fit_by!r}")
        return self


Driver = Literal["slsqp", "trust-constr", "ipopt", "scp"]


class DesignVariableSpec(Strict):
    """One design variable: a number that sets one or several (linked) model fields."""

    name: str | None = Field(None, description="name in reports (default: the path)")
    path: str | None = Field(None, description="model field it sets (see Sizing)")
    paths: list[str] | None = Field(None, min_length=1, description="several fields set to "
                                    "the same value (linked), instead of `path`")
    min: Annotated[Number, Field(ge=0.0)] = Field(description="lower bound")
    max: PositiveNumber = Field(description="upper bound")
    initial: Number | None = Field(None, description="starting value (default: the model's)")

    @model_validator(mode="after")
    def _one_path(self) -> "DesignVariableSpec":
        if (self.path is None) == (self.paths is None):
            raise ValueError("give either `path` or `paths`")
        if self.min >= self.max:
            raise ValueError("min must be below max")
        return self


class _EnvelopeSizingSpec(Strict):
    """What sizing and Pareto studies share: variables, envelope, search and driver limits."""

    variables: list[DesignVariableSpec] = Field(min_length=1, description="design variables")
    alpha_deg: list[AngleDeg] = Field(min_length=1, description="envelope angles of attack")
    phi_st_deg: list[AngleDeg] = Field(min_length=1, description="envelope settings (deg)")
    linearization: SizingLinearization = Field(
        "full", description="full, classical or corrected (exact has no gradients on "
        "physical DOFs)")
    speed_max_mps: PositiveNumber | None = Field(None, description="upper end of each "
                                                 "critical-speed search (default 1.5 V_req)")
    n_speeds: Annotated[int, Field(ge=4, le=400)] = Field(40, description="search grid points")
    max_iterations: Count = Field(60, description="driver iterations per basis")
    basis_updates: Annotated[int, Field(ge=0, le=20)] = Field(
        6, description="refreshes of the Ritz basis at the optimum, at most")

    def _check_speed_max(self, required: float) -> None:
        if self.speed_max_mps is not None and self.speed_max_mps <= required:
            raise ValueError(f"speed_max_mps must exceed the required speed {required:g} m/s")


class SizingAnalysisSpec(_EnvelopeSizingSpec):
    """Minimum mass with the critical speed above the target over an alpha x phi_st grid."""

    kind: Literal["sizing"]
    target_speed_mps: PositiveNumber = Field(description="V_target (m/s)")
    margin: Annotated[Number, Field(ge=0.0, lt=1.0)] = Field(
        0.0, description="required V >= (1 + margin) V_target")
    drivers: list[Driver] = Field(["slsqp"], min_length=1, description="slsqp, trust-constr, "
                                  "ipopt, scp: each sizes on the initial geometry")
    deformed_drivers: list[Driver] = Field(default_factory=list, description="drivers that "
                                           "also size with the static deformation included")
    deformed_start: Literal["initial_optimum", "baseline"] = Field(
        "initial_optimum", description="where a deformed-geometry run starts: the "
        "initial-geometry optimum of the same driver (of the first driver if that one does "
        "not size on the initial geometry), or the baseline")

    @model_validator(mode="after")
    def _speeds(self) -> "SizingAnalysisSpec":
        self._check_speed_max((1.0 + self.margin) * self.target_speed_mps)
        if len(set(self.drivers)) != len(self.drivers):
            raise ValueError("drivers: each driver once")
        return self


class ActuatorSweepSpec(Strict):
    """The epsilon-constraint sweep on actuator stiffness: its upper bound, point by point."""

    variables: list[str] = Field(min_length=1, description="names of the actuator-stiffness "
                                 "variables the bound applies to")
    max_nmprad: list[PositiveNumber] = Field(min_length=2, description="upper bounds (N m/rad)")


class ParetoAnalysisSpec(_EnvelopeSizingSpec):
    """Epsilon-constraint fronts: minimum mass against the required speed and against an
    upper bound on actuator stiffness; each point a sizing run warm-started from a
    neighbour."""

    kind: Literal["pareto"]
    required_speeds_mps: list[PositiveNumber] | None = Field(
        None, min_length=2, description="the required flutter speeds of the mass-vs-speed "
        "front (m/s; no margin applied)")
    actuator_sweep: ActuatorSweepSpec | None = Field(
        None, description="the mass-vs-actuator-bound front, at (1 + margin) target_speed")
    target_speed_mps: PositiveNumber | None = Field(None, description="V_target of the "
                                                    "actuator sweep (m/s)")
    margin: Annotated[Number, Field(ge=0.0, lt=1.0)] = Field(
        0.0, description="actuator sweep: required V >= (1 + margin) V_target")
    driver: Driver = Field("slsqp", description="the driver of every front point")
    geometry: Geometry = Field("initial", description="initial or deformed (static "
                               "deformation included)")
    chains: Annotated[int, Field(ge=1, le=64)] = Field(
        2, description="warm-start chains per sweep, run in parallel")
    repair_rounds: Annotated[int, Field(ge=0, le=5)] = Field(
        2, description="re-runs of points that a harder point's design beats")

    @model_validator(mode="after")
    def _sweeps(self) -> "ParetoAnalysisSpec":
        if self.required_speeds_mps is None and self.actuator_sweep is None:
            raise ValueError("give required_speeds_mps, actuator_sweep or both")
        if self.required_speeds_mps is not None:
            if len(set(self.required_speeds_mps)) != len(self.required_speeds_mps):
                raise ValueError("required_speeds_mps: each speed once")
            self._check_speed_max(max(self.required_speeds_mps))
        if self.actuator_sweep is not None:
            if self.target_speed_mps is None:
                raise ValueError("actuator_sweep needs target_speed_mps")
            self._check_speed_max((1.0 + self.margin) * self.target_speed_mps)
            names = [v.name for v in self.variables]
            for name in self.actuator_sweep.variables:
                if name not in names:
                    raise ValueError(f"actuator_sweep: no design variable named {name!r} "
                                     f"(variables: {', '.join(str(n) for n in names)})")
            if len(set(self.actuator_sweep.max_nmprad)) != len(self.actuator_sweep.max_nmprad):
                raise ValueError("actuator_sweep.max_nmprad: each bound once")
        return self


AnalysisSpec = Annotated[Union[AeroAnalysisSpec, ModesAnalysisSpec, StaticAnalysisSpec,
                               FlutterAnalysisSpec, EnvelopeAnalysisSpec, SweepAnalysisSpec,
                               CalibrationAnalysisSpec, SizingAnalysisSpec,
                               ParetoAnalysisSpec],
                         Field(discriminator="kind")]


class ExecutorSpec(Strict):
    kind: Literal["local", "dask"] = Field("local", description="local processes or a Dask "
                                           "distributed cluster")
    workers: Annotated[int, Field(ge=1, le=256)] = Field(1, description="local worker "
                                                         "processes (1: in this process)")
    scheduler: str | None = Field(None, description="Dask scheduler address (kind: dask)")

    @model_validator(mode="after")
    def _scheduler(self) -> "ExecutorSpec":
        if self.kind == "dask" and not self.scheduler:
            raise ValueError("a dask executor needs a scheduler address")
        return self


class PublishedReferenceSpec(Strict):
    """Published figures an envelope is compared with in the report."""

    source: str = Field("", description="where the figures come from")
    speed_limit_mps: PositiveNumber | None = Field(None, description="highest tested speed")
    frequency_ranges_hz: dict[str, Annotated[list[PositiveNumber],
                                             Field(min_length=2, max_length=2)]] = Field(
        default_factory=dict, description="named flutter-frequency ranges [low, high] (Hz)")


class MeshConvergenceSpec(Strict):
    refinements: list[Annotated[Number, Field(gt=0.0, le=8.0)]] = Field(
        [1.0, 2.0, 3.0], min_length=2, description="mesh refinement factors the critical case "
        "runs on (the study's settings.mesh_refinement among them is not run again); three "
        "or more give a Richardson estimate with its observed order")
    core_fractions: list[Annotated[Number, Field(gt=0.0, le=0.25)]] = Field(
        [0.02, 0.1], description="vortex-core fractions the critical case runs on, at the "
        "study's refinement")

    @model_validator(mode="after")
    def _distinct(self) -> "MeshConvergenceSpec":
        if len(set(self.refinements)) != len(self.refinements):
            raise ValueError("refinements: each factor once")
        return self


class OutputsSpec(Strict):
    tables: list[Literal["csv", "parquet"]] = Field(["csv", "parquet"],
                                                    description="table formats")
    report: list[Literal["html", "markdown"]] = Field(["html", "markdown"],
                                                      description="report formats")
    vg_cases: Annotated[int, Field(ge=0, le=50)] = Field(
        3, description="V-g / V-f figures in the report: the cases with the lowest flutter "
                       "speed")
    reference: PublishedReferenceSpec | None = Field(None, description="published figures "
                                                     "to compare an envelope with")
    convergence_modes: Count | None = Field(
        None, description="re-run the case with the lowest flutter speed on this many modes "
        "(more than settings.n_modes) and report how the critical speed changes")
    convergence_mesh: MeshConvergenceSpec | None = Field(
        None, description="re-run the case with the lowest flutter speed on refined meshes "
        "and other vortex cores; mesh_convergence.csv with a Richardson estimate")


_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")


class StudySpec(Strict):
    name: str = Field("study", description="study name used in reports and file names")
    description: str = Field("", description="free text")
    model: str = Field(min_length=1, description="model file, relative to the study file")
    analysis: AnalysisSpec = Field(description="what to compute; `kind` selects the analysis")
    overrides: dict[str, Number] = Field(default_factory=dict, description="model fields set "
                                         "before anything runs (parameter paths)")
    settings: SettingsSpec = Field(default_factory=SettingsSpec, description="solver settings")
    executor: ExecutorSpec = Field(default_factory=ExecutorSpec, description="where cases run")
    outputs: OutputsSpec = Field(default_factory=OutputsSpec, description="what is written")

    @field_validator("name")
    @classmethod
    def _safe_name(cls, value: str) -> str:
        if not _NAME.match(value) or ".." in value:
            raise ValueError("use letters, digits, '_', '-' and '.' only (no path)")
        return value


@dataclass(frozen=True)
class LoadedStudy:
    """A validated study with its model (overrides applied) and the data behind both."""

    path: str
    spec: StudySpec
    model: LoadedModel
    model_data: dict
    model_path: str

    @property
    def study_hash(self) -> str:
        """What the stored cases depend on: everything but ``outputs`` (formats, figures and
        the convergence checks, whose re-runs are cases with keys of their own), so adding a
        check to a finished study reuses its cases."""
        return _digest(self.spec.model_dump(mode="json", exclude={"outputs"}))

    @property
    def model_hash(self) -> str:
        return _digest(self.model_data)


def _digest(data) -> str:
    return hashlib.sha256(json.dumps(data, sort_keys=True, default=str).encode()).hexdigest()


def _valid(data: dict, overrides: dict, source: str) -> bool:
    try:
        model_from_data(apply_overrides(data, overrides), source)
    except (InputError, OverrideError):
        return False
    return True


def _check_settings_clearance(model: LoadedModel, analysis, document: YamlDocument) -> None:
    """Every stabilizer setting the study visits must give a lattice whose surfaces neither
    cross nor graze: refused before anything runs, naming the setting."""
    settings = getattr(analysis, "phi_st_deg", None)
    if settings is None or not any(s.setting is not None for s in model.geometry.surfaces):
        return
    names = tuple(s.name for s in model.geometry.surfaces if s.setting is not None)
    for value in sorted(set(settings if isinstance(settings, list) else [settings])):
        try:
            check_geometry_clearance(model.geometry.with_setting_angle(names,
                                                                       math.radians(value)))
        except InputError as error:
            raise document.error(f"at phi_st = {value:g} deg: {error.message}",
                                 ("analysis", "phi_st_deg")) from None


def load_study(path: str | Path) -> LoadedStudy:
    """Load and validate a study file, its model and its overrides."""
    document = YamlDocument(path)
    spec = document.validate(StudySpec)
    model_path = Path(path).parent / spec.model
    if not model_path.is_file():
        raise document.error(f"model file {spec.model!r} not found next to the study file",
                             ("model",))
    raw = YamlDocument(model_path).data
    try:
        data = apply_overrides(raw, spec.overrides)
    except OverrideError as error:
        raise document.error(str(error), ("overrides", error.path)) from None
    try:
        model = model_from_data(data, str(model_path))
    except InputError as error:
        if not spec.overrides:
            raise
        culprit = next((path for path, value in spec.overrides.items()
                        if not _valid(raw, {path: value}, str(model_path))), None)
        raise document.error(f"makes the model invalid: {error.field}: {error.message}",
                             ("overrides", culprit) if culprit else ("overrides",)) from None
    analysis = spec.analysis
    known = {c.name for s in model.geometry.surfaces for c in s.controls} | {
        c.family for s in model.geometry.surfaces for c in s.controls}
    for name in getattr(analysis, "deflections_deg", {}):
        if name not in known:
            raise document.error(f"no control surface named {name!r} in the model (known: "
                                 f"{', '.join(sorted(known)) or 'none'})",
                                 ("analysis", "deflections_deg", name))
    check = spec.outputs.convergence_modes
    for name in ("convergence_modes", "convergence_mesh"):
        kinds = ("flutter", "envelope", "sweep", "sizing", "pareto")
        if getattr(spec.outputs, name) is not None and analysis.kind not in kinds:
            raise document.error(f"a {analysis.kind} analysis has no flutter case to check",
                                 ("outputs", name))
    if check is not None and check <= spec.settings.n_modes:
        raise document.error(f"expected more modes than settings.n_modes = "
                             f"{spec.settings.n_modes}", ("outputs", "convergence_modes"))
    if spec.settings.symmetry != "all" and analysis.kind in ("sizing", "pareto"):
        raise document.error(f"a {analysis.kind} analysis searches flutter of all modes: "
                             "expected `all`", ("settings", "symmetry"))
    sideslips = getattr(analysis, "beta_deg", 0.0)
    sideslips = sideslips if isinstance(sideslips, list) else [sideslips]
    if spec.settings.symmetry != "all" and (any(sideslips)
                                            or getattr(analysis, "deflections_deg", None)):
        raise document.error(f"flutter of the {spec.settings.symmetry} modes alone needs a "
                             "symmetric condition (no sideslip, no control deflection)",
                             ("settings", "symmetry"))
    if analysis.kind not in ("aero",) and model.structure is None:
        raise document.error(f"a {analysis.kind} analysis needs a model with a `structure:` "
                             "part", ("model",))
    if analysis.kind in ("sweep", "calibration"):
        for index, parameter in enumerate(analysis.parameters):
            probe = (parameter.values[0] if getattr(parameter, "values", None)
                     else parameter.min)
            try:
                changes = ({parameter.path: probe} if getattr(parameter, "path", None)
                           else scaled_fields(data, parameter.scale, probe))
                model_from_data(apply_overrides(data, changes), str(model_path))
            except OverrideError as error:
                raise document.error(str(error), ("analysis", "parameters", index, "path")) \
                    from None
            except InputError as error:
                raise document.error(f"makes the model invalid: {error.field}: "
                                     f"{error.message}",
                                     ("analysis", "parameters", index, "path")) from None
    if analysis.kind == "calibration" and analysis.static and analysis.static.fit_by:
        from .calibration import overall_scale_problem

        problem = overall_scale_problem(data, str(model_path), analysis.model_dump(mode="json"))
        if problem:
            raise document.error(problem, ("analysis", "static", "fit_by"))
    if analysis.kind in ("sizing", "pareto"):
        from .sizing import check_variables

        check_variables(data, analysis.variables, model.unit_families or {}, document,
                        str(model_path))
    if analysis.kind == "pareto" and analysis.actuator_sweep is not None:
        from .pareto import check_actuator_sweep

        check_actuator_sweep(analysis, document)
    for index, target in enumerate(getattr(analysis, "frequencies", None) or []):
        for target_path, value in target.configuration.items():
            where = ("analysis", "frequencies", index, "configuration", target_path)
            try:
                model_from_data(apply_overrides(data, {target_path: value}), str(model_path))
            except OverrideError as error:
                raise document.error(str(error), where) from None
            except InputError as error:
                raise document.error(f"makes the model invalid: {error.field}: "
                                     f"{error.message}", where) from None
    if analysis.kind in ("static", "flutter", "envelope", "sweep", "modes"):
        settings = [getattr(analysis, "phi_st_deg", 0.0)]
        if isinstance(settings[0], list):
            settings = settings[0]
        if any(v != 0.0 for v in settings) and not any(
                s.setting is not None for s in model.geometry.surfaces):
            raise document.error("phi_st_deg needs a surface with a `setting` in the model",
                                 ("analysis", "phi_st_deg"))
    _check_settings_clearance(model, analysis, document)
    return LoadedStudy(path=str(path), spec=spec, model=model, model_data=copy.deepcopy(data),
                       model_path=str(model_path))
