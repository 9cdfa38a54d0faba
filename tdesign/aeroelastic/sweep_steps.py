"""How a flutter sweep steps over its speed grid and finishes its crossing.

A sweep where every speed is cheap visits the whole grid; where a speed costs a static
equilibrium (the deformed geometry) or many sweeps run (a sizing run), :func:`next_step` strides
while every branch is well damped, :func:`dropped` sends it back over a stride in which a branch
lost much of its damping, and :func:`matched_crossing` finishes a bracketed crossing of speed-
dependent coefficients by the matched point instead of Brent's method.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from .divergence import divergence_mode

# speed -> (Cq, Cqdot) at that speed, scaled with rho U^2 and rho U
AeroAt = Callable[[float], tuple[np.ndarray, np.ndarray]]

GUARD_DAMPING = 0.005   # damping ratio below which a strided sweep visits every grid speed
DROP = 0.75     # a branch left with less than this of its damping ratio within a stride
MATCH_STEPS = 6     # secant steps of the matched point before Brent's method takes over
# a deformed sweep solves an equilibrium at every speed it visits: every 4th grid speed while
# every branch is well damped, every one near zero damping (:func:`next_step`), on both engines
DEFORMED_STRIDE = 4


def next_step(ratios: np.ndarray, last: tuple[int, np.ndarray, int] | None, stride: int) -> int:
    """Grid speeds to the next one a strided sweep visits: ``stride`` while every branch's
    damping ratio (``ratios``, (2n,) in branch order) stays above :data:`GUARD_DAMPING` and
    its trend from the last visit (``(index, ratios, step)`` there) does not take it below
    by the next, 1 otherwise."""
    if stride <= 1 or ratios.min() < GUARD_DAMPING:
        return 1
    if last is not None:
        _, before, step = last
        predicted = ratios + (ratios - before) * (stride / step)
        if predicted.min() < GUARD_DAMPING:
            return 1
    return stride


def dropped(ratios: np.ndarray, before: np.ndarray) -> bool:
    """Whether a branch damped at the last visit (``before``) kept less than :data:`DROP` of
    its damping ratio by this one: the stride is then swept again at every grid speed."""
    return bool(np.any((before > 0.0) & (ratios < DROP * before)))


def oscillatory_unstable(values: np.ndarray, omega_min: float) -> np.ndarray:
    """Indices of the oscillatory roots (2n,) in the right half-plane beyond round-off."""
    return np.flatnonzero((np.abs(values.imag) > omega_min)
                          & (values.real - 1e-9 * np.abs(values) > 0.0))


def matched_crossing(crossing_at: Callable[[float, complex], float], low: float,
                     high: float, near: complex, tolerance: float
                     ) -> tuple[float, int] | None:
    """The speed ``u`` in [``low``, ``high``] [m/s] whose own coefficients, held fixed, cross at
    ``u`` (the root of ``V(u) - u``; ``near``: the crossing root at ``high``), to ``tolerance``
    relative, with the steps taken; ``None`` if the crossing is lost or the steps do not
    settle inside the bracket.

    ``V(u)`` changes slowly with ``u`` (only the static deformation moves it), so the first
    step, ``u = V(high)`` (kept inside the bracket), lands close to the root and the secant
    finishes it; each step costs one static equilibrium (the crossing of fixed coefficients
    is a Newton polish)."""
    speed, guesses = high, []
    for step in range(1, MATCH_STEPS + 1):
        crossing = crossing_at(speed, near)
        if not np.isfinite(crossing):
            return None
        guesses.append((speed, crossing - speed))
        if abs(crossing - speed) <= tolerance * speed:
            return speed, step
        (u0, r0), (u1, r1) = guesses[-2] if len(guesses) > 1 else (None, None), guesses[-1]
        after = crossing if u0 is None or r1 == r0 else u1 - r1 * (u1 - u0) / (r1 - r0)
        speed = min(max(after, low), high)
        if len(guesses) > 1 and speed == u1:    # pinned at an end: no root inside
            return None
    return None


def tangent_divergence(modal_stiffness: np.ndarray, aero_at: AeroAt, speed: float,
                       speed_max: float) -> float | None:
    """Where ``Omega^2 - (U / u)^2 Cq(u)`` turns singular above ``u`` = ``speed`` [m/s], up to
    ``speed_max``: static divergence as the tangent at ``u`` predicts it (exact where the
    coefficients do not depend on the speed, i.e. on the initial geometry; from far below, on
    a deformed geometry, it can miss by tens of per cent, so it only places a divergence
    already bracketed)."""
    mode = divergence_mode(modal_stiffness, aero_at(speed)[0] / speed**2, 1.0)
    if mode is None or not speed < mode[0] <= speed_max:
        return None
    return mode[0]
