"""The first-speed rule and the branches unstable from zero speed, on every sweep engine.

The quasi-steady state-space sweep (:func:`flutter_search`), the p-k sweep on a ``Q(k)`` table
(:func:`pk_flutter`) and Roger's rational pencil polished from the p-k crossing must give the
same onset on the same physics: a two-mode typical section whose coalescence flutter speed is
a closed form, with, where said, a third mode without structural damping whose aerodynamic
damping is negative from zero speed on (a stabilizer in-plane mode of a loaded T-tail).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from tdesign.aeroelastic.flutter import flutter_search
from tdesign.aeroelastic.pk import pk_flutter
from tdesign.aeroelastic.rational import roger_fit
from tdesign.aeroelastic.stability import ModalStructure, polish
from tdesign.coupling.unsteady import UnsteadyForces

from test_flutter import RHO, _two_dof_problem

NEGATIVE_DAMPING = 0.02      # the third mode's Cqdot (per rho U): unstable from zero speed


def _three_modes(undamped_third: bool = True):
    """(omega, Cq, Cqdot, V_F): the typical section's two modes plus an uncoupled 25 Hz mode
    whose aerodynamic damping is ``+NEGATIVE_DAMPING rho U`` (destabilising) if asked."""
    omega2, cq2, speed = _two_dof_problem()
    omega = np.append(omega2, 2 * np.pi * 25.0)
    cq = np.zeros((3, 3))
    cq[:2, :2] = cq2
    cqdot = np.zeros((3, 3))
    if undamped_third:
        cqdot[2, 2] = NEGATIVE_DAMPING
    return omega, cq, cqdot, speed


def _table(cq: np.ndarray, cqdot: np.ndarray, top: float = 40.0) -> UnsteadyForces:
    """The quasi-steady forces as a ``Q(kappa) = Cq + i kappa Cqdot`` table: on it the p-k
    method is exact (``K_a = rho U^2 Cq``, ``D_a = rho U Cqdot`` at every wavenumber)."""
    kappa = np.linspace(0.0, top, 12)
    return UnsteadyForces(kappa, cq[None] + 1j * kappa[:, None, None] * cqdot[None], 0.0,
                          "classical")


def test_a_branch_unstable_from_zero_is_named_and_the_flutter_beyond_it_found():
    """At zeta = 0 the third branch is unstable at every speed: both engines name it and give
    the coalescence flutter of the other two at its closed-form speed (before: the quasi-
    steady sweep reported "flutter" at a few mm/s where Re s passed the round-off margin, the
    p-k sweep "no flutter" for any speed)."""
    omega, cq, cqdot, speed = _three_modes()
    labels = ["plunge", "pitch", "in-plane"]
    grid = np.linspace(0.3 * speed, 2.0 * speed, 30)
    quasi = flutter_search(omega, 0.0, lambda u: (RHO * u**2 * cq, RHO * u * cqdot), grid,
                           labels, tolerance=1e-9)
    pk = pk_flutter(ModalStructure(omega, 0.0), _table(cq, cqdot), RHO, grid, labels,
                    tolerance=1e-9)
    for result in (quasi, pk):
        assert result.flutter_speed == pytest.approx(speed, rel=1e-6)
        assert result.critical_mode in ("plunge", "pitch")
        assert result.unstable_from_zero == ("in-plane (25 Hz)",)
        assert "in-plane (25 Hz) is unstable from zero speed" in result.message
    # with the mode's own damping it is no longer set aside: it crosses where the structural
    # damping 2 zeta omega equals the aerodynamic rho U Cqdot, here below the coalescence
    zeta = 0.0005
    crossing = 2 * zeta * omega[2] / (RHO * NEGATIVE_DAMPING)
    assert crossing < speed
    damped = flutter_search(omega, zeta, lambda u: (RHO * u**2 * cq, RHO * u * cqdot),
                            grid, labels, tolerance=1e-9)
    assert damped.unstable_from_zero == ()
    assert damped.critical_mode == "in-plane"
    # to the sweep's round-off margin on Re s (1e-9 |s|, 2e-6 of the speed here)
    assert damped.flutter_speed == pytest.approx(crossing, rel=1e-5)


def test_a_mode_the_air_does_not_touch_is_not_set_aside():
    """A neutral mode without aerodynamic damping (round-off only) is not unstable from zero."""
    omega, cq, _, speed = _three_modes(undamped_third=False)
    result = flutter_search(omega, 0.0, lambda u: (RHO * u**2 * cq, np.zeros((3, 3))),
                            np.linspace(0.5 * speed, 2 * speed, 20), tolerance=1e-9)
    assert result.unstable_from_zero == ()
    assert result.flutter_speed == pytest.approx(speed, rel=1e-6)


PAIR_DAMPING = 0.5      # the pair's aerodynamic damping (Cqdot = -0.5 I): a transversal crossing


@pytest.fixture(scope="module")
def damped_pair():
    """The three modes with an aerodynamically damped pair (Newton's polish of the rational
    pencil needs a transversal crossing) and the onset of a dense quasi-steady reference."""
    omega, cq, cqdot, _ = _three_modes()
    cqdot = cqdot.copy()
    cqdot[:2, :2] -= PAIR_DAMPING * np.eye(2)
    reference = flutter_search(omega, 0.0, lambda u: (RHO * u**2 * cq, RHO * u * cqdot),
                               np.linspace(0.5, 120.0, 1200), tolerance=1e-11).flutter_speed
    return omega, cq, cqdot, reference


@pytest.mark.parametrize("engine", ["quasi_steady", "p-k", "rational"])
def test_the_reported_onset_is_never_above_the_true_one_on_any_engine(engine, damped_pair):
    """The random-sweep property of the quasi-steady engine, on p-k and on the rational
    pencil too, with the unstable-from-zero branch present: whatever the first speed, the
    count and the limit, the reported speed is the dense reference's onset (never dropped,
    never above it, never at the first speed of a sweep that starts above it)."""
    omega, cq, cqdot, speed = damped_pair
    table = _table(cq, cqdot)
    structure = ModalStructure(omega, 0.0)
    fit = roger_fit(table.wavenumbers, table.matrices, 2)

    def onset(grid: np.ndarray) -> float | None:
        if engine == "quasi_steady":
            return flutter_search(omega, 0.0, lambda u: (RHO * u**2 * cq, RHO * u * cqdot),
                                  grid, tolerance=1e-9).flutter_speed
        point = pk_flutter(structure, table, RHO, grid, tolerance=1e-9).stability
        if engine == "p-k" or point.kind != "flutter":
            return point.speed if point.kind == "flutter" else None
        return polish(structure, fit, RHO, point.speed, point.eigenvalue, point.mode).speed

    @settings(max_examples=15, deadline=None)
    @given(first=st.floats(0.05, 4.0), count=st.integers(2, 30), top=st.floats(1.05, 6.0))
    def check(first, count, top):
        low, high = first * speed, max(first, 1.0) * top * speed
        found = onset(np.linspace(low, high, count))
        assert found is not None
        assert found == pytest.approx(speed, rel=1e-6)

    check()


def test_a_crossing_beyond_the_table_is_flagged_with_its_wavenumber():
    """A table that stops below the crossing's wavenumber: the p-k sweep says so (the
    analysis then extends the table), with the wavenumber to cover."""
    omega, cq, cqdot, speed = _three_modes(undamped_third=False)
    result = pk_flutter(ModalStructure(omega, 0.0), _table(cq, cqdot, top=0.05), RHO,
                        np.linspace(0.5 * speed, 2 * speed, 20), tolerance=1e-9)
    assert result.extra["outside_table"]
    assert result.extra["crossing_wavenumber_per_m"] == pytest.approx(
        2 * np.pi * result.flutter_frequency_hz / result.flutter_speed)
    inside = pk_flutter(ModalStructure(omega, 0.0), _table(cq, cqdot), RHO,
                        np.linspace(0.5 * speed, 2 * speed, 20), tolerance=1e-9)
    assert not inside.extra["outside_table"]


def test_speed_dependent_forces_cross_at_the_matched_point(damped_pair):
    """Forces that change with the speed (the deformed geometry's, here ``Cq (1 + 0.02 U)``):
    the p-k sweep finishes its crossing by the matched point ``V(u) = u`` of each speed's
    table held fixed, and lands where the state-space sweep's Brent's method on the damping
    does (to the tolerance), with fewer evaluations of the forces than Brent's needs."""
    omega, cq, cqdot, _ = damped_pair
    calls = []

    def table_at(u: float) -> UnsteadyForces:
        calls.append(u)
        return _table(cq * (1.0 + 0.02 * u), cqdot)

    grid = np.linspace(1.0, 30.0, 30)
    quasi = flutter_search(omega, 0.0, lambda u: (RHO * u**2 * cq * (1.0 + 0.02 * u),
                                                  RHO * u * cqdot), grid, tolerance=1e-10)
    pk = pk_flutter(ModalStructure(omega, 0.0), table_at, RHO, grid, tolerance=1e-10,
                    past_crossing=False)
    assert pk.flutter_speed == pytest.approx(quasi.flutter_speed, rel=1e-8)
    visited = pk.table.speed_mps.nunique()
    # the matched point: a few tables past the grid's (the from-zero probes below it aside)
    assert len({u for u in calls if u >= grid[0]}) - visited <= 4


def test_a_strided_p_k_sweep_finds_the_whole_grids_crossing_with_fewer_tables(damped_pair):
    """Where each speed costs a static equilibrium the p-k sweep strides with the state-space
    sweep's rules: the same crossing as the whole grid's, at fewer speeds."""
    omega, cq, cqdot, _ = damped_pair

    def counted(calls):
        def table_at(u: float) -> UnsteadyForces:
            calls.append(u)
            return _table(cq * (1.0 + 0.02 * u), cqdot)
        return table_at

    grid = np.linspace(1.0, 30.0, 59)
    whole_calls, strided_calls = [], []
    whole = pk_flutter(ModalStructure(omega, 0.0), counted(whole_calls), RHO, grid,
                       tolerance=1e-10, past_crossing=False)
    strided = pk_flutter(ModalStructure(omega, 0.0), counted(strided_calls), RHO, grid,
                         tolerance=1e-10, past_crossing=False, stride=4)
    assert strided.flutter_speed == pytest.approx(whole.flutter_speed, rel=1e-9)
    # measured 23 against 29 (the pair's damping falls steadily, so the guard stops the
    # stride well before the crossing)
    assert len(set(strided_calls)) <= len(set(whole_calls)) - 4
