"""The model YAML file: schema (pydantic), documentation of every field, and loading.

SI units throughout; angles in degrees with a ``_deg`` suffix.  Unknown fields are errors.
The field reference in docs/guide.md is generated from the ``description`` texts below.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Literal

from pydantic import BeforeValidator, Field

from ..aero.lattice import DEFAULT_CORE_FRACTION
from ..errors import InputError
from ..aero.analysis import check_geometry_clearance
from ..geometry.mesh import mesh_surface
from ..geometry.surface import (ControlSurface, Geometry, Junction, LiftingSurface,
                                PanelLayout, ReferenceValues, Section, SurfaceSetting,
                                mirrored_pair)
from ..coupling.model import AeroelasticModel
from ..structure.model import StructuralModel
from .structure_file import StructureSpec, build_structure
from .schema_types import Count, Fraction, Number, Point, PositiveNumber, SpacingName, Strict, number
from .yaml_io import YamlDocument


class SectionSpec(Strict):
    leading_edge_m: Point = Field(description="leading-edge point [x, y, z] (m); x forward, y "
                                              "up, z to starboard")
    chord_m: PositiveNumber = Field(description="chord length (m), > 0; the chord runs aft")
    twist_deg: Number = Field(0.0, description="incidence about the local span direction "
                                               "(deg), positive nose-up w.r.t. the normal")


class ControlSpec(Strict):
    name: str = Field(min_length=1, description="unique control-surface name")
    hinge_chord_fraction: Annotated[float, BeforeValidator(number),
                                    Field(gt=0.0, lt=1.0)] = Field(
        description="hinge position as a fraction of the local chord from the leading edge")
    span_start: Fraction = Field(0.0, description="inboard end, fraction of the surface span")
    span_end: Fraction = Field(1.0, description="outboard end, fraction of the surface span")


class PanelSpec(Strict):
    # the defaults are the geometry's own (one source)
    chordwise: Count = Field(PanelLayout.chordwise, description="chordwise panel count")
    spanwise: Count = Field(PanelLayout.spanwise, description="spanwise panel count")
    chordwise_spacing: SpacingName = Field(PanelLayout.chordwise_spacing,
                                           description="uniform | cosine | sine | sine_start")
    spanwise_spacing: SpacingName = Field(PanelLayout.spanwise_spacing,
                                          description="uniform | cosine (both ends) | sine "
                                          "(clustered at the last section) | sine_start")


class SettingSpec(Strict):
    pivot_m: Point = Field([0.0, 0.0, 0.0], description="a point on the setting axis (m)")
    axis: Point = Field([0.0, 0.0, 1.0], description="setting axis direction; +z with a "
                                                     "positive angle raises the leading edge")
    angle_deg: Number = Field(0.0, description="setting angle (deg), the stabilizer phi_st")


class SurfaceSpec(Strict):
    name: str = Field(min_length=1, description="unique surface name")
    sections: list[SectionSpec] = Field(description="two or more sections in span order")
    panels: PanelSpec = Field(default_factory=PanelSpec, description="panel counts, spacing")
    controls: list[ControlSpec] = Field(default_factory=list,
                                        description="trailing-edge control surfaces")
    setting: SettingSpec | None = Field(None, description="rigid setting rotation")
    mirror: bool = Field(False, description="add the mirror image about the 0xy plane; the "
                                            "halves are named <name>_right and <name>_left")


class ReferenceSpec(Strict):
    area_m2: PositiveNumber = Field(description="reference area (m^2)")
    chord_m: PositiveNumber = Field(description="reference chord (m), pitching moment")
    span_m: PositiveNumber = Field(description="reference span (m), rolling and yawing moment")
    moment_point_m: Point = Field([0.0, 0.0, 0.0], description="moment reference point (m)")


class AerodynamicsSpec(Strict):
    vortex_core_fraction: Annotated[float, BeforeValidator(number), Field(gt=0.0, le=0.25)] = (
        Field(DEFAULT_CORE_FRACTION, description="vortex-core radius as a fraction of the "
                                                 "smaller panel dimension"))


class JunctionSpec(Strict):
    surface: str = Field(min_length=1, description="the surface whose edge follows another's "
                         "at every setting (the fin, which carries the fairing)")
    edge: Literal["root", "tip"] = Field("tip", description="its edge: root (first section) "
                                         "or tip (last section)")
    meets: str = Field(min_length=1, description="the surface it meets, as written (both "
                       "halves of a mirrored surface)")
    meets_edge: Literal["root", "tip"] = Field("root", description="the edge it meets")
    fairing_span_fraction: Annotated[float, BeforeValidator(number), Field(gt=0.0, le=1.0)] = (
        Field(0.1, description="part of the follower's span over which its edge's move onto "
                               "the other edge fades out (no control surface there)"))


class ModelSpec(Strict):
    name: str = Field("model", description="model name used in reports")
    description: str = Field("", description="free text")
    reference: ReferenceSpec | None = Field(None, description="reference values; default: "
                                            "total panel area, summed spans, origin")
    aerodynamics: AerodynamicsSpec = Field(default_factory=AerodynamicsSpec,
                                           description="lattice options")
    surfaces: list[SurfaceSpec] = Field(min_length=1, description="lifting surfaces")
    junctions: list[JunctionSpec] = Field(default_factory=list, description="edges that meet: "
                                          "the follower's edge is fitted to the other "
                                          "surface's edge at every setting (T-tail junction)")
    structure: StructureSpec | None = Field(None, description="beam structure (units, joints, "
                                            "hinges, root)")


@dataclass(frozen=True)
class LoadedModel:
    """A validated model file and the objects built from it.

    ``structure`` is ``None`` for a model without a ``structure:`` part; ``unit_families``
    maps each unit name as written to the unit(s) it became (two for a mirrored unit).
    """

    path: str
    spec: ModelSpec
    geometry: Geometry
    core_fraction: float
    structure: StructuralModel | None = None
    unit_families: dict | None = None

    def aeroelastic(self) -> AeroelasticModel:
        """The geometry and structure as one model; an input error without a structure."""
        if self.structure is None:
            raise InputError("the model has no `structure:` part", file=self.path,
                             field="structure")
        return AeroelasticModel(self.spec.name, self.geometry, self.structure,
                                self.core_fraction)


def _surface(spec: SurfaceSpec) -> tuple[LiftingSurface, ...]:
    surface = LiftingSurface(
        name=spec.name,
        sections=tuple(Section(tuple(s.leading_edge_m), s.chord_m, math.radians(s.twist_deg))
                       for s in spec.sections),
        panels=PanelLayout(spec.panels.chordwise, spec.panels.spanwise,
                           spec.panels.chordwise_spacing, spec.panels.spanwise_spacing),
        controls=tuple(ControlSurface(c.name, c.hinge_chord_fraction, c.span_start, c.span_end)
                       for c in spec.controls),
        setting=None if spec.setting is None else SurfaceSetting(
            tuple(spec.setting.pivot_m), tuple(spec.setting.axis),
            math.radians(spec.setting.angle_deg)))
    surfaces = mirrored_pair(surface) if spec.mirror else (surface,)
    for half in surfaces:
        mesh_surface(half)  # degenerate panels are input errors, found before any analysis
    return surfaces


def geometry_from_spec(spec: ModelSpec, document: YamlDocument | None = None) -> Geometry:
    """Build the geometry; geometry errors are located in the file when ``document`` is given."""
    surfaces: list[LiftingSurface] = []
    for index, surface_spec in enumerate(spec.surfaces):
        try:
            surfaces.extend(_surface(surface_spec))
        except InputError as error:
            raise _located(error, ("surfaces", index), document) from None
    halves = {s.name: ((f"{s.name}_right", f"{s.name}_left") if s.mirror else (s.name,))
              for s in spec.surfaces}
    junctions = []
    for index, j in enumerate(spec.junctions):
        for key in ("surface", "meets"):
            if getattr(j, key) not in halves:
                raise _located(InputError(f"no surface named {getattr(j, key)!r} (surfaces: "
                                          f"{', '.join(halves)})", field=key),
                               ("junctions", index), document)
        if len(halves[j.surface]) != 1:
            raise _located(InputError("a mirrored surface cannot be the follower: name the "
                                      "surface whose edge the halves meet", field="surface"),
                           ("junctions", index), document)
        junctions.append(Junction(j.surface, j.edge, halves[j.meets], j.meets_edge,
                                  j.fairing_span_fraction))
    reference = None
    try:
        if spec.reference is not None:
            r = spec.reference
            reference = ReferenceValues(r.area_m2, r.chord_m, r.span_m, tuple(r.moment_point_m))
        geometry = Geometry(tuple(surfaces), reference, tuple(junctions))
        # junction edges that cannot meet, and surfaces that cross, are input errors too
        check_geometry_clearance(geometry)
        return geometry
    except InputError as error:
        raise _located(error, (), document) from None


def _located(error: InputError, prefix: tuple, document: YamlDocument | None) -> InputError:
    path = prefix + tuple(_split_field(error.field))
    if document is None:
        return error
    return document.error(error.message, path)


def _split_field(field: str | None) -> list:
    parts: list = []
    for piece in (field or "").replace("]", "").split("."):
        if not piece:
            continue
        name, *indices = piece.split("[")
        if name:
            parts.append(name)
        parts.extend(int(i) for i in indices)
    return parts


def load_model(path: str | Path, refinement: float = 1.0,
               core_fraction: float | None = None) -> LoadedModel:
    """Load, validate and build a model file; raises :class:`InputError` naming the field.

    ``refinement`` multiplies every panel count, ``core_fraction`` replaces the model's
    vortex-core fraction (see :func:`mesh_variant`).
    """
    document = YamlDocument(path)
    model = model_from_document(document)   # errors located in the file as written
    if refinement == 1.0 and core_fraction is None:
        return model
    return model_from_data(mesh_variant(document.data, refinement, core_fraction), str(path))


def mesh_variant(data: dict, refinement: float = 1.0,
                 core_fraction: float | None = None) -> dict:
    """Model data with every surface's panel counts times ``refinement`` (rounded, >= 1) and,
    if given, the vortex-core fraction replaced: the lattice of a convergence check.  The
    fairing of a junction and every breakpoint are fractions of the span, so the refined
    lattice describes the same surfaces."""
    if not (isinstance(refinement, (int, float)) and math.isfinite(refinement)
            and refinement > 0):
        raise InputError(f"expected a refinement factor > 0 (got {refinement})",
                         field="mesh_refinement")
    variant = copy.deepcopy(data)
    defaults = PanelSpec()
    for surface in variant.get("surfaces") or []:
        if not isinstance(surface, dict):
            continue
        panels = surface.setdefault("panels", {})
        if not isinstance(panels, dict):
            continue
        for key in ("chordwise", "spanwise"):
            count = panels.get(key, getattr(defaults, key))
            if isinstance(count, int) and not isinstance(count, bool):
                panels[key] = max(1, int(round(count * refinement)))
    if core_fraction is not None:
        aerodynamics = variant.setdefault("aerodynamics", {})
        if isinstance(aerodynamics, dict):
            aerodynamics["vortex_core_fraction"] = float(core_fraction)
    return variant


def model_from_data(data: dict, source: str) -> LoadedModel:
    """Validate and build a model from already-loaded data (e.g. with study overrides);
    errors name ``source`` and the field path."""
    return model_from_document(YamlDocument.from_data(data, source))


def model_from_document(document: YamlDocument) -> LoadedModel:
    path = document.path
    spec = document.validate(ModelSpec)
    geometry = geometry_from_spec(spec, document)
    structure, families = None, None
    if spec.structure is not None:
        structure, families = structure_from_spec(spec, geometry, document)
    return LoadedModel(path=str(path), spec=spec, geometry=geometry,
                       core_fraction=spec.aerodynamics.vortex_core_fraction,
                       structure=structure, unit_families=families)


def structure_from_spec(spec: ModelSpec, geometry: Geometry,
                        document: YamlDocument | None = None):
    """Build the structural model; errors are located under ``structure`` in the file."""
    mirrored = {s.name for s in spec.surfaces if s.mirror}
    try:
        structure, families = build_structure(spec.structure, mirrored)
    except InputError as error:
        raise _located(error, ("structure",), document) from None
    surfaces = {s.name for s in geometry.surfaces}
    for index, unit_spec in enumerate(spec.structure.units):
        for unit_name in families[unit_spec.name]:
            unit = structure.unit(unit_name)
            if unit.surface and unit.surface not in surfaces:
                raise _located(InputError(f"no lifting surface named {unit.surface!r} "
                                          f"(surfaces: {', '.join(sorted(surfaces))})",
                                          field="surface"),
                               ("structure", "units", index), document)
    return structure, families
