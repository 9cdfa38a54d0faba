"""The ``structure:`` part of a model file: schema and construction of the structural model.

Units with ``mirror: true`` become ``<name>_right`` and ``<name>_left``; joints and hinges that
name a mirrored unit are expanded for both sides (a parent that is itself mirrored is taken on
the same side).
"""

from __future__ import annotations

from typing import Annotated, Union

import numpy as np
from pydantic import Field, model_validator

from ..errors import InputError
from ..structure.model import (Attachment, BalanceMass, Hinge, Joint, RectangleSpar,
                               RigidSection, Root, StructuralModel, Unit)
from ..structure.section import BeamSection, Material
from .schema_types import Count, Index, NonNegativeNumber, Point, PositiveNumber, Strict

REFLECT = np.diag([1.0, 1.0, -1.0])


class MaterialSpec(Strict):
    youngs_modulus_pa: PositiveNumber = Field(description="Young's modulus E (Pa)")
    shear_modulus_pa: PositiveNumber = Field(description="shear modulus G (Pa)")
    density_kgpm3: PositiveNumber = Field(description="density (kg/m^3)")


class RectangleSpec(Strict):
    width_m: PositiveNumber = Field(description="spar width, chordwise (m)")
    height_m: PositiveNumber = Field(description="spar height, through the thickness (m)")
    material: str = Field(description="name of a material in `structure.materials`")
    elements: Count | None = Field(None, description="in a list of segments: how many "
                                   "consecutive elements this entry covers")


class ExplicitSectionSpec(Strict):
    EA_N: PositiveNumber = Field(description="axial stiffness (N)")
    EI_flap_Nm2: PositiveNumber = Field(description="bending stiffness out of the surface "
                                                    "plane (N m^2)")
    EI_chord_Nm2: PositiveNumber = Field(description="bending stiffness in the surface plane, "
                                                     "chordwise (N m^2)")
    GJ_Nm2: PositiveNumber = Field(description="torsional stiffness (N m^2)")
    mass_per_length_kgpm: PositiveNumber = Field(description="mass per length (kg/m)")
    polar_inertia_per_length_kgm: PositiveNumber = Field(description="mass polar moment of "
                                                         "inertia per length (kg m)")
    elements: Count | None = Field(None, description="in a list of segments: element count")


SparSpec = Union[RectangleSpec, ExplicitSectionSpec]


class RigidSectionSpec(Strict):
    node: Index = Field(description="spar node (0 at the root)")
    mass_kg: PositiveNumber = Field(description="mass (kg)")
    cg_offset_m: Point = Field([0.0, 0.0, 0.0], description="node to centre of gravity (m)")
    inertia_kgm2: Annotated[list[Point], Field(min_length=3, max_length=3)] | Point = Field(
        [0.0, 0.0, 0.0], description="inertia about the CG (kg m^2): [Ixx, Iyy, Izz] or a "
                                     "3x3 matrix, body axes")


class BalanceMassSpec(Strict):
    node: Index = Field(description="spar node of the control surface")
    mass_kg: NonNegativeNumber = Field(description="balance mass (kg)")
    arm_m: NonNegativeNumber = Field(description="distance ahead of the hinge line (m)")


class UnitSpec(Strict):
    name: str = Field(min_length=1, description="unit name")
    surface: str = Field("", description="lifting surface whose strips the unit's rigid "
                                         "sections carry")
    root_m: Point = Field(description="spar root point (m)")
    tip_m: Point = Field(description="spar tip point (m)")
    chord_axis: Point = Field([-1.0, 0.0, 0.0], description="chordwise direction, aft")
    elements: Count = Field(description="number of beam elements")
    spar: SparSpec | list[SparSpec] = Field(description="section: a rectangle of a material, "
                                            "explicit properties, or a list of segments")
    rigid_sections: list[RigidSectionSpec] = Field(default_factory=list,
                                                   description="rigid sections at nodes")
    balance_masses: list[BalanceMassSpec] = Field(default_factory=list,
                                                  description="mass balance at nodes")
    mirror: bool = Field(False, description="add the image about 0xy: <name>_right, _left")


class JointSpec(Strict):
    unit: str = Field(description="unit whose node is clamped")
    node: Index = Field(description="its node")
    parent: str = Field(description="parent unit")
    parent_node: Index = Field(description="parent node")


class AttachmentSpec(Strict):
    node: Index = Field(description="control-surface spar node")
    parent_node: Index = Field(description="node of the parent unit it hangs on")
    actuator_stiffness_nmprad: NonNegativeNumber = Field(
        0.0, description="rotational actuator spring about the hinge (N m/rad); 0 = none")
    slides: bool = Field(False, description="the fitting lets the control slide along the "
                         "hinge line (a floating hinge); one attachment must not")


class HingeSpec(Strict):
    control: str = Field(description="control unit (its spar is the hinge line)")
    parent: str = Field(description="unit it is hung on")
    attachments: list[AttachmentSpec] = Field(min_length=1, description="attachment points")


class RootSpec(Strict):
    unit: str = Field(description="supported unit")
    node: Index = Field(0, description="supported node")
    springs: Annotated[list[NonNegativeNumber], Field(min_length=6, max_length=6)] | None = (
        Field(None, description="[kx, ky, kz (N/m), krx, kry, krz (N m/rad)]; omitted: "
                                "clamped"))


class StructureSpec(Strict):
    materials: dict[str, MaterialSpec] = Field(default_factory=dict,
                                               description="materials by name")
    units: list[UnitSpec] = Field(min_length=1, description="spars with their masses")
    joints: list[JointSpec] = Field(default_factory=list, description="clamped joints")
    hinges: list[HingeSpec] = Field(default_factory=list, description="control hinges")
    root: RootSpec | None = Field(None, description="support; omitted: free-free")
    actuator_mass_kg_per_nmprad: NonNegativeNumber = Field(
        0.0, description="actuator mass per unit stiffness, for the mass breakdown (kg)")

    @model_validator(mode="after")
    def _materials_exist(self) -> "StructureSpec":
        for unit in self.units:
            spars = unit.spar if isinstance(unit.spar, list) else [unit.spar]
            for spar in spars:
                if isinstance(spar, RectangleSpec) and spar.material not in self.materials:
                    raise ValueError(f"unit {unit.name}: unknown material {spar.material!r} "
                                     f"(defined: {', '.join(self.materials) or 'none'})")
        return self


def _spars(spec: UnitSpec, materials: dict[str, Material]):
    def one(entry):
        if isinstance(entry, RectangleSpec):
            return RectangleSpar(entry.width_m, entry.height_m, materials[entry.material])
        return BeamSection(entry.EA_N, entry.EI_flap_Nm2, entry.EI_chord_Nm2, entry.GJ_Nm2,
                           entry.mass_per_length_kgpm, entry.polar_inertia_per_length_kgm)

    if not isinstance(spec.spar, list):
        return one(spec.spar)
    counts = [entry.elements or 0 for entry in spec.spar]
    if any(c == 0 for c in counts) or sum(counts) != spec.elements:
        raise InputError(f"spar segments must each give `elements`, adding up to the unit's "
                         f"{spec.elements} (got {counts})", field="spar")
    return tuple(one(entry) for entry, count in zip(spec.spar, counts) for _ in range(count))


def _inertia(values) -> np.ndarray:
    array = np.asarray(values, dtype=float)
    return np.diag(array) if array.ndim == 1 else array


def _unit(spec: UnitSpec, materials: dict[str, Material], name: str, mirrored: bool) -> Unit:
    # a mass at a node the spar does not have: named by its own entry, so the error points at
    # the line that holds it, not at the unit's
    for group in ("rigid_sections", "balance_masses"):
        for position, entry in enumerate(getattr(spec, group)):
            if entry.node > spec.elements:
                raise InputError(f"node {entry.node} does not exist (nodes 0..{spec.elements})",
                                 field=f"{group}[{position}].node")
    reflect = REFLECT if mirrored else np.eye(3)
    rigid = tuple(RigidSection(r.node, r.mass_kg, tuple(reflect @ r.cg_offset_m),
                               tuple(map(tuple, reflect @ _inertia(r.inertia_kgm2) @ reflect)))
                  for r in spec.rigid_sections)
    balance = tuple(BalanceMass(b.node, b.mass_kg, b.arm_m) for b in spec.balance_masses)
    return Unit(name=name, root=tuple(reflect @ spec.root_m), tip=tuple(reflect @ spec.tip_m),
                chord_axis=tuple(reflect @ spec.chord_axis), elements=spec.elements,
                spar=_spars(spec, materials), rigid_sections=rigid, balance_masses=balance,
                surface=spec.surface)


def _side(spec: UnitSpec) -> str:
    z = (spec.root_m[2], spec.tip_m[2])
    if min(z) >= 0.0 and max(z) > 0.0:
        return "right"
    if max(z) <= 0.0 and min(z) < 0.0:
        return "left"
    raise InputError("a mirrored unit must lie on one side of the 0xy plane", field="mirror")


def build_structure(spec: StructureSpec, mirrored_surfaces: set[str] = frozenset()
                    ) -> tuple[StructuralModel, dict[str, tuple[str, ...]]]:
    """The structural model and, by unit name as written, the names it expanded to.

    ``mirrored_surfaces`` are surface names given with ``mirror: true``: a mirrored unit that
    carries such a surface carries the half of the same side.
    """
    materials = {name: Material(m.youngs_modulus_pa, m.shear_modulus_pa, m.density_kgpm3)
                 for name, m in spec.materials.items()}
    units: list[Unit] = []
    family: dict[str, tuple[str, ...]] = {}
    for index, unit_spec in enumerate(spec.units):
        try:
            if unit_spec.mirror:
                side = _side(unit_spec)
                other = "left" if side == "right" else "right"
                surface = unit_spec.surface
                halves = []
                for suffix, mirrored in ((side, False), (other, True)):
                    unit = _unit(unit_spec, materials, f"{unit_spec.name}_{suffix}", mirrored)
                    if surface in mirrored_surfaces:
                        unit = Unit(**{**vars(unit), "surface": f"{surface}_{suffix}"})
                    halves.append(unit)
                halves.sort(key=lambda u: 0 if u.name.endswith("_right") else 1)
                units.extend(halves)
                family[unit_spec.name] = tuple(u.name for u in halves)
            else:
                units.append(_unit(unit_spec, materials, unit_spec.name, False))
                family[unit_spec.name] = (unit_spec.name,)
        except InputError as error:
            raise error.located(field_prefix=f"units[{index}]") from None

    def expand(name: str, where: str) -> tuple[str, ...]:
        if name not in family:
            raise InputError(f"no unit named {name!r} (units: {', '.join(family)})", field=where)
        return family[name]

    def partner(parent: str, child: str, where: str) -> str:
        parents = expand(parent, where)
        if len(parents) == 1:
            return parents[0]
        return parents[0] if child.endswith("_right") else parents[1]

    joints, hinges = [], []
    for index, joint in enumerate(spec.joints):
        for unit in expand(joint.unit, f"joints[{index}].unit"):
            joints.append(Joint(unit, joint.node, partner(joint.parent, unit,
                                                          f"joints[{index}].parent"),
                                joint.parent_node))
    for index, hinge in enumerate(spec.hinges):
        attachments = tuple(Attachment(a.node, a.parent_node, a.actuator_stiffness_nmprad,
                                       a.slides)
                            for a in hinge.attachments)
        for control in expand(hinge.control, f"hinges[{index}].control"):
            hinges.append(Hinge(control, partner(hinge.parent, control,
                                                 f"hinges[{index}].parent"), attachments))
    root = None
    if spec.root is not None:
        names = expand(spec.root.unit, "root.unit")
        if len(names) != 1:
            raise InputError("the root must be one unit, not a mirrored pair", field="root.unit")
        root = Root(names[0], spec.root.node,
                    None if spec.root.springs is None else tuple(spec.root.springs))
    return StructuralModel(tuple(units), tuple(joints), tuple(hinges), root,
                           spec.actuator_mass_kg_per_nmprad), family
