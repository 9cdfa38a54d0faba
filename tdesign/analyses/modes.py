"""``modes``: natural modes and the mass breakdown of a model's structure."""

from __future__ import annotations

import math
from typing import Literal

import pandas as pd
from pydantic import Field

from ..coupling.model import AeroelasticModel
from ..io.schema_types import Count, Strict
from ..io.study_schema import AngleDeg, LoadedStudy
from ..structure.modes import ModalResult, mass_breakdown, modal_analysis
from .base import AnalysisKind, Case, CaseInput, Outcome, ReportPage, make_case


class ModesAnalysisSpec(Strict):
    """Natural modes and mass breakdown."""

    kind: Literal["modes"]
    count: Count = Field(12, description="number of modes")
    phi_st_deg: AngleDeg = Field(0.0, description="stabilizer setting (deg)")


def analyse(model: AeroelasticModel, count: int, phi_st: float = 0.0
            ) -> tuple[ModalResult, pd.DataFrame]:
    """The ``count`` lowest modes of ``model`` at stabilizer setting ``phi_st`` [rad] (an
    unrestrained structure is an input error) and its mass breakdown."""
    result = modal_analysis(model.with_setting(phi_st).structure, count)
    result.check_restrained()
    return result, mass_breakdown(result.assembly)


class Modes(AnalysisKind):
    name = "modes"
    schema = ModesAnalysisSpec
    scalar_outputs = ("total_mass_kg",)

    def cases(self, study: LoadedStudy) -> list[Case]:
        spec = study.spec.analysis
        return [make_case(study, 0, "modes", {"count": spec.count,
                                              "phi_st_deg": spec.phi_st_deg})]

    def evaluate(self, case: CaseInput) -> Outcome:
        result, breakdown = analyse(case.model.aeroelastic(), case.parameters["count"],
                                    math.radians(case.parameters["phi_st_deg"]))
        return Outcome("ok", f"{len(result.omega)} modes", {
            "modes": result.to_dataframe().to_dict(orient="records"),
            "total_mass_kg": float(breakdown.total_kg.sum()),
            "mass_breakdown": breakdown.to_dict(orient="records")})

    def tables(self, records: list[dict]) -> dict[str, pd.DataFrame]:
        if records and records[0]["outputs"]:
            return {"modes": pd.DataFrame(records[0]["outputs"]["modes"])}
        return {}

    def report(self, page: ReportPage) -> None:
        modes = page.csv("modes")
        if modes is not None:
            page.tables.append(("Modes", modes))


KIND = Modes()
