"""The structure of a design in a fixed Ritz basis: what a sizing iteration differentiates.

A sizing iteration keeps the basis ``Phi0`` (n_dof, m) -- the modes of the design it started
from -- and describes every trial design by its reduced matrices

    K~ = Phi0^T K(x) Phi0,   M~ = Phi0^T M(x) Phi0,

so that the reduced flutter problem is an exact, differentiable function of the design: its
derivatives are ``Phi0^T dK Phi0`` and ``Phi0^T dM Phi0``, and the aerodynamic matrices on the
basis do not depend on the structural design at all (the same geometry).  The modes of the
reduced model, ``K~ psi = w^2 M~ psi``, are the Ritz approximation of the trial design's modes;
between iterations the basis is refreshed to the current design's own modes.

Structural damping is modal (ratio ``zeta`` in every reduced mode).  In matrix form, with
``M~ = L L^T`` (Cholesky) and ``S = (L^-1 K~ L^-T)^(1/2)``, it is ``D~ = 2 zeta L S L^T``;
its derivative follows from the Cholesky derivative and ``S dS + dS S = dX`` (solved in the
eigenbasis of ``S``, well posed for repeated frequencies too).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as linalg

from ..structure.assembly import Assembly


@dataclass(frozen=True)
class ReducedStructure:
    """Reduced matrices (m, m) of one design on a fixed basis, and its Ritz modes.

    Attributes
    ----------
    stiffness, mass, damping : ``K~`` [N/m-like], ``M~`` [kg-like], ``D~`` (modal damping).
    omega : (m,) circular frequencies of the reduced model [rad/s], ascending.
    vectors : (m, m) mass-normalised eigenvectors ``Psi`` (``Psi^T M~ Psi = I``).
    zeta : structural damping ratio of every mode.
    cholesky : lower ``L`` with ``M~ = L L^T``.
    root : ``S`` (symmetric, positive definite).
    """

    stiffness: np.ndarray
    mass: np.ndarray
    damping: np.ndarray
    omega: np.ndarray
    vectors: np.ndarray
    zeta: float
    cholesky: np.ndarray
    root: np.ndarray

    @property
    def size(self) -> int:
        return len(self.omega)


def reduce(basis: np.ndarray, assembly: Assembly, zeta: float) -> ReducedStructure:
    """Reduced model of ``assembly``'s design on ``basis`` (n_dof, m) (full nodal DOFs)."""
    stiffness = _symmetric(basis.T @ assembly.stiffness @ basis)
    mass = _symmetric(basis.T @ assembly.mass @ basis)
    return reduced_structure(stiffness, mass, zeta)


def reduced_structure(stiffness: np.ndarray, mass: np.ndarray, zeta: float) -> ReducedStructure:
    """Ritz modes and modal damping of the reduced pair ``(K~, M~)``."""
    cholesky = linalg.cholesky(mass, lower=True)
    x = _symmetric(linalg.solve_triangular(
        cholesky, linalg.solve_triangular(cholesky, stiffness, lower=True).T, lower=True))
    squares, v = linalg.eigh(x)
    omega = np.sqrt(np.clip(squares, 0.0, None))
    root = _symmetric((v * omega) @ v.T)
    vectors = linalg.solve_triangular(cholesky.T, v, lower=False)
    damping = _symmetric(2.0 * zeta * cholesky @ root @ cholesky.T)
    return ReducedStructure(stiffness=stiffness, mass=mass, damping=damping, omega=omega,
                            vectors=vectors, zeta=zeta, cholesky=cholesky, root=root)


def damping_derivative(reduced: ReducedStructure, d_stiffness: np.ndarray,
                       d_mass: np.ndarray) -> np.ndarray:
    """d(D~) (m, m) for reduced matrix derivatives ``dK~``, ``dM~``."""
    lower = reduced.cholesky
    inverse = linalg.solve_triangular(lower, np.eye(reduced.size), lower=True)
    # Cholesky derivative: dL = L Phi(L^-1 dM L^-T), Phi = lower triangle, half diagonal
    inner = inverse @ d_mass @ inverse.T
    d_lower = lower @ (np.tril(inner, -1) + 0.5 * np.diag(np.diag(inner)))
    x = inverse @ reduced.stiffness @ inverse.T
    d_x = inverse @ d_stiffness @ inverse.T - inverse @ d_lower @ x - x @ d_lower.T @ inverse.T
    # S dS + dS S = dX in the eigenbasis of S: (V^T dS V)_ij = (V^T dX V)_ij / (w_i + w_j)
    omega, v = linalg.eigh(reduced.root)
    total = omega[:, None] + omega[None, :]
    d_root = v @ ((v.T @ d_x @ v) / np.where(total > 0.0, total, np.inf)) @ v.T
    s = reduced.root
    return 2.0 * reduced.zeta * (d_lower @ s @ lower.T + lower @ d_root @ lower.T
                                 + lower @ s @ d_lower.T)


def _symmetric(matrix: np.ndarray) -> np.ndarray:
    return 0.5 * (matrix + matrix.T)
