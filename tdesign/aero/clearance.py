"""Clearance between the surfaces of a lattice: no filament may cross or graze another surface.

A vortex filament that passes through another surface's panels, or close to its collocation
points and force points, makes the influence coefficients and forces there depend on the
mesh and on the vortex core (measured on the T-tail before its junction was fitted: the
flutter speed moved 17.6 / 22.0 / 29.6 m/s with the panel count at phi_st = 3 deg and from
14.3 to 1.0 m/s with the core at 12 deg).  Two checks, for every pair of surfaces:

* **intersection**: a finite filament of one surface pierces a panel of the other, or lies in
  it, away from the panel's boundary (a shared edge -- a junction, two halves' common root --
  is contact, not intersection);
* **clearance**: every collocation point and filament centre of one surface is at least
  ``MIN_CLEARANCE_FRACTION`` of its own panel's smaller dimension from every finite filament
  of the other, except its twins (copies of the same line) and filaments on its own line.

Both work on candidates inside the other surface's bounding box only, so a T-tail costs a
small fraction of a lattice build.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import GeometryError
from .lattice import VortexLattice

MIN_CLEARANCE_FRACTION = 0.1
_INSIDE_MARGIN = 1e-6      # barycentric margin: a point on a panel edge is contact, not inside
_PLANE_TOLERANCE = 1e-9    # of the panel size: a point this close to the plane lies in it


@dataclass(frozen=True)
class ClearanceProblem:
    """The worst place between two surfaces.

    Attributes
    ----------
    surfaces : (point's surface, filament's surface).
    kind : ``intersect`` or ``clearance``.
    point : (3,) where [m].
    distance : point-to-filament distance [m] (0 for an intersection).
    panel_size : the smaller dimension of the point's panel [m].
    """

    surfaces: tuple[str, str]
    kind: str
    point: tuple[float, float, float]
    distance: float
    panel_size: float

    def message(self) -> str:
        a, b = self.surfaces
        where = "(" + ", ".join(f"{v:.4g}" for v in self.point) + ") m"
        if self.kind == "intersect":
            return (f"surfaces {a} and {b} intersect at {where}: a filament of {b} passes "
                    f"through a panel of {a} (declare a junction between them, or move them "
                    "apart)")
        return (f"surfaces {a} and {b} pass {1e3 * self.distance:.3g} mm apart at {where}, "
                f"below {MIN_CLEARANCE_FRACTION:g} of the {1e3 * self.panel_size:.3g} mm panel "
                "there (declare a junction between them, or move them apart)")


def _segment_distance(points: np.ndarray, start: np.ndarray, end: np.ndarray) -> np.ndarray:
    """(P, F) distance [m] of points (P, 3) to finite filaments (F, 3); ``inf`` for a filament
    whose line passes through the point outside the filament (it induces nothing there)."""
    vector = end - start
    length2 = np.maximum(np.einsum("ij,ij->i", vector, vector), 1e-300)
    relative = points[:, None, :] - start[None, :, :]
    t = np.einsum("pfk,fk->pf", relative, vector) / length2
    foot = relative - np.clip(t, 0.0, 1.0)[..., None] * vector[None]
    distance = np.linalg.norm(foot, axis=-1)
    off_line = np.linalg.norm(relative - t[..., None] * vector[None], axis=-1)
    on_line_outside = (off_line <= 1e-9 * np.sqrt(length2)[None, :]) & ((t < 0) | (t > 1))
    return np.where(on_line_outside, np.inf, distance)


def _triangles(corners: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Vertices (2 n_panels, 3) of the two triangles of every quad panel of a block."""
    c00, c10 = corners[:-1, :-1].reshape(-1, 3), corners[1:, :-1].reshape(-1, 3)
    c11, c01 = corners[1:, 1:].reshape(-1, 3), corners[:-1, 1:].reshape(-1, 3)
    return (np.concatenate([c00, c00]), np.concatenate([c10, c11]),
            np.concatenate([c11, c01]))


def _inside(points: np.ndarray, a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """(P, T) whether each point lies in the plane of each triangle and strictly inside it."""
    normal = np.cross(b - a, c - a)
    area2 = np.linalg.norm(normal, axis=1)
    unit = normal / np.maximum(area2, 1e-300)[:, None]
    size = np.sqrt(area2)
    relative = points[:, None, :] - a[None]
    height = np.einsum("ptk,tk->pt", relative, unit)
    in_plane = np.abs(height) <= _PLANE_TOLERANCE * size[None]
    u = np.einsum("ptk,tk->pt", np.cross(b - a, relative), unit) / area2   # weight of c
    v = np.einsum("ptk,tk->pt", np.cross(relative, c - a), unit) / area2   # weight of b
    return in_plane & (u > _INSIDE_MARGIN) & (v > _INSIDE_MARGIN) & (1 - u - v > _INSIDE_MARGIN)


def _pierces(start: np.ndarray, end: np.ndarray, a: np.ndarray, b: np.ndarray,
             c: np.ndarray) -> np.ndarray:
    """(F, T) whether each filament crosses the plane of each triangle strictly inside it."""
    normal = np.cross(b - a, c - a)
    area2 = np.linalg.norm(normal, axis=1)
    unit = normal / np.maximum(area2, 1e-300)[:, None]
    tolerance = _PLANE_TOLERANCE * np.sqrt(area2)[None]
    h0 = np.einsum("ftk,tk->ft", start[:, None] - a[None], unit)
    h1 = np.einsum("ftk,tk->ft", end[:, None] - a[None], unit)
    crossing = (h0 * h1 < 0) & (np.abs(h0) > tolerance) & (np.abs(h1) > tolerance)
    share = np.where(crossing, h0 / np.where(crossing, h0 - h1, 1.0), 0.0)
    point = start[:, None] + share[..., None] * (end - start)[:, None]
    relative = point - a[None]
    u = np.einsum("ftk,tk->ft", np.cross(b - a, relative), unit) / area2
    v = np.einsum("ftk,tk->ft", np.cross(relative, c - a), unit) / area2
    return crossing & (u > _INSIDE_MARGIN) & (v > _INSIDE_MARGIN) & (1 - u - v > _INSIDE_MARGIN)


def _in_box(points: np.ndarray, low: np.ndarray, high: np.ndarray, margin: float) -> np.ndarray:
    return np.all((points >= low - margin) & (points <= high + margin), axis=1)


def clearance_problems(lattice: VortexLattice) -> list[ClearanceProblem]:
    """The worst intersection or clearance shortfall of every ordered pair of surfaces."""
    names = lattice.surface_names
    segment_surface = lattice.ring_surface[lattice.segment_rings[:, 0]]
    segment_size = lattice.segment_cores / lattice.core_fraction
    point_size = lattice.collocation_cores / lattice.core_fraction
    twins: dict[int, list[int]] = {}
    for i, j in lattice.segment_twins:
        twins.setdefault(int(i), []).append(int(j))
    start, end = lattice.segment_start, lattice.segment_end
    problems = []
    for a in range(len(names)):
        blocks = [block for block in lattice.mesh.blocks if block.surface == names[a]]
        corners = np.concatenate([block.corners.reshape(-1, 3) for block in blocks])
        low_a, high_a = corners.min(axis=0), corners.max(axis=0)
        own_points = np.concatenate([lattice.collocation[lattice.ring_surface == a],
                                     lattice.segment_centres[segment_surface == a]])
        own_sizes = np.concatenate([point_size[lattice.ring_surface == a],
                                    segment_size[segment_surface == a]])
        own_segments = np.concatenate([np.full(int(np.sum(lattice.ring_surface == a)), -1),
                                       np.flatnonzero(segment_surface == a)])
        reach = MIN_CLEARANCE_FRACTION * float(own_sizes.max())
        triangles = None
        for b in range(len(names)):
            if b == a:
                continue
            others = np.flatnonzero(segment_surface == b)
            s0, s1 = start[others], end[others]
            near = _in_box(0.5 * (s0 + s1), low_a, high_a,
                           reach + 0.5 * float(np.linalg.norm(s1 - s0, axis=1).max()))
            if not np.any(near):
                continue
            others, s0, s1 = others[near], s0[near], s1[near]
            # intersection: filaments of b against the panels of a
            if triangles is None:
                triangles = [np.concatenate(parts) for parts in
                             zip(*(_triangles(block.corners) for block in blocks))]
            samples = np.concatenate([s0 + t * (s1 - s0) for t in (0.25, 0.5, 0.75)])
            # only the panels of a near those filaments can be crossed by them
            low_b, high_b = np.minimum(s0, s1).min(axis=0), np.maximum(s0, s1).max(axis=0)
            tri_low = np.minimum(np.minimum(triangles[0], triangles[1]), triangles[2])
            tri_high = np.maximum(np.maximum(triangles[0], triangles[1]), triangles[2])
            near_panels = np.all((tri_low <= high_b + reach) & (tri_high >= low_b - reach),
                                 axis=1)
            local = [v[near_panels] for v in triangles]
            hit_points = np.flatnonzero(_inside(samples, *local).any(axis=1))
            hit_filaments = np.flatnonzero(_pierces(s0, s1, *local).any(axis=1))
            if hit_points.size or hit_filaments.size:
                where = (samples[hit_points[0]] if hit_points.size
                         else 0.5 * (s0[hit_filaments[0]] + s1[hit_filaments[0]]))
                problems.append(ClearanceProblem((names[a], names[b]), "intersect",
                                                 tuple(float(v) for v in where), 0.0, 0.0))
                continue
            # clearance: points of a against filaments of b
            candidates = np.flatnonzero(_in_box(own_points, low_b, high_b, reach))
            if not candidates.size:
                continue
            distance = _segment_distance(own_points[candidates], s0, s1)
            for row, point in enumerate(candidates):
                seen_not = twins.get(int(own_segments[point]))
                if seen_not:
                    distance[row, np.isin(others, seen_not)] = np.inf
            ratio = distance.min(axis=1) / own_sizes[candidates]
            worst = int(np.argmin(ratio))
            if ratio[worst] < MIN_CLEARANCE_FRACTION:
                point = candidates[worst]
                problems.append(ClearanceProblem(
                    (names[a], names[b]), "clearance", tuple(float(v) for v in
                                                             own_points[point]),
                    float(distance[worst].min()), float(own_sizes[point])))
    return problems


def check_clearance(lattice: VortexLattice) -> None:
    """Raise :class:`GeometryError` naming the surfaces, the place and the clearance of the
    worst problem, if any (intersections first)."""
    problems = clearance_problems(lattice)
    if problems:
        worst = min(problems, key=lambda p: (p.kind != "intersect",
                                             p.distance / max(p.panel_size, 1e-300)))
        raise GeometryError(worst.message(), field="surfaces")
