"""The vortex lattice: rings, collocation points, normals, unique filaments and the wake.

Katz & Plotkin vortex rings: the leading filament of panel (i, j)'s ring lies on the panel's
quarter-chord line and its trailing filament on the next panel's quarter-chord line; the last
ring of a strip ends a quarter of the last panel chord behind the trailing edge, where the
semi-infinite wake frame of the paper takes over.  That frame's leading filament cancels the
ring's trailing one, so the strip ends in two semi-infinite whiskers along ``V_inf`` (eq. 1),
not along x: one of the finite-angle effects the paper keeps.

Ring (i, j) with corners a = (i, j), b = (i, j+1), c = (i+1, j+1), d = (i+1, j) is traversed
a -> d -> c -> b, which is right-handed about the panel normal, so a positive ring circulation
induces velocity along +normal inside the ring.  Every filament shared by two rings appears once,
with the signed map from ring circulations to its net circulation.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sparse

from ..errors import GeometryError
from ..geometry.mesh import PanelMesh

SPANWISE, CHORDWISE = 0, 1
DEFAULT_CORE_FRACTION = 0.05


@dataclass(frozen=True)
class VortexLattice:
    """A vortex-ring lattice with its wake, ready for influence and force computations.

    Attributes (N rings, S finite filaments, W semi-infinite whiskers)
    ------------------------------------------------------------------
    mesh : the panel mesh it was built from.
    collocation : (N, 3) collocation points at the panel three-quarter chord, across the strip
        at the block's ``collocation_offsets`` [m].
    normals : (N, 3) unit panel normals (cross product of the panel diagonals).
    areas : (N,) panel areas [m^2].
    collocation_cores : (N,) vortex-core radius used at each collocation point [m].
    segment_start, segment_end : (S, 3) filament end points [m].
    segment_rings, segment_signs : (S, 2) the rings a filament carries (second -1 if one) and
        the signs: the net circulation is ``sum(sign * G[ring])``.
    segment_kind : (S,) ``SPANWISE`` (bound) or ``CHORDWISE`` (trailing) filament.
    segment_cores : (S,) vortex-core radius at each filament centre [m].
    segment_twins : (T, 2) pairs ``(i, j)``: the centre of filament i does not see filament j
        (coincident edge filaments of the reference lattice, see :func:`find_twins`).
    wake_start : (W, 3) start points of the whiskers, on the shedding line [m].
    wake_rings, wake_signs : (W, 2) as for the filaments.
    wake_direction : (3,) unit direction of the whiskers (of ``V_inf``).
    shedding_start, shedding_end : (T, 3) the shedding-line filament of each strip's last ring,
        oriented against the ring's trailing filament (the strip's bound circulation sense).
    shedding_rings : (T,) the last ring of each strip.
    ring_surface, ring_block, ring_strip, ring_row : (N,) owning surface index, block index,
        strip index within the surface and chordwise row.
    ring_control : (N,) index into ``control_names`` of the control surface the panel lies on,
        -1 for the fixed part.
    surface_names, control_names : names for those indices.
    core_fraction : core radius as a fraction of the smaller panel dimension.
    mach : freestream Mach number (0 <= M < 1) of the Prandtl-Glauert (Goethert) similarity
        the kernels apply in the wind frame (:func:`goethert_stretch`).
    """

    mesh: PanelMesh
    collocation: np.ndarray
    normals: np.ndarray
    areas: np.ndarray
    collocation_cores: np.ndarray
    segment_start: np.ndarray
    segment_end: np.ndarray
    segment_rings: np.ndarray
    segment_signs: np.ndarray
    segment_kind: np.ndarray
    segment_cores: np.ndarray
    segment_twins: np.ndarray
    wake_start: np.ndarray
    wake_rings: np.ndarray
    wake_signs: np.ndarray
    wake_direction: np.ndarray
    shedding_start: np.ndarray
    shedding_end: np.ndarray
    shedding_rings: np.ndarray
    ring_surface: np.ndarray
    ring_block: np.ndarray
    ring_strip: np.ndarray
    ring_row: np.ndarray
    ring_control: np.ndarray
    surface_names: tuple[str, ...]
    control_names: tuple[str, ...]
    core_fraction: float
    mach: float = 0.0

    def __post_init__(self) -> None:
        for name, value in vars(self).items():
            if isinstance(value, np.ndarray):
                value.setflags(write=False)

    @property
    def n_rings(self) -> int:
        return self.collocation.shape[0]

    @property
    def n_segments(self) -> int:
        return self.segment_start.shape[0]

    @property
    def segment_centres(self) -> np.ndarray:
        """(S, 3) filament mid-points, where forces act [m]."""
        return 0.5 * (self.segment_start + self.segment_end)

    @property
    def segment_vectors(self) -> np.ndarray:
        """(S, 3) filament vectors ``L_k`` (end minus start) [m]."""
        return self.segment_end - self.segment_start

    def _signed_map(self, rings: np.ndarray, signs: np.ndarray) -> sparse.csr_matrix:
        rows = np.repeat(np.arange(rings.shape[0]), 2)
        cols, vals = rings.ravel(), signs.ravel()
        keep = cols >= 0
        return sparse.csr_matrix((vals[keep], (rows[keep], cols[keep])),
                                 shape=(rings.shape[0], self.n_rings))

    @property
    def segment_map(self) -> sparse.csr_matrix:
        """(S, N) sparse map from ring circulations to net filament circulations."""
        return self._signed_map(self.segment_rings, self.segment_signs)

    @property
    def wake_map(self) -> sparse.csr_matrix:
        """(W, N) sparse map from ring circulations to whisker circulations."""
        return self._signed_map(self.wake_rings, self.wake_signs)


def _block_geometry(corners: np.ndarray, offsets: np.ndarray) -> dict[str, np.ndarray]:
    """Ring nodes, collocation points, normals, areas and panel sizes of one block.

    ``offsets`` (n_span,) places each strip's collocation point across the strip width.
    """
    leading, trailing = corners[:-1], corners[1:]
    ring_nodes = np.empty_like(corners)
    ring_nodes[:-1] = leading + 0.25 * (trailing - leading)
    ring_nodes[-1] = corners[-1] + 0.25 * (corners[-1] - corners[-2])
    three_quarter = leading + 0.75 * (trailing - leading)
    across = offsets[None, :, None]
    collocation = (1.0 - across) * three_quarter[:, :-1] + across * three_quarter[:, 1:]
    cross = np.cross(corners[1:, 1:] - corners[:-1, :-1], corners[:-1, 1:] - corners[1:, :-1])
    norm = np.linalg.norm(cross, axis=-1)
    chord_length = np.linalg.norm(
        0.5 * (trailing[:, :-1] + trailing[:, 1:] - leading[:, :-1] - leading[:, 1:]), axis=-1)
    width = np.linalg.norm(
        0.5 * (corners[:-1, 1:] + corners[1:, 1:] - corners[:-1, :-1] - corners[1:, :-1]),
        axis=-1)
    return {"ring_nodes": ring_nodes, "collocation": collocation,
            "normals": cross / norm[..., None], "areas": 0.5 * norm,
            "size": np.minimum(chord_length, width)}


def find_twins(start: np.ndarray, end: np.ndarray, rings: np.ndarray,
               blocks: np.ndarray) -> np.ndarray:
    """Pairs ``(i, j)`` of edge filaments of different blocks lying on one line and overlapping.

    Such pairs are copies of one physical line (a block edge, two touching surface roots, the
    fin tip under the stabilizer root at zero setting).  At rest one gives exactly nothing at the
    other's centre (colinear); under deformation they would slide apart and exert a spurious,
    steeply growing mutual force, so a filament centre never sees its twins.

    Parameters
    ----------
    start, end : (S, 3) filaments; rings : (S, 2) their rings; blocks : (S,) their blocks.

    Returns
    -------
    (T, 2) int array, both orders of every pair.
    """
    edge = np.flatnonzero(rings[:, 1] < 0)
    if edge.size < 2:
        return np.zeros((0, 2), dtype=np.int64)
    scale = max(float(np.abs(np.concatenate([start, end])).max()), 1e-300)
    tolerance = 1e-9 * scale
    a, b = start[edge], end[edge]
    length = np.linalg.norm(b - a, axis=1)
    direction = (b - a) / np.maximum(length, 1e-300)[:, None]
    pairs = []
    for k, i in enumerate(edge):
        others = slice(k + 1, None)
        parallel = np.linalg.norm(np.cross(direction[k], direction[others]), axis=1) < 1e-9
        offset_a = a[others] - a[k]
        offset_b = b[others] - a[k]
        off_line = np.maximum(np.linalg.norm(np.cross(direction[k], offset_a), axis=1),
                              np.linalg.norm(np.cross(direction[k], offset_b), axis=1))
        along_a, along_b = offset_a @ direction[k], offset_b @ direction[k]
        overlap = (np.minimum(np.maximum(along_a, along_b), length[k])
                   - np.maximum(np.minimum(along_a, along_b), 0.0))
        hits = np.flatnonzero(parallel & (off_line < tolerance) & (overlap > tolerance))
        for h in hits:
            j = edge[k + 1 + h]
            if blocks[j] != blocks[i]:
                pairs.extend([(i, j), (j, i)])
    return np.array(pairs, dtype=np.int64).reshape(-1, 2)


# Peak memory of a steady solution and its linearisation, in dense N x N float64 matrices:
# the influence matrix, its LU factors and the induced-velocity blocks of the force step
# (measured: 0.73 GB at N = 4000 in benchmarks/vlm.py, 5.7 matrices).
MATRICES_AT_PEAK = 6.0


def _available_bytes() -> float | None:
    try:
        with open("/proc/meminfo") as stream:
            for line in stream:
                if line.startswith("MemAvailable:"):
                    return float(line.split()[1]) * 1024.0
    except OSError:
        pass
    return None


def check_memory(n_panels: int) -> None:
    """Refuse a lattice whose dense matrices cannot fit in the memory the machine has free,
    before anything is computed (an input error naming the panel count, not a MemoryError
    after the analysis has run)."""
    needed = MATRICES_AT_PEAK * 8.0 * n_panels**2
    available = _available_bytes()
    if available is not None and needed > available:
        raise GeometryError(f"the lattice's {n_panels} panels need about "
                            f"{needed / 1e9:.1f} GB for its dense matrices, "
                            f"{available / 1e9:.1f} GB are free: use fewer panels (a smaller "
                            "--refine or the surfaces' panel counts)")


def goethert_stretch(direction: np.ndarray, mach: float) -> np.ndarray:
    """(3, 3) symmetric ``T = I + (1/beta - 1) e e^T``, ``beta = sqrt(1 - M^2)``: lengths
    along the freestream direction ``e`` (3,) stretched by ``1/beta``.

    The linearised compressible potential about a freestream along ``e`` is, with ``x`` along
    it, ``phi(x, y, z) = Phi(x / beta, y, z) / beta`` where ``Phi`` solves Laplace's equation
    about the stretched body (Goethert's rule).  A vortex lattice therefore evaluates every
    Biot-Savart kernel at stretched points from stretched filaments and stretches the
    velocity's ``e`` component back (``u = Phi_x / beta``, with the physical circulation in
    the kernel): the physical induced velocity is ``T v_BS(T r; T filaments)``.  The rest of
    the method -- the boundary condition with the physical normals, Zhukovsky's forces with
    the physical filaments, eq. 12's terms -- is unchanged, and gives ``Gamma =
    Gamma_inc(stretched) / beta`` up to second-order terms (perturbation times slope), the
    linear theory's own order.  In the wind frame, so the finite-angle geometry and the
    whiskers along ``V_inf`` transform together."""
    e = np.asarray(direction, dtype=float)
    e = e / np.linalg.norm(e)
    beta = np.sqrt(1.0 - mach * mach)
    return np.eye(3) + (1.0 / beta - 1.0) * np.outer(e, e)


def build_lattice(mesh: PanelMesh, wake_direction: np.ndarray,
                  core_fraction: float = DEFAULT_CORE_FRACTION,
                  twins: np.ndarray | None = None, mach: float = 0.0) -> VortexLattice:
    """Vortex lattice of a panel mesh with whiskers along ``wake_direction``.

    Parameters
    ----------
    mesh : panel mesh (control deflections already applied).
    wake_direction : (3,) direction of ``V_inf`` (normalised here).
    core_fraction : vortex-core radius as a fraction of the smaller dimension of the panel a
        point belongs to (> 0; results change by O(fraction^4)).
    twins : filament twins of the reference lattice, for a lattice rebuilt on deformed
        geometry (default: found here, see :func:`find_twins`).
    mach : freestream Mach number, 0 <= M < 1 (:func:`goethert_stretch`).
    """
    if not (np.isfinite(mach) and 0.0 <= mach < 1.0):
        raise GeometryError(f"expected a subsonic Mach number 0 <= M < 1 (got {mach:g})",
                            field="mach")
    check_memory(mesh.n_panels)
    wake_direction = np.asarray(wake_direction, dtype=float)
    wake_direction = wake_direction / np.linalg.norm(wake_direction)
    control_names = mesh.control_names
    out: dict[str, list] = {key: [] for key in (
        "collocation", "normals", "areas", "colloc_cores", "seg_a", "seg_b", "seg_rings",
        "seg_signs", "seg_kind", "seg_cores", "seg_block", "wake_a", "wake_rings", "wake_signs",
        "shed_a", "shed_b", "shed_rings", "surface", "block", "strip", "row", "control")}
    offsets = mesh.block_offsets
    for b, block in enumerate(mesh.blocks):
        n_chord, n_span = block.shape
        g = _block_geometry(block.corners, block.collocation_offsets)
        nodes = g["ring_nodes"]
        ring = offsets[b] + np.arange(n_chord * n_span).reshape(n_chord, n_span)
        size = g["size"]
        out["collocation"].append(g["collocation"].reshape(-1, 3))
        out["normals"].append(g["normals"].reshape(-1, 3))
        out["areas"].append(g["areas"].ravel())
        out["colloc_cores"].append(core_fraction * size.ravel())
        out["surface"].append(np.full(ring.size, mesh.surface_names.index(block.surface)))
        out["block"].append(np.full(ring.size, b))
        rows, cols = np.meshgrid(np.arange(n_chord), np.arange(n_span), indexing="ij")
        out["strip"].append((block.first_strip + cols).ravel())
        out["row"].append(rows.ravel())
        control = -1 if block.control is None else control_names.index(block.control)
        on_control = (rows >= block.hinge_row) if block.control is not None else rows < 0
        out["control"].append(np.where(on_control, control, -1).ravel())

        # Spanwise filaments at ring rows 0 .. n_chord-1 (row n_chord is cancelled by the wake).
        for r in range(n_chord):
            first = (ring[r - 1], np.ones(n_span)) if r >= 1 else (np.full(n_span, -1),
                                                                  np.zeros(n_span))
            rings = np.column_stack([ring[r], first[0]])
            signs = np.column_stack([-np.ones(n_span), first[1]])
            sizes = size[r] if r == 0 else np.minimum(size[r], size[r - 1])
            out["seg_a"].append(nodes[r, :-1]); out["seg_b"].append(nodes[r, 1:])
            out["seg_rings"].append(rings); out["seg_signs"].append(signs)
            out["seg_kind"].append(np.full(n_span, SPANWISE))
            out["seg_block"].append(np.full(n_span, b))
            out["seg_cores"].append(core_fraction * sizes)
        # Chordwise filaments along ring columns 0 .. n_span, between ring rows r and r+1.
        left = np.column_stack([np.full(n_chord, -1), ring])    # ring on the -span side
        right = np.column_stack([ring, np.full(n_chord, -1)])   # ring on the +span side
        padded = np.column_stack([size[:, :1], size, size[:, -1:]])
        for c in range(n_span + 1):
            rings = np.column_stack([right[:, c], left[:, c]])
            signs = np.column_stack([np.where(right[:, c] >= 0, 1.0, 0.0),
                                     np.where(left[:, c] >= 0, -1.0, 0.0)])
            rings, signs = _compact(rings, signs)
            out["seg_a"].append(nodes[:-1, c]); out["seg_b"].append(nodes[1:, c])
            out["seg_rings"].append(rings); out["seg_signs"].append(signs)
            out["seg_kind"].append(np.full(n_chord, CHORDWISE))
            out["seg_block"].append(np.full(n_chord, b))
            out["seg_cores"].append(core_fraction * np.minimum(padded[:, c], padded[:, c + 1]))
        # Whiskers from the shedding-line nodes, carrying the last rings' circulations.
        last = ring[-1]
        rings = np.column_stack([np.append(last, -1), np.insert(last, 0, -1)])
        signs = np.column_stack([np.append(np.ones(n_span), 0.0), np.insert(-np.ones(n_span),
                                                                             0, 0.0)])
        rings, signs = _compact(rings, signs)
        out["wake_a"].append(nodes[-1]); out["wake_rings"].append(rings)
        out["wake_signs"].append(signs)
        out["shed_a"].append(nodes[-1, 1:]); out["shed_b"].append(nodes[-1, :-1])
        out["shed_rings"].append(last)

    cat = {key: np.concatenate(value) for key, value in out.items()}
    if twins is None:
        twins = find_twins(cat["seg_a"], cat["seg_b"], cat["seg_rings"], cat["seg_block"])
    return VortexLattice(
        mesh=mesh, collocation=cat["collocation"], normals=cat["normals"], areas=cat["areas"],
        collocation_cores=cat["colloc_cores"], segment_start=cat["seg_a"],
        segment_end=cat["seg_b"], segment_rings=cat["seg_rings"].astype(np.int64),
        segment_signs=cat["seg_signs"], segment_kind=cat["seg_kind"].astype(np.int8),
        segment_cores=cat["seg_cores"], segment_twins=np.asarray(twins, dtype=np.int64),
        wake_start=cat["wake_a"],
        wake_rings=cat["wake_rings"].astype(np.int64), wake_signs=cat["wake_signs"],
        wake_direction=wake_direction, shedding_start=cat["shed_a"], shedding_end=cat["shed_b"],
        shedding_rings=cat["shed_rings"].astype(np.int64),
        ring_surface=cat["surface"].astype(np.int64), ring_block=cat["block"].astype(np.int64),
        ring_strip=cat["strip"].astype(np.int64), ring_row=cat["row"].astype(np.int64),
        ring_control=cat["control"].astype(np.int64), surface_names=mesh.surface_names,
        control_names=control_names, core_fraction=float(core_fraction), mach=float(mach))


def _compact(rings: np.ndarray, signs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Put the valid ring of each (ring, sign) pair first, so column 0 is never -1."""
    swap = rings[:, 0] < 0
    rings, signs = rings.copy(), signs.copy()
    rings[swap] = rings[swap][:, ::-1]
    signs[swap] = signs[swap][:, ::-1]
    return rings, signs
