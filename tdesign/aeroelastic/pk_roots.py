"""The p-k method's roots, branch by branch: the shifted inverse iteration of each branch on the
forces at its own wavenumber, and the continuation aids of the sweep (branches that land on one
root separated, a step too long to continue over, the crossing of one table held fixed, the
crossing by bisection continued from the stable end).  :mod:`.pk` sweeps the speeds with them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

PK_STEPS = 40               # frequency iterations of one branch at one speed
SMALL_WAVENUMBER = 1e-6     # below this (times the table's largest) the damping uses the slope
HEAVY_DAMPING = 0.5         # damping ratio beyond which a branch's p-k root is only estimated
HEAVY_STEPS = 6             # ... after this many steps
SWEEP_TOLERANCE = 1e-7      # roots of the V-g table (the crossing is refined to 1e-9)
NUDGE = 1e-6                # a guess's real part moved by this times |p| (see branch_roots)


@dataclass(frozen=True)
class BranchRoot:
    """One branch's root at one speed: ``p`` [1/s], its state vector (2m,), convergence."""

    p: complex
    state: np.ndarray
    converged: bool
    iterations: int

    @property
    def vector(self) -> np.ndarray:
        """The coordinates part of the eigenvector (m,)."""
        return self.state[: self.state.shape[0] // 2]


def growth_of(p: complex) -> float:
    """Re p less a relative round-off margin (> 0: unstable)."""
    return p.real - 1e-9 * abs(p)


@dataclass(frozen=True)
class PencilMatrices:
    """The structure's matrices and ``M^-1``, formed once per sweep."""

    inverse_mass: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray

    @classmethod
    def of(cls, structure) -> "PencilMatrices":
        if isinstance(structure, cls):
            return structure
        return cls(np.linalg.inv(structure.mass), np.asarray(structure.stiffness),
                   np.asarray(structure.damping))

    @property
    def size(self) -> int:
        return self.stiffness.shape[0]

    def states(self, forces, speed: float, density: float, wavenumbers: np.ndarray
               ) -> np.ndarray:
        """(r, 2m, 2m) first-order forms with the forces at each of ``wavenumbers`` (r,):
        aerodynamic stiffness ``rho U^2 Re Q`` and damping ``rho U Im Q / kappa``."""
        floor = SMALL_WAVENUMBER * forces.wavenumber_max
        q = forces.at_many(np.maximum(wavenumbers, floor))
        stiffness_a = density * speed**2 * q.real
        damping_a = density * speed * q.imag / np.maximum(wavenumbers, floor)[:, None, None]
        m = self.size
        state = np.zeros((len(wavenumbers), 2 * m, 2 * m))
        state[:, :m, m:] = np.eye(m)
        state[:, m:, :m] = -self.inverse_mass @ (self.stiffness - stiffness_a)
        state[:, m:, m:] = -self.inverse_mass @ (self.damping - damping_a)
        return state


def branch_roots(structure, forces, density: float, speed: float, guesses: np.ndarray,
                 starts: np.ndarray, tolerance: float = 1e-9) -> list[BranchRoot]:
    """The p-k roots at ``speed`` [m/s] of the branches last seen at ``guesses`` (r,) [1/s]
    with state vectors ``starts`` (r, 2m), all branches at once.

    Each branch's iteration is inverse iteration shifted to its current root, with the forces
    at its current wavenumber: ``(A(kappa_r) - p_r) y = x_r``, ``p_r <- p_r + 1 / (x_r^H y)``,
    ``x_r <- y / |y|`` -- the p-k frequency iteration and the eigenvector refinement in one
    step, which converges in 2-4 steps from the previous speed's root and vector (a full
    eigensolution per branch and step is what made p-k 35 times the quasi-steady search)."""
    matrices = PencilMatrices.of(structure)
    # a guess on the imaginary axis with a real-structured vector keeps an undamped system's
    # iteration on the axis past a coalescence, whose roots have left it: a nudge off it
    p = np.array(guesses, dtype=complex) + NUDGE * np.abs(guesses)
    x = np.array(starts, dtype=complex)
    x /= np.linalg.norm(x, axis=1, keepdims=True)
    identity = np.eye(2 * matrices.size)
    done = np.zeros(len(p), dtype=bool)
    steps = np.zeros(len(p), dtype=int)
    for iteration in range(1, PK_STEPS + 1):
        active = np.flatnonzero(~done)          # converged branches are left alone
        steps[active] = iteration
        pa, xa = p[active], x[active]
        state = matrices.states(forces, speed, density, np.abs(pa.imag) / speed)
        shifted = state - pa[:, None, None] * identity
        try:
            y = np.linalg.solve(shifted, xa[..., None])[..., 0]
        except np.linalg.LinAlgError:   # a shift that is an eigenvalue to round-off: nudge it
            nudge = 1e-12 * np.maximum(np.abs(pa), 1.0)
            y = np.linalg.solve(shifted - nudge[:, None, None] * identity,
                                xa[..., None])[..., 0]
        new = pa + 1.0 / np.einsum("ri,ri->r", xa.conj(), y)
        flip = new.imag < 0.0          # the conjugate root: keep the upper half-plane
        new = np.where(flip, new.conj(), new)
        y = y / np.linalg.norm(y, axis=1, keepdims=True)
        x[active] = np.where(flip[:, None], y.conj(), y)
        settled = np.abs(new - pa) <= tolerance * np.maximum(np.abs(new), 1e-12)
        # a branch damped beyond HEAVY_DAMPING has no harmonic p-k root to speak of (the
        # split of Q into stiffness and damping assumes harmonic motion) and may cycle: it is
        # far from flutter, and its estimate after a few steps stands
        heavy = (iteration >= HEAVY_STEPS) & (-new.real > HEAVY_DAMPING * np.abs(new))
        p[active] = new
        done[active] = settled | heavy
        if done.all():
            break
    return [BranchRoot(complex(p[r]), x[r], bool(done[r]), int(steps[r]))
            for r in range(len(p))]


SAME_ROOT = 1e-6      # two branches within this (relative) of each other hold one root
NEUTRAL = 1e-7        # |Re p| below this times |p| at both ends of a bracket: untouched by air
LEAD_IN = np.array([0.05, 0.1, 0.2, 0.4, 0.7])   # a fixed-forces sweep's speeds before its first
JUMP = 0.3            # a branch whose root moved more than this (relative) over one step ...
MIN_STEP = 1.0 / 16   # ... has the step halved down to this fraction of the speed


def continuation_lost(roots: list[BranchRoot], previous: np.ndarray, keep: np.ndarray) -> bool:
    """Whether a kept branch that can flutter did not converge or jumped by more than
    :data:`JUMP` of its root from the previous speed's (``previous`` (r,)): a step too long
    to continue over.  Branches damped beyond :data:`HEAVY_DAMPING` (whose p-k root is only an
    estimate, and wanders) and real roots are not watched: they are far from flutter."""
    p = np.array([r.p for r in roots])
    jumped = np.abs(p - previous) > JUMP * np.abs(previous)
    unconverged = np.array([not r.converged for r in roots])
    watched = keep & (-previous.real < HEAVY_DAMPING * np.abs(previous)) & (
        np.abs(previous.imag) > NEUTRAL * np.abs(previous))
    return bool(np.any((jumped | unconverged) & watched))


def separated(structure, forces, density: float, speed: float, found: list[BranchRoot],
              previous: np.ndarray) -> list[BranchRoot]:
    """``found`` with branches that converged onto one root (a coalescence, where the two
    roots of a flutter pair meet and part) sent to distinct roots: the eigenvalues of the
    first-order form at their wavenumber that no other branch holds, assigned to the branches
    nearest their roots at the previous speed (``previous`` (r,)), then iterated again from
    there (at the coalescence itself the double root stays with both)."""
    p = np.array([r.p for r in found])
    same = np.abs(p[:, None] - p[None, :]) <= SAME_ROOT * np.abs(p)[:, None]
    np.fill_diagonal(same, False)
    # a root damped beyond HEAVY_DAMPING is an estimate, far from flutter: left shared
    same &= (-p.real < HEAVY_DAMPING * np.abs(p))[:, None]
    if not same.any():
        return found
    matrices = PencilMatrices.of(structure)
    found = list(found)
    handled: set[int] = set()
    for first in np.flatnonzero(same.any(axis=1)):
        if first in handled:
            continue
        group = np.append(first, np.flatnonzero(same[first]))
        handled.update(int(g) for g in group)
        kappa = np.array([abs(p[first].imag) / speed])
        values, vectors = np.linalg.eig(matrices.states(forces, speed, density, kappa)[0])
        # the candidates: the upper roots no branch outside the group holds
        others = np.delete(p, group)
        held = (np.abs(values[:, None] - others[None, :]) <= 1e-4 * np.abs(values)[:, None]
                ).any(axis=1) if others.size else np.zeros(len(values), dtype=bool)
        upper = np.flatnonzero((values.imag > 0.0) & ~held)
        if len(upper) < len(group):
            continue
        cost = np.abs(previous[group][:, None] - values[upper][None, :])
        _, columns = linear_sum_assignment(cost)
        again = branch_roots(matrices, forces, density, speed, values[upper][columns],
                             vectors[:, upper][:, columns].T, SWEEP_TOLERANCE)
        for branch, root in zip(group, again):
            found[branch] = root
    return found


FROZEN_STEPS = 8      # secant steps on the crossing of one speed's forces held fixed


def frozen_crossing(matrices, forces, density: float, start: BranchRoot, speed: float,
                     tolerance: float) -> float:
    """The speed [m/s] at which the branch continued from ``start`` crosses ``Re p = 0`` with
    ``forces`` held fixed (secant steps from ``speed``; NaN where they do not settle): the
    crossing of one equilibrium's table, which costs no static solve."""
    def growth(u: float) -> float:
        return branch_root(matrices, forces, density, u, start).p.real

    u_a, u_b = speed, speed * (1.0 + 1e-3)
    g_a, g_b = growth(u_a), growth(u_b)
    for _ in range(FROZEN_STEPS):
        if g_b == g_a:
            return np.nan
        u_a, u_b, g_a = u_b, u_b - g_b * (u_b - u_a) / (g_b - g_a), g_b
        if not (np.isfinite(u_b) and u_b > 0.0):
            return np.nan
        if abs(u_b - u_a) <= tolerance * u_b:
            return u_b
        g_b = growth(u_b)
    return np.nan


def bisected(matrices, forces_at, density: float, low: float, at_low: list[BranchRoot],
              high: float, at_high: list[BranchRoot], taking_part: list[int],
              omega_min: float, tolerance: float, steps: int = 60):
    """The crossing in [``low``, ``high``] by bisection, each trial speed's roots continued
    from the stable end's (a short step: the continuation follows its branches), until the
    bracket is ``tolerance`` of the speed: ``(speed, roots, steps, converged)``."""
    for step in range(1, steps + 1):
        middle = 0.5 * (low + high)
        at_u = forces_at(middle)
        starting = np.array([r.p for r in at_low])
        found = separated(matrices, at_u, density, middle,
                          branch_roots(matrices, at_u, density, middle, starting,
                                       np.array([r.state for r in at_low])), starting)
        unstable = any(growth_of(found[k].p) > 0.0 and abs(found[k].p.imag) > omega_min
                       for k in taking_part)
        if unstable:
            high, at_high = middle, found
        else:
            low, at_low = middle, found
        if high - low <= tolerance * low:
            return high, at_high, step, True
    return high, at_high, steps, False


def branch_root(structure, forces, density: float, speed: float, previous: BranchRoot,
                tolerance: float = 1e-9) -> BranchRoot:
    """One branch's p-k root at ``speed``, continued from ``previous`` (its root elsewhere)."""
    return branch_roots(structure, forces, density, speed, np.array([previous.p]),
                        previous.state[None, :], tolerance)[0]


def structural_vectors(matrices: PencilMatrices, guesses: np.ndarray) -> np.ndarray:
    """State vectors (r, 2m) of the structure's own roots nearest ``guesses`` (r,)."""
    m = matrices.size
    state = np.zeros((2 * m, 2 * m))
    state[:m, m:] = np.eye(m)
    state[m:, :m] = -matrices.inverse_mass @ matrices.stiffness
    state[m:, m:] = -matrices.inverse_mass @ matrices.damping
    values, vectors = np.linalg.eig(state)
    return np.array([vectors[:, np.argmin(np.abs(values - g))] for g in guesses])
