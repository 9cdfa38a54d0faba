"""The parts of a study file that every analysis kind shares: solver settings, executor,
outputs, and the loaded study that travels to the analyses.

The analysis part of the schema belongs to each kind (``tdesign/analyses``); the study file as
a whole is assembled from the registry in ``tdesign/study/study_file.py``.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from typing import TYPE_CHECKING, Annotated, Any, Literal

from pydantic import Field, model_validator

from ..aero.flight import SEA_LEVEL_DENSITY
from ..aeroelastic.unsteady_settings import UnsteadySettings
from .schema_types import Count, Number, PositiveNumber, Strict

# an annotation only: the model file's parser (and the lattice) is not needed at start-up
if TYPE_CHECKING:
    from .model_file import LoadedModel  # noqa: F401 (annotation; not at start-up)

AngleDeg = Annotated[Number, Field(gt=-89.0, lt=89.0)]
Geometry = Literal["initial", "deformed"]
Aerodynamics = Literal["quasi_steady", "unsteady"]
Linearization = Literal["full", "classical", "corrected", "exact"]
SizingLinearization = Literal["full", "classical", "corrected"]


_UNSTEADY = UnsteadySettings()      # the defaults: one source


class UnsteadySpec(Strict):
    """The Q(k) table and its rational approximation (``aerodynamics: unsteady``)."""

    reduced_frequency_max: Annotated[Number, Field(gt=0.0, le=10.0)] = Field(
        _UNSTEADY.reduced_frequency_max, description="largest reduced frequency k = omega b / U "
        "of the table (b: the model's reference half chord)")
    n_reduced_frequencies: Annotated[int, Field(ge=4, le=64)] = Field(
        _UNSTEADY.n_reduced_frequencies, description="reduced frequencies in the table, "
        "quadratic from 0")
    mach: Annotated[Number, Field(ge=0.0, lt=1.0)] = Field(
        _UNSTEADY.mach, description="freestream Mach number of every aerodynamic model: "
        "Prandtl-Glauert in the vortex lattice, the doublet-lattice kernel (subsonic)")
    rfa_lags: Annotated[int, Field(ge=0, le=12)] = Field(
        _UNSTEADY.rfa_lags, description="lag terms of Roger's rational approximation")
    rfa_tolerance: Annotated[Number, Field(gt=0.0, lt=1.0)] = Field(
        _UNSTEADY.rfa_tolerance, description="largest relative fit error accepted")

    def settings(self) -> UnsteadySettings:
        return UnsteadySettings(**self.model_dump())


class SettingsSpec(Strict):
    speed_max_mps: PositiveNumber = Field(60.0, description="upper end of the flutter sweep")
    speed_min_mps: PositiveNumber | None = Field(None, description="lower end of the sweep "
                                                 "(default speed_max / n_speeds)")
    n_speeds: Annotated[int, Field(ge=2, le=2000)] = Field(60, description="sweep points")
    n_modes: Count = Field(16, description="modes in the modal basis")
    damping: Annotated[Number, Field(ge=0.0, lt=1.0)] = Field(
        0.01, description="structural damping ratio of every mode")
    density_kgpm3: PositiveNumber = Field(SEA_LEVEL_DENSITY, description="air density "
                                          "(kg/m^3)")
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
    aerodynamics: Aerodynamics = Field(
        "quasi_steady", description="quasi_steady (the paper's, eq. 16) or unsteady (doublet "
        "lattice plus the steady-load terms, p-k with a rational-approximation check)")
    unsteady: UnsteadySpec = Field(default_factory=UnsteadySpec,
                                   description="the unsteady forces' table")
    full_sweep: bool = Field(False, description="deformed geometry: solve the whole speed "
                             "grid for the V-g table and a divergence above flutter (default: "
                             "stride where damped, stop one grid speed past the crossing)")
    dense_sweep_to_mps: PositiveNumber | None = Field(
        None, description="deformed geometry: solve every grid speed below this one and "
        "stride above it only (the V-g table of a damping margin up to V_D)")

    @model_validator(mode="after")
    def _range(self) -> "SettingsSpec":
        if self.speed_min_mps is not None and self.speed_min_mps >= self.speed_max_mps:
            raise ValueError("speed_min_mps must be below speed_max_mps")
        return self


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


@dataclass(frozen=True)
class LoadedStudy:
    """A validated study with its model (overrides applied) and the data behind both."""

    path: str
    spec: Any                 # the StudySpec (tdesign.study.study_file)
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

