"""The study YAML file: which model, which analysis, settings, executor and outputs.

The ``analysis:`` part is a union of the registered kinds' schemas, tagged by ``kind``
(:mod:`tdesign.analyses`).  A study is validated whole -- its model, its parameter overrides,
the control names it uses and the checks of its kind -- before anything runs.
"""

from __future__ import annotations

import copy
import functools
import math
import re
from pathlib import Path
from typing import Annotated, Union

from pydantic import Field, create_model, field_validator

from ..aero.analysis import check_geometry_clearance
from ..analyses import KINDS
from ..analyses.base import AnalysisKind, CheckContext
from ..errors import InputError
from ..io.model_file import LoadedModel, model_from_data
from ..io.overrides import OverrideError, apply_overrides
from ..io.schema_types import Number, Strict
from ..io.study_schema import ExecutorSpec, LoadedStudy, OutputsSpec, SettingsSpec
from ..io.yaml_io import YamlDocument

_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")


class _StudyFields(Strict):
    name: str = Field("study", description="study name used in reports and file names")
    description: str = Field("", description="free text")
    model: str = Field(min_length=1, description="model file, relative to the study file")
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


@functools.cache
def _study_schema(kinds: tuple[str, ...]) -> type[Strict]:
    """The study file's schema with ``analysis:`` the union of the registered kinds'."""
    schemas = tuple(KINDS[name].schema for name in kinds)
    analysis = (Annotated[Union[schemas], Field(discriminator="kind")] if len(schemas) > 1
                else schemas[0])
    return create_model("StudySpec", __base__=_StudyFields, analysis=(analysis, Field(
        description="what to compute; `kind` selects the analysis")))


def study_schema() -> type[Strict]:
    """The study schema of the kinds registered now (:func:`tdesign.analyses.register`)."""
    return _study_schema(tuple(KINDS))


StudySpec = study_schema()


def _valid(data: dict, overrides: dict, source: str) -> bool:
    try:
        model_from_data(apply_overrides(data, overrides), source)
    except (InputError, OverrideError):
        return False
    return True


def _check_settings_clearance(model: LoadedModel, kind: AnalysisKind, analysis,
                              document: YamlDocument) -> None:
    """Every stabilizer setting the study visits must give a lattice whose surfaces neither
    cross nor graze: refused before anything runs, naming the setting."""
    settings = kind.stabilizer_settings_deg(analysis)
    if not settings or not any(s.setting is not None for s in model.geometry.surfaces):
        return
    names = tuple(s.name for s in model.geometry.surfaces if s.setting is not None)
    for value in sorted(set(settings)):
        try:
            check_geometry_clearance(model.geometry.with_setting_angle(names,
                                                                       math.radians(value)))
        except InputError as error:
            raise document.error(f"at phi_st = {value:g} deg: {error.message}",
                                 ("analysis", "phi_st_deg")) from None


def _load_model(document: YamlDocument, spec, model_path: Path
                ) -> tuple[dict, LoadedModel]:
    """The model data with the study's overrides applied, and the model built from it."""
    raw = YamlDocument(model_path).data
    try:
        data = apply_overrides(raw, spec.overrides)
    except OverrideError as error:
        raise document.error(str(error), ("overrides", error.path)) from None
    try:
        return data, model_from_data(data, str(model_path))
    except InputError as error:
        if not spec.overrides:
            raise
        culprit = next((path for path, value in spec.overrides.items()
                        if not _valid(raw, {path: value}, str(model_path))), None)
        raise document.error(f"makes the model invalid: {error.field}: {error.message}",
                             ("overrides", culprit) if culprit else ("overrides",)) from None


def _check_common(document: YamlDocument, spec, kind: AnalysisKind,
                  model: LoadedModel) -> None:
    """What every kind shares: controls named, checks that apply, symmetry, structure."""
    analysis = spec.analysis
    known = {c.name for s in model.geometry.surfaces for c in s.controls} | {
        c.family for s in model.geometry.surfaces for c in s.controls}
    for name in getattr(analysis, "deflections_deg", {}):
        if name not in known:
            raise document.error(f"no control surface named {name!r} in the model (known: "
                                 f"{', '.join(sorted(known)) or 'none'})",
                                 ("analysis", "deflections_deg", name))
    for name in ("convergence_modes", "convergence_mesh"):
        if getattr(spec.outputs, name) is not None and not kind.flutter_checks:
            raise document.error(f"a {kind.name} analysis has no flutter case to check",
                                 ("outputs", name))
    check = spec.outputs.convergence_modes
    if check is not None and check <= spec.settings.n_modes:
        raise document.error(f"expected more modes than settings.n_modes = "
                             f"{spec.settings.n_modes}", ("outputs", "convergence_modes"))
    if spec.settings.symmetry != "all" and not kind.symmetric_modes_allowed:
        raise document.error(f"a {kind.name} analysis searches flutter of all modes: "
                             "expected `all`", ("settings", "symmetry"))
    sideslips = getattr(analysis, "beta_deg", 0.0)
    sideslips = sideslips if isinstance(sideslips, list) else [sideslips]
    if spec.settings.symmetry != "all" and (any(sideslips)
                                            or getattr(analysis, "deflections_deg", None)):
        raise document.error(f"flutter of the {spec.settings.symmetry} modes alone needs a "
                             "symmetric condition (no sideslip, no control deflection)",
                             ("settings", "symmetry"))
    if kind.needs_structure and model.structure is None:
        raise document.error(f"a {kind.name} analysis needs a model with a `structure:` "
                             "part", ("model",))
    if kind.setting_needs_surface and any(v != 0.0 for v in kind.stabilizer_settings_deg(
            analysis)) and not any(s.setting is not None for s in model.geometry.surfaces):
        raise document.error("phi_st_deg needs a surface with a `setting` in the model",
                             ("analysis", "phi_st_deg"))


def load_study(path: str | Path) -> LoadedStudy:
    """Load and validate a study file, its model and its overrides."""
    document = YamlDocument(path)
    spec = document.validate(study_schema())
    model_path = Path(path).parent / spec.model
    if not model_path.is_file():
        raise document.error(f"model file {spec.model!r} not found next to the study file",
                             ("model",))
    data, model = _load_model(document, spec, model_path)
    kind = KINDS[spec.analysis.kind]
    _check_common(document, spec, kind, model)
    kind.check(CheckContext(spec=spec, model=model, data=data, model_path=str(model_path),
                            error=document.error))
    _check_settings_clearance(model, kind, spec.analysis, document)
    return LoadedStudy(path=str(path), spec=spec, model=model, model_data=copy.deepcopy(data),
                       model_path=str(model_path))
