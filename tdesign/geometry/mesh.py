"""Panel meshes of lifting surfaces.

A surface is meshed as one structured grid of panel corners, cut into spanwise *blocks* at the
spanwise edges of its control surfaces.  Neighbouring blocks keep their own copies of the shared
edge nodes, so a deflected control surface (or, later, an elastically deformed one) separates from
its neighbour instead of dragging the neighbouring panels with it; at zero deflection the copies
coincide and the lattice is the same as with shared nodes.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Mapping

import numpy as np

from ..errors import GeometryError
from .rotation import rotate_about_line, rotation_matrix
from .spacing import collocation_offsets, node_distribution, with_breakpoints
from .surface import Geometry, LiftingSurface, ReferenceValues

_CHORD_DIRECTION = np.array([-1.0, 0.0, 0.0])  # chords run aft, x points to the nose


@dataclass(frozen=True)
class PanelBlock:
    """A structured patch of quadrilateral panels on one surface.

    Attributes
    ----------
    surface : name of the owning surface.
    corners : (n_chord + 1, n_span + 1, 3) panel corners [m]; row 0 is the leading edge, the
        last row the trailing edge; columns run in span order (normal = chord x span).
    chord_fractions : (n_chord + 1,) chordwise stations as fractions of the local chord.
    span_fractions : (n_span + 1,) spanwise stations as fractions of the surface span from its
        first section (decreasing along the columns of a mirrored surface).
    first_strip : index, within the surface, of the block's first chordwise strip.
    control : name of the control surface occupying rows ``hinge_row:`` (``None`` if none).
    control_family : family name of that control surface.
    hinge_row : corner row lying on the hinge line (``-1`` without a control).
    collocation_offsets : (n_span,) spanwise position of each strip's collocation point as a
        fraction of the strip width from its first column (0.5 for uniform spacing; see
        :func:`tdesign.geometry.spacing.collocation_offsets`).
    """

    surface: str
    corners: np.ndarray
    chord_fractions: np.ndarray
    span_fractions: np.ndarray
    first_strip: int
    control: str | None = None
    control_family: str | None = None
    hinge_row: int = -1
    collocation_offsets: np.ndarray | None = None

    def __post_init__(self) -> None:
        if self.collocation_offsets is None:
            object.__setattr__(self, "collocation_offsets",
                               np.full(np.shape(self.corners)[1] - 1, 0.5))
        corners = np.array(self.corners, dtype=float)
        if corners.ndim != 3 or corners.shape[2] != 3 or min(corners.shape[:2]) < 2:
            raise GeometryError("panel block corners must be (n_chord+1, n_span+1, 3)",
                                field=self.surface)
        corners.setflags(write=False)
        object.__setattr__(self, "corners", corners)

    @property
    def shape(self) -> tuple[int, int]:
        """(n_chord, n_span) panel counts."""
        return self.corners.shape[0] - 1, self.corners.shape[1] - 1

    def hinge_line(self) -> tuple[np.ndarray, np.ndarray]:
        """Hinge start and end points (3,) [m] at the block's first and last columns."""
        if self.hinge_row < 0:
            raise GeometryError("block has no control surface", field=self.surface)
        return self.corners[self.hinge_row, 0], self.corners[self.hinge_row, -1]


@dataclass(frozen=True)
class PanelMesh:
    """Panels of every surface of a configuration, in surface order then block order.

    Panel ``p`` of block ``b`` at row ``i`` and column ``j`` has the global index
    ``block_offsets[b] + i * n_span_b + j``.
    """

    blocks: tuple[PanelBlock, ...]
    surface_names: tuple[str, ...]

    @property
    def control_names(self) -> tuple[str, ...]:
        return tuple(block.control for block in self.blocks if block.control)

    @property
    def block_offsets(self) -> np.ndarray:
        sizes = [block.shape[0] * block.shape[1] for block in self.blocks]
        return np.concatenate([[0], np.cumsum(sizes)]).astype(int)

    @property
    def n_panels(self) -> int:
        return int(self.block_offsets[-1])

    def deflected(self, deflections: Mapping[str, float]) -> "PanelMesh":
        """The mesh with control surfaces turned about their hinge lines.

        Parameters
        ----------
        deflections : angle [rad] by control name or by family name (an exact name wins);
            positive moves the trailing edge towards -normal (more force along the normal).
        """
        known = set(self.control_names) | {b.control_family for b in self.blocks if b.control}
        unknown = sorted(set(deflections) - known)
        if unknown:
            raise GeometryError(f"no control surface named {', '.join(unknown)} (known: "
                                f"{', '.join(sorted(known)) or 'none'})", field="deflections")
        blocks = []
        for block in self.blocks:
            angle = 0.0
            if block.control is not None:
                angle = deflections.get(block.control, deflections.get(block.control_family, 0.0))
            if angle != 0.0:
                start, end = block.hinge_line()
                corners = np.array(block.corners)
                corners[block.hinge_row:] = rotate_about_line(corners[block.hinge_row:], start,
                                                              end - start, angle)
                block = replace(block, corners=corners)
            blocks.append(block)
        return replace(self, blocks=tuple(blocks))


def _section_chord_vectors(surface: LiftingSurface) -> np.ndarray:
    """Chord vectors (n_sections, 3) [m] after twist about the local span direction.

    A section of one half of a mirrored pair that lies on the plane of symmetry twists about
    that plane's normal instead: about a dihedral span direction its trailing edge would leave
    the plane, to the opposite side on each half, opening a gap between the two roots.
    """
    leading_edges = np.array([s.leading_edge for s in surface.sections])
    steps = np.diff(leading_edges, axis=0)
    steps -= np.outer(steps @ _CHORD_DIRECTION, _CHORD_DIRECTION)  # span lies in the y-z plane
    steps /= np.linalg.norm(steps, axis=1, keepdims=True)
    spans = np.vstack([steps[:1], steps[:-1] + steps[1:], steps[-1:]])
    scale = max(float(np.abs(leading_edges).max()), 1e-300)
    vectors = []
    for section, span in zip(surface.sections, spans):
        if surface.mirror_pair and abs(section.leading_edge[2]) <= 1e-12 * scale:
            span = np.array([0.0, 0.0, 1.0 if span[2] >= 0.0 else -1.0])
        rotation = rotation_matrix(span, section.twist)
        vectors.append(section.chord * (rotation @ _CHORD_DIRECTION))
    return np.array(vectors)


def _blocks_by_control(surface: LiftingSurface, span_nodes: np.ndarray) -> list[tuple]:
    """Column ranges ``(first, last, control)`` covering the span, split at control edges."""
    controls = sorted(surface.controls, key=lambda c: c.span_start)
    for before, after in zip(controls, controls[1:]):
        if after.span_start < before.span_end - 1e-12:
            raise GeometryError(f"control surfaces {before.name} and {after.name} overlap in "
                                "span", field="controls")
    def column(eta: float) -> int:
        return int(np.argmin(np.abs(span_nodes - eta)))

    ranges, cursor = [], 0
    for control in controls:
        first, last = column(control.span_start), column(control.span_end)
        if first > cursor:
            ranges.append((cursor, first, None))
        ranges.append((first, last, control))
        cursor = last
    if cursor < len(span_nodes) - 1:
        ranges.append((cursor, len(span_nodes) - 1, None))
    return ranges


def mesh_surface(surface: LiftingSurface,
                 span_breakpoints: tuple[float, ...] = ()) -> tuple[PanelBlock, ...]:
    """Panel blocks of one surface (setting applied, mirrored if the surface is an image).

    ``span_breakpoints`` are further span fractions that must be panel edges (a fairing's
    limit).
    """
    section_fractions = surface.span_fractions()
    control_edges = [e for c in surface.controls for e in (c.span_start, c.span_end)]
    span_nodes = with_breakpoints(
        node_distribution(surface.panels.spanwise, surface.panels.spanwise_spacing),
        list(section_fractions[1:-1]) + [e for e in (*control_edges, *span_breakpoints)
                                         if 0.0 < e < 1.0])
    chord_nodes = with_breakpoints(
        node_distribution(surface.panels.chordwise, surface.panels.chordwise_spacing),
        [c.hinge_chord_fraction for c in surface.controls])

    leading_edges = np.array([s.leading_edge for s in surface.sections])
    chord_vectors = _section_chord_vectors(surface)
    le = np.column_stack([np.interp(span_nodes, section_fractions, leading_edges[:, k])
                          for k in range(3)])
    chords = np.column_stack([np.interp(span_nodes, section_fractions, chord_vectors[:, k])
                              for k in range(3)])
    corners = le[None, :, :] + chord_nodes[:, None, None] * chords[None, :, :]
    if surface.setting is not None and surface.setting.angle != 0.0:
        corners = rotate_about_line(corners, np.array(surface.setting.pivot),
                                    np.array(surface.setting.axis), surface.setting.angle)

    offsets = collocation_offsets(span_nodes, surface.panels.spanwise_spacing)
    blocks = []
    for first, last, control in _blocks_by_control(surface, span_nodes):
        hinge_row = -1
        if control is not None:
            hinge_row = int(np.argmin(np.abs(chord_nodes - control.hinge_chord_fraction)))
        blocks.append(PanelBlock(
            surface=surface.name, corners=corners[:, first:last + 1],
            chord_fractions=chord_nodes, span_fractions=span_nodes[first:last + 1],
            first_strip=first, control=None if control is None else control.name,
            control_family=None if control is None else control.family, hinge_row=hinge_row,
            collocation_offsets=offsets[first:last]))
    if surface.mirrored:
        blocks = _mirror_blocks(blocks, len(span_nodes) - 1)
    _check_panels(blocks)
    return tuple(blocks)


def _mirror_blocks(blocks: list[PanelBlock], n_strips: int) -> list[PanelBlock]:
    """Reflect about 0xy (z -> -z) and reverse the columns so normals stay mirror-symmetric."""
    mirrored = []
    for block in reversed(blocks):
        corners = np.array(block.corners[:, ::-1])
        corners[..., 2] *= -1.0
        n_span = block.shape[1]
        mirrored.append(replace(block, corners=corners, span_fractions=block.span_fractions[::-1],
                                first_strip=n_strips - block.first_strip - n_span,
                                collocation_offsets=1.0 - block.collocation_offsets[::-1]))
    return mirrored


def panel_areas(corners: np.ndarray) -> np.ndarray:
    """Panel areas (n_chord, n_span) [m^2] from half the cross product of the diagonals.

    Parameters
    ----------
    corners : (n_chord + 1, n_span + 1, 3) [m].
    """
    c = corners
    return 0.5 * np.linalg.norm(np.cross(c[1:, 1:] - c[:-1, :-1], c[:-1, 1:] - c[1:, :-1]),
                                axis=-1)


def _check_panels(blocks: list[PanelBlock]) -> None:
    for block in blocks:
        areas = panel_areas(block.corners)
        if not np.all(np.isfinite(areas)) or np.any(areas <= 0.0):
            raise GeometryError("degenerate geometry: panels of zero area (check chords and "
                                "section positions)", field="sections")


def mesh_geometry(geometry: Geometry) -> PanelMesh:
    """Panel mesh of every surface of ``geometry``, junction edges fitted to their leaders."""
    limits: dict[str, list[float]] = {}
    for junction in geometry.junctions:
        limits.setdefault(junction.surface, []).append(junction.fairing_limit)
    meshed = {surface.name: mesh_surface(surface, tuple(limits.get(surface.name, ())))
              for surface in geometry.surfaces}
    for index, junction in enumerate(geometry.junctions):
        meshed[junction.surface] = _fit_junction(junction, meshed, f"junctions[{index}]")
    blocks = [block for surface in geometry.surfaces for block in meshed[surface.name]]
    return PanelMesh(blocks=tuple(blocks),
                     surface_names=tuple(s.name for s in geometry.surfaces))


def _edge_nodes(blocks: tuple[PanelBlock, ...], edge: str) -> np.ndarray:
    """(n_chord + 1, 3) corners [m] on a surface's root (span fraction 0) or tip (1) edge."""
    wanted = 0.0 if edge == "root" else 1.0
    for block in blocks:
        for column in (0, -1):
            if abs(block.span_fractions[column] - wanted) <= 1e-12:
                return block.corners[:, column]
    raise GeometryError(f"no {edge} edge found", field="edge")   # pragma: no cover


def _fit_junction(junction, meshed: dict, where: str) -> tuple[PanelBlock, ...]:
    """The follower's blocks with its edge moved onto the leader's, faded over the fairing."""
    leaders = [_edge_nodes(meshed[name], junction.meets_edge) for name in junction.meets]
    target = leaders[0]
    scale = max(float(np.abs(target).max()), 1e-300)
    for name, nodes in zip(junction.meets[1:], leaders[1:]):
        if nodes.shape != target.shape or np.abs(nodes - target).max() > 1e-9 * scale:
            raise GeometryError(f"the {junction.meets_edge} edges of {junction.meets[0]} and "
                                f"{name} do not coincide, so {junction.surface} cannot meet "
                                "both", field=f"{where}.meets")
    blocks = meshed[junction.surface]
    own = _edge_nodes(blocks, junction.edge)
    if own.shape != target.shape:
        raise GeometryError(
            f"the {junction.edge} edge of {junction.surface} has {own.shape[0]} chordwise "
            f"panel nodes and the {junction.meets_edge} edge of {junction.meets[0]} has "
            f"{target.shape[0]}: a junction needs node-to-node edges (same chordwise panel "
            "count, spacing and hinge-line count)", field=where)
    move = target - own                                              # (n_chord + 1, 3)
    fitted = []
    for block in blocks:
        weight = junction.fairing_weight(block.span_fractions)      # (n_span + 1,)
        corners = block.corners + weight[None, :, None] * move[:, None, :]
        fitted.append(replace(block, corners=corners))
    _check_panels(fitted)
    return tuple(fitted)


def default_reference(geometry: Geometry, mesh: PanelMesh) -> ReferenceValues:
    """Reference values used when the model gives none.

    Area: the total panel area; span: the summed y-z-plane spans of the surfaces; chord: area
    over span; moment point: the origin.
    """
    if geometry.reference is not None:
        return geometry.reference
    area = float(sum(panel_areas(block.corners).sum() for block in mesh.blocks))
    span = float(sum(s.span_stations_unscaled()[-1] for s in geometry.surfaces))
    return ReferenceValues(area=area, chord=area / span, span=span)
