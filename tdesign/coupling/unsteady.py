"""Unsteady generalized aerodynamic forces ``Q(kappa)`` on modes: doublet lattice plus load terms.

For harmonic motion ``q = q^ exp(i omega t)`` the generalized aerodynamic force is
``rho U^2 Q(kappa) q^`` with the wavenumber ``kappa = omega / U`` [1/m] (the reduced frequency
on a half chord b is ``k = kappa b``).  The doublet-lattice part (:mod:`tdesign.aero.doublet_lattice`)
on the lattice's own panels is

    Q_DLM(kappa) = 1/2 Phi_l^T diag(A n) Q_jj(kappa) W(kappa),
    W(kappa) = -(B^phi + i kappa B^v),

with ``B^phi = -e . (theta x n)`` (``e`` the body-axis flow direction, unit speed) and
``B^v = n . u`` the normalwash per unit amplitude and per unit rate at the collocation points,
``Phi_l`` the motion of the quarter-chord centres where the box loads act.  Like every classical
method it sees the planform without its steady loading, and its boxes lie in planes through the
flow direction.  Two corrections make the total the vortex lattice's at zero frequency: the
steady correction (:func:`steady_corrected`) replaces ``Q_DLM(0)`` by the vortex lattice's
``Cq`` of the chosen linearisation, and the load terms add eq. 12's damping increment over the
classical linearisation,

    Q(kappa) = Q_DLM(kappa) - Q_DLM(0) + Cq + i kappa (Cqdot - Cqdot_classical),

so at ``kappa -> 0`` the total is the quasi-steady ``Cq`` of the whole modal block.  ``Q``
depends on the geometry and the mode shapes, not on the structural design of a fixed basis:
it is tabulated once per lattice and setting and interpolated (cubic splines in ``kappa``) in
between.
"""

from __future__ import annotations

import hashlib
from collections import OrderedDict
from dataclasses import dataclass, replace

import numpy as np
from scipy.interpolate import CubicSpline

from ..aero.doublet_lattice import doublet_grid, generalized_forces
from ..errors import InputError
from ..structure.assembly import Assembly
from .generalized import LinearisationBase, linearisation_base
from .transfer import panel_point_links


@dataclass(frozen=True)
class UnsteadyForces:
    """Tabulated ``Q(kappa)`` (K, m, m) complex, per unit ``rho U^2``.

    Attributes
    ----------
    wavenumbers : (K,) increasing, ``omega / U`` [1/m], the first 0.
    matrices : (K, m, m) the generalized forces at those wavenumbers.
    mach : Mach number of the kernel (the flight condition's).
    linearization : the vortex lattice's linearisation the table is steady-corrected to
        (``classical``: no load terms; the others add their damping increment).
    """

    wavenumbers: np.ndarray
    matrices: np.ndarray
    mach: float
    linearization: str

    @property
    def size(self) -> int:
        return self.matrices.shape[1]

    @property
    def wavenumber_max(self) -> float:
        return float(self.wavenumbers[-1])

    def at(self, wavenumber: float) -> np.ndarray:
        """``Q`` (m, m) at ``wavenumber`` [1/m], as :meth:`at_many`."""
        return self.at_many(np.array([float(wavenumber)]))[0]

    def at_many(self, wavenumbers: np.ndarray) -> np.ndarray:
        """``Q`` (r, m, m) at each of ``wavenumbers`` (r,) [1/m]: cubic splines inside the
        table; beyond its last wavenumber the stiffness ``Re Q`` and the damping coefficient
        ``Im Q / kappa`` are held at their last values (the aerodynamic damping of a branch
        at a low speed, whose ``kappa = omega / U`` lies beyond any table, then tends to the
        table's instead of to zero).  A crossing out there is never a result: the table is
        extended to cover it (:func:`tdesign.aeroelastic.unsteady_analysis.unsteady_flutter`)."""
        kappa = np.maximum(np.asarray(wavenumbers, dtype=float), 0.0)
        top = self.wavenumber_max
        values = self._spline()(np.minimum(kappa, top))
        beyond = kappa > top
        if beyond.any():
            last = self.matrices[-1]
            values[beyond] = last.real + 1j * (kappa[beyond] / top)[:, None, None] * last.imag
        return values

    def _spline(self) -> CubicSpline:
        spline = self.__dict__.get("_cached_spline")
        if spline is None:
            spline = CubicSpline(self.wavenumbers, self.matrices, axis=0)
            object.__setattr__(self, "_cached_spline", spline)   # a cache, not state
        return spline

    def project(self, vectors: np.ndarray) -> "UnsteadyForces":
        """The forces on coordinates ``q = vectors @ r`` (m, r)."""
        return replace(self, matrices=np.einsum("im,kij,jn->kmn", vectors, self.matrices,
                                                vectors))


def checked_mach(condition, mach: float) -> float:
    """The one Mach number of both lattices: the flight condition's; a table's settings that
    name another (``settings.unsteady.mach``) contradict it."""
    if mach != condition.mach:
        raise InputError(f"the doublet lattice's Mach {mach:g} differs from the flight "
                         f"condition's {condition.mach:g} (one Mach for both lattices)",
                         field="settings.unsteady.mach")
    return float(condition.mach)


def check_wavenumbers(wavenumbers: np.ndarray) -> np.ndarray:
    """The table's wavenumbers (K,) [1/m]: finite, increasing, starting at 0, at least 4."""
    values = np.asarray(wavenumbers, dtype=float)
    if values.ndim != 1 or len(values) < 4 or not np.all(np.isfinite(values)):
        raise InputError("expected at least 4 finite reduced frequencies", field="wavenumbers")
    if values[0] != 0.0 or np.any(np.diff(values) <= 0.0):
        raise InputError("reduced frequencies must start at 0 and increase",
                         field="wavenumbers")
    return values


_CACHE: OrderedDict[str, np.ndarray] = OrderedDict()
CACHE_SIZE = 8      # tables kept per process: an envelope's settings, each at every alpha


def _cache_key(grid, positions: np.ndarray, motions: np.ndarray, wavenumbers: np.ndarray,
               mach: float) -> str:
    digest = hashlib.sha256()
    for array in (grid.collocation, grid.line_start, grid.line_end, grid.normals, positions,
                  motions,
                  np.asarray(wavenumbers, dtype=float), np.array([mach])):
        digest.update(np.ascontiguousarray(array).tobytes())
    return digest.hexdigest()


def doublet_lattice_forces(base: LinearisationBase, assembly: Assembly, motions: np.ndarray,
                           wavenumbers: np.ndarray, mach: float = 0.0) -> np.ndarray:
    """``Q_DLM`` (K, m, m) of the modes ``motions`` (n_dof, m) on ``base``'s lattice.

    The boxes are the panels, whatever the steady angles (the wake is planar): every case of
    an envelope at one setting has the same table, which is computed once per process and
    kept (keyed by the boxes, the nodes, the modes, the frequencies and the Mach number)."""
    grid = doublet_grid(base.state.lattice)
    key = _cache_key(grid, assembly.positions, motions, wavenumbers, mach)
    if key in _CACHE:
        _CACHE.move_to_end(key)
        return _CACHE[key].copy()
    coupling = base.coupling
    n, m = base.n_dof, motions.shape[1]

    def at(matrix) -> np.ndarray:
        return (matrix @ motions).reshape(-1, 3, m)

    force_links = panel_point_links(coupling, grid.force_points, assembly)
    table = generalized_forces(grid, at(coupling.collocation.rotation_matrix(n)),
                               at(coupling.collocation.displacement_matrix(n)),
                               at(force_links.displacement_matrix(n)), wavenumbers, mach)
    _CACHE[key] = table
    while len(_CACHE) > CACHE_SIZE:
        _CACHE.popitem(last=False)
    return table.copy()


def unsteady_forces(model, condition, linearization: str, assembly: Assembly,
                    motions: np.ndarray, wavenumbers: np.ndarray, mach: float = 0.0,
                    base: LinearisationBase | None = None) -> UnsteadyForces:
    """``Q(kappa)`` of the modes ``motions`` (n_dof, m) about ``condition``'s steady state.

    ``base`` is the steady linearisation base (e.g. about a static equilibrium); by default the
    model's own at ``condition``.  ``linearization`` ``classical`` gives the doublet lattice
    alone; the others add their load terms' increment over the classical linearisation.
    """
    wavenumbers = check_wavenumbers(wavenumbers)
    if base is None:
        base = linearisation_base(model, condition, "full" if linearization == "classical"
                                  else linearization, assembly)
    q_dlm = doublet_lattice_forces(base, assembly, motions, wavenumbers, mach)
    classical = linearisation_base(model, condition, "classical", assembly,
                                   base.state.lattice, base.coupling)
    cq_c, cqdot_c = classical.linearise(motions)
    if linearization == "classical":
        cq, cqdot = cq_c, cqdot_c
    else:
        cq, cqdot = replace(base, linearization=linearization).linearise(motions)
    return UnsteadyForces(wavenumbers=wavenumbers,
                          matrices=steady_corrected(q_dlm, wavenumbers, cq, cqdot - cqdot_c),
                          mach=float(mach), linearization=linearization)


def steady_corrected(q_dlm: np.ndarray, wavenumbers: np.ndarray, cq: np.ndarray,
                     cqdot_increment: np.ndarray) -> np.ndarray:
    """``Q(kappa) = Q_DLM(kappa) - Q_DLM(0) + Cq + i kappa dCqdot`` (K, m, m).

    The steady correction of the doublet lattice (the correction-matrix practice of NASTRAN
    users, here on the generalized forces): the vortex lattice's quasi-steady stiffness
    ``Cq`` (m, m) replaces the doublet lattice's own at zero frequency, so that ``Q(0)`` is
    the vortex lattice's on the whole modal block.  The doublet lattice's boxes lie in planes
    through the flow direction (its kernel has no other), so a set stabilizer's incidence,
    which the vortex lattice keeps, is outside it: ``Q_DLM(0)`` and the classical ``Cq``
    differ by 15-34 % on the reference T-tail's antisymmetric modes (measured, at phi_st 0 to
    +-12 deg).  The frequency dependence ``Q_DLM(kappa) - Q_DLM(0)`` stays the doublet
    lattice's; ``dCqdot`` (m, m) is the load terms' damping increment over the classical
    linearisation (zero for ``classical``)."""
    kappa = np.asarray(wavenumbers, dtype=float)[:, None, None]
    return q_dlm - q_dlm[0][None] + cq[None] + 1j * kappa * cqdot_increment[None]
