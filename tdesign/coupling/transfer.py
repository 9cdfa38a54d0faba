"""Lattice points on rigid links to structural nodes, attached by ownership.

A panel belongs to the unit that carries its surface -- the control unit of the same name for
panels on a control surface, the surface's main unit otherwise.  No coordinate test ever
decides *which unit* owns a point: a stabilizer turned by phi_st has points below the fin tip
and still belongs to the stabilizer, and the fin's fairing strip (re-shaped to meet the turned
stabilizer root, see :class:`tdesign.geometry.surface.Junction`) belongs to the fin.

Within its unit a point hangs on the two spar nodes that bracket it along the spar axis, with
weights linear in its along-axis position (a beam spline of rigid links): every point --
collocation point, filament centre, panel corner -- follows one continuous motion field, so
the deformed lattice and the linearised point motions agree, and the transfer converges as
the aerodynamic mesh is refined (a nearest-node rule makes strips midway between two nodes jump
from one to the other with the panel count).  A point shared by panels of different units (a
filament or corner on a hinge line) follows the average of their motions.  Linear map for
modes: ``u = sum_i w_i (u_i + theta_i x r_i)``, ``phi = sum_i w_i theta_i``; finite map for
deformed geometry: ``x' = sum_i w_i (x_i + u_i + R(theta_i) r_i)``.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import scipy.sparse as sparse

from ..aero.lattice import VortexLattice, build_lattice
from ..errors import InputError
from ..geometry.mesh import PanelMesh
from ..geometry.rotation import rotation_matrices
from ..structure.assembly import Assembly


@dataclass(frozen=True)
class PointLinks:
    """Rigid links of P points to structural nodes (up to K owners each, equal weights).

    Attributes
    ----------
    nodes : (P, K) global structural node of each owner (-1 for an unused slot).
    weights : (P, K) weights summing to 1 per point.
    offsets : (P, K, 3) point minus owner node position [m].
    """

    nodes: np.ndarray
    weights: np.ndarray
    offsets: np.ndarray

    def _entries(self):
        point, slot = np.nonzero(self.nodes >= 0)
        return point, self.nodes[point, slot], self.weights[point, slot], self.offsets[point, slot]

    def displacement_matrix(self, n_dof: int) -> sparse.csr_matrix:
        """(3P, n_dof) map of nodal DOFs to point displacements ``u_n + theta_n x r``."""
        point, node, weight, offset = self._entries()
        axis = np.arange(3)
        rows = [(3 * point[:, None] + axis).ravel()]
        cols = [(6 * node[:, None] + axis).ravel()]
        vals = [np.repeat(weight, 3)]
        x, y, z = offset.T
        # -skew(r) couples rotations into translations: u += theta x r
        for i, j, value in ((0, 1, z), (0, 2, -y), (1, 0, -z), (1, 2, x), (2, 0, y), (2, 1, -x)):
            rows.append(3 * point + i)
            cols.append(6 * node + 3 + j)
            vals.append(weight * value)
        return sparse.csr_matrix((np.concatenate(vals), (np.concatenate(rows),
                                                         np.concatenate(cols))),
                                 shape=(3 * self.nodes.shape[0], n_dof))

    def rotation_matrix(self, n_dof: int) -> sparse.csr_matrix:
        """(3P, n_dof) map of nodal DOFs to point rotation vectors."""
        point, node, weight, _ = self._entries()
        axis = np.arange(3)
        return sparse.csr_matrix((np.repeat(weight, 3), ((3 * point[:, None] + axis).ravel(),
                                                         (6 * node[:, None] + 3 + axis).ravel())),
                                 shape=(3 * self.nodes.shape[0], n_dof))

    def deformed(self, node_positions: np.ndarray, node_displacements: np.ndarray) -> np.ndarray:
        """Point positions (P, 3) after finite nodal motions.

        Parameters
        ----------
        node_positions : (n_nodes, 3) reference node positions [m].
        node_displacements : (n_nodes, 6) translations [m] and rotation vectors [rad].
        """
        point, node, weight, offset = self._entries()
        rotations = rotation_matrices(node_displacements[:, 3:])           # (n_nodes, 3, 3)
        moved = (node_positions[node] + node_displacements[node, :3]
                 + np.einsum("eij,ej->ei", rotations[node], offset))
        result = np.zeros((self.nodes.shape[0], 3))
        np.add.at(result, point, weight[:, None] * moved)
        return result


@dataclass(frozen=True)
class LatticeCoupling:
    """How a lattice hangs on a structure.

    Attributes
    ----------
    ring_unit : (N,) index into ``unit_names`` of the structural unit owning each ring.
    unit_names : the structure's unit names.
    collocation : links of the collocation points.
    segments : links of the filament centres.
    corners : per mesh block, links of its (n_chord + 1) x (n_span + 1) corners (row-major).
    """

    ring_unit: np.ndarray
    unit_names: tuple[str, ...]
    collocation: PointLinks
    segments: PointLinks
    corners: tuple[PointLinks, ...]

    def deformed_mesh(self, mesh: PanelMesh, assembly: Assembly,
                      node_displacements: np.ndarray) -> PanelMesh:
        """The panel mesh after finite nodal motions (n_nodes, 6)."""
        blocks = []
        for block, links in zip(mesh.blocks, self.corners):
            moved = links.deformed(assembly.positions, node_displacements)
            blocks.append(replace(block, corners=moved.reshape(block.corners.shape)))
        return replace(mesh, blocks=tuple(blocks))

    def deformed_lattice(self, base: VortexLattice, assembly: Assembly,
                         displacement: np.ndarray) -> VortexLattice:
        """The lattice rebuilt on the geometry moved by nodal DOFs ``displacement`` (n_dof,).

        Finite rotations through the rigid links; same wake direction, core and filament twins
        as ``base`` (the lattice this coupling was made for).
        """
        mesh = self.deformed_mesh(base.mesh, assembly, np.asarray(displacement).reshape(-1, 6))
        return build_lattice(mesh, base.wake_direction, base.core_fraction,
                             base.segment_twins, base.mach)


def _owning_units(structure, surface: str, control: str | None) -> str:
    controls = set(structure.control_names)
    if control is not None:
        for unit in structure.units:
            if unit.name == control:
                return unit.name
        raise InputError(f"control surface {control!r} has no structural unit of that name",
                         field="structure.units")
    mains = [u.name for u in structure.units if u.surface == surface and u.name not in controls]
    if len(mains) != 1:
        raise InputError(f"surface {surface!r} must be carried by exactly one non-control unit "
                         f"(found {len(mains)})", field="structure.units")
    return mains[0]


def _unit_interpolation(assembly: Assembly, unit_name: str, points: np.ndarray
                        ) -> tuple[np.ndarray, np.ndarray]:
    """Global nodes (P, 2) and weights (P, 2) of the two spar nodes bracketing each point
    (P, 3) along the unit's axis, linear in the along-axis position; a point beyond an end
    hangs on the end node alone."""
    unit = assembly.model.unit(unit_name)
    nodes = unit.node_positions()
    axis = unit.axis()
    along_nodes = (nodes - nodes[0]) @ axis
    along = np.clip((np.asarray(points) - nodes[0]) @ axis, along_nodes[0], along_nodes[-1])
    left = np.clip(np.searchsorted(along_nodes, along, side="right") - 1, 0,
                   len(along_nodes) - 2)
    share = (along - along_nodes[left]) / (along_nodes[left + 1] - along_nodes[left])
    first = assembly.node(unit_name, 0)
    return (np.column_stack([first + left, first + left + 1]),
            np.column_stack([1.0 - share, share]))


def _interpolated_links(points: np.ndarray, unit_sets: list[tuple[str, ...]],
                        assembly: Assembly, positions: np.ndarray) -> PointLinks:
    """Links of points (P, 3) that follow the average, over their owning units, of each
    unit's interpolated rigid-link motion (:func:`_unit_interpolation`)."""
    width = 2 * max(len(units) for units in unit_sets)
    nodes = -np.ones((len(points), width), dtype=np.int64)
    weights = np.zeros((len(points), width))
    groups: dict[str, list[int]] = {}
    for p, units in enumerate(unit_sets):
        for unit in units:
            groups.setdefault(unit, []).append(p)
    filled = np.zeros(len(points), dtype=np.int64)
    for unit, members in groups.items():
        members = np.asarray(members)
        unit_nodes, unit_weights = _unit_interpolation(assembly, unit, points[members])
        count = np.array([len(unit_sets[p]) for p in members], dtype=float)
        for k in range(2):
            nodes[members, filled[members]] = unit_nodes[:, k]
            weights[members, filled[members]] = unit_weights[:, k] / count
            filled[members] += 1
    offsets = np.where(nodes[..., None] >= 0,
                       points[:, None, :] - positions[np.maximum(nodes, 0)], 0.0)
    return PointLinks(nodes, weights, offsets)


def _relinked(links: PointLinks, points: np.ndarray, positions: np.ndarray) -> PointLinks:
    """The same owners and weights, offsets from the current points and node positions."""
    offsets = np.where(links.nodes[..., None] >= 0,
                       points[:, None, :] - positions[np.maximum(links.nodes, 0)], 0.0)
    return PointLinks(links.nodes, links.weights, offsets)


def panel_point_links(coupling: LatticeCoupling, points: np.ndarray, assembly: Assembly,
                      node_positions: np.ndarray | None = None) -> PointLinks:
    """Links of one point per ring (N, 3) -- e.g. a panel's quarter-chord centre -- to the
    unit owning that ring, by the same interpolated rigid links as the lattice's points."""
    positions = assembly.positions if node_positions is None else node_positions
    units = [(coupling.unit_names[u],) for u in coupling.ring_unit]
    return _interpolated_links(np.asarray(points, dtype=float), units, assembly, positions)


def couple(lattice: VortexLattice, assembly: Assembly,
           reference: "LatticeCoupling | None" = None,
           node_positions: np.ndarray | None = None) -> LatticeCoupling:
    """Attach every lattice point to the structure by ownership (see the module docstring).

    Parameters
    ----------
    lattice : the lattice (possibly deformed).
    assembly : the structure.
    reference : the coupling of the undeformed lattice; its owners and weights are kept
        (ownership is a property of the panels, not of where they have moved).
    node_positions : (n_nodes, 3) current node positions for the rigid-link offsets (default:
        the structure's reference positions).
    """
    mesh = lattice.mesh
    positions = assembly.positions if node_positions is None else node_positions
    if reference is not None:
        corners = tuple(_relinked(links, block.corners.reshape(-1, 3), positions)
                        for links, block in zip(reference.corners, mesh.blocks))
        return LatticeCoupling(
            ring_unit=reference.ring_unit, unit_names=reference.unit_names,
            collocation=_relinked(reference.collocation, lattice.collocation, positions),
            segments=_relinked(reference.segments, lattice.segment_centres, positions),
            corners=corners)

    structure = assembly.model
    unit_names = tuple(u.name for u in structure.units)
    offsets = mesh.block_offsets
    ring_unit = np.empty(lattice.n_rings, dtype=np.int64)
    block_units = []
    for b, block in enumerate(mesh.blocks):
        n_chord = block.shape[0]
        hinge = block.hinge_row if block.control else n_chord
        units = np.empty(block.shape, dtype=np.int64)
        units[:hinge] = unit_names.index(_owning_units(structure, block.surface, None))
        if hinge < n_chord:
            units[hinge:] = unit_names.index(_owning_units(structure, block.surface,
                                                           block.control))
        block_units.append(units)
        ring_unit[offsets[b]:offsets[b + 1]] = units.ravel()

    def names(indices) -> tuple[str, ...]:
        return tuple(unit_names[i] for i in sorted(set(int(k) for k in indices)))

    collocation = _interpolated_links(lattice.collocation,
                                      [(unit_names[u],) for u in ring_unit], assembly,
                                      positions)
    segments = _interpolated_links(
        lattice.segment_centres,
        [names(ring_unit[r] for r in rings if r >= 0) for rings in lattice.segment_rings],
        assembly, positions)
    corner_sets = []
    for block, units in zip(mesh.blocks, block_units):
        n_chord, n_span = block.shape
        corner_sets.append([[{int(u) for u in units[max(i - 1, 0):min(i + 1, n_chord),
                                                     max(j - 1, 0):min(j + 1, n_span)].ravel()}
                             for j in range(n_span + 1)] for i in range(n_chord + 1)])
    # Consecutive blocks of a surface keep their own copies of the shared edge column; the
    # copies are one physical line and must move as one, or coincident filaments would slide
    # apart under elastic motion and pick up spurious mutual forces.
    for b in range(1, len(mesh.blocks)):
        if mesh.blocks[b].surface != mesh.blocks[b - 1].surface:
            continue
        for i in range(len(corner_sets[b])):
            merged = corner_sets[b - 1][i][-1] | corner_sets[b][i][0]
            corner_sets[b - 1][i][-1] = corner_sets[b][i][0] = merged
    corner_links = tuple(
        _interpolated_links(block.corners.reshape(-1, 3),
                            [names(c) for row in sets for c in row], assembly, positions)
        for block, sets in zip(mesh.blocks, corner_sets))
    return LatticeCoupling(ring_unit=ring_unit, unit_names=unit_names,
                           collocation=collocation, segments=segments, corners=corner_links)
