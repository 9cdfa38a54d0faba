"""Where a flutter sweep starts: the first-speed rule and the branches unstable from zero speed.

Both sweep engines (the state-space sweep of :mod:`.flutter` for quasi-steady and rational
forces, the p-k sweep of :mod:`.pk` on a ``Q(k)`` table) start the same way:

1. **Unstable from zero speed.**  A branch without structural damping sits on the imaginary
   axis at zero speed; its damping at small speeds is the aerodynamic damping alone,
   ``Re s ~ U d(Re s)/dU``.  Where that slope is positive (a positive eigenvalue of the
   aerodynamic damping, e.g. a stabilizer in-plane mode of a loaded T-tail at ``zeta = 0``)
   the branch is unstable at *every* speed: it has no onset to bracket, and a sweep that took
   the round-off of ``Re s`` at a tiny speed for stability would report a "flutter" at
   0.001 m/s (measured before this rule).  Such branches are named and set aside; the sweep
   goes on to the first crossing of every other branch.
2. **An onset below the first speed** is extended below it (halving towards zero speed, where
   the forces vanish, until every other branch is stable) and bracketed like any other,
   never dropped and never reported at the first speed.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

PROBE = 1e-3            # the small speed of the from-zero test, times the first speed
ROUND_OFF = 1e-12       # |Re s| below this times |s| is round-off at the probe speeds
HALVINGS = 30           # halvings of the first speed looking for a stable start

# speed [m/s] -> the n upper roots (n,) [1/s] in branch order
RootsAt = Callable[[float], np.ndarray]


def growth(values: np.ndarray) -> np.ndarray:
    """``Re s`` less a relative round-off margin (> 0: unstable), root by root."""
    return values.real - 1e-9 * np.abs(values)


def neutral_unstable(zero_roots: np.ndarray, roots_at: RootsAt, first_speed: float
                       ) -> np.ndarray:
    """(n,) bool: the branches neutral at zero speed (``zero_roots`` (n,) on the imaginary
    axis: no structural damping) whose damping falls below zero from zero speed on.

    Judged at two small speeds, ``PROBE`` and twice that times ``first_speed``: unstable at
    both beyond round-off and growing with the speed (``Re s`` proportional to ``U``), which
    tells a negative aerodynamic damping from the round-off of a branch the air does not
    touch."""
    zero_roots = np.asarray(zero_roots, dtype=complex)
    neutral = np.abs(zero_roots.real) <= ROUND_OFF * np.abs(zero_roots)
    if not neutral.any():
        return neutral
    low = PROBE * first_speed
    at_low, at_high = roots_at(low), roots_at(2.0 * low)
    margin = ROUND_OFF * np.abs(at_low)
    return neutral & (at_low.real > margin) & (at_high.real > at_low.real)


def stable_start(first_speed: float, unstable_at: Callable[[float], bool]) -> float | None:
    """The highest speed ``first_speed / 2^k`` (k = 1 .. ``HALVINGS``) at which
    ``unstable_at`` is false, or ``None`` (unstable down to ``2^-HALVINGS`` of it)."""
    speed = first_speed
    for _ in range(HALVINGS):
        speed *= 0.5
        if not unstable_at(speed):
            return speed
    return None


def extended_below(speeds: np.ndarray, unstable_at: Callable[[float], bool]) -> np.ndarray:
    """``speeds`` with eight speeds leading into it from a stable start below its first
    (:func:`stable_start`) if ``unstable_at(speeds[0])``; unchanged otherwise, or where no
    stable start exists (the caller then reports the system as unstable without air)."""
    first = float(speeds[0])
    if not unstable_at(first):
        return speeds
    start = stable_start(first, unstable_at)
    if start is None:
        return speeds
    return np.concatenate([np.linspace(start, first, 9)[:-1], speeds])


def branch_names(labels: list[str], frequencies_hz: list[float]) -> tuple[str, ...]:
    """``label (f Hz)`` of each branch: how a set-aside branch is named in results."""
    return tuple(f"{label} ({frequency:.4g} Hz)"
                 for label, frequency in zip(labels, frequencies_hz))


def describe_from_zero(names: tuple[str, ...]) -> str:
    """The clause that names the branches unstable from zero speed (:func:`branch_names`)."""
    branches = ", ".join(names)
    verb = "is" if len(names) == 1 else "are"
    return (f"{branches} {verb} unstable from zero speed: negative aerodynamic damping "
            "without structural damping (set aside; give the modes their damping)")
