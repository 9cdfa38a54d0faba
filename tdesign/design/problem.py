"""The sizing problem: minimum mass with critical speeds above the requirement everywhere.

One object serves every driver: ``evaluate(values)`` returns the mass, the critical speed at
every envelope point and their exact derivatives (on the current Ritz basis, see
:mod:`.reduced`), cached by design.  Constraints are normalised, ``V_i / V_req - 1 >= 0``
with ``V_req = (1 + margin) V_target``.

Initial geometry (paper Fig. 5): the aerodynamic matrices on the basis are built once per
envelope point and basis.  Deformed geometry (Fig. 6): the critical speed of a point is the
*matched* one, ``V = V_crit(equilibrium at V)``: starting from the initial-geometry speed, the
static equilibrium (eq. 17, in the design's Ritz modes) is solved at the current estimate, the
critical speed recomputed with the coefficients linearised about it, and the estimate updated
by secant steps until it moves by less than the tolerance (2-4 static solves).  Its gradient
is that of the matched speed: the frozen-equilibrium gradient plus the change of the static
deformation with the design and with the speed (:meth:`SizingProblem._with_deformation`;
checked in the tests against finite differences of the whole matched solve).
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field, replace
from typing import Callable, MutableMapping

import numpy as np

from ..aero.flight import FlightCondition
from ..aeroelastic.stability import Stability, critical_speed
from ..aeroelastic.static import displaced_base, static_equilibrium
from ..coupling.generalized import linearisation_base, scaled_forces
from ..coupling.model import AeroelasticModel
from ..errors import InputError
from ..structure.assembly import Assembly, assemble
from ..structure.modes import ModalResult, mass_breakdown, modal_analysis
from .cases import DesignCase
from .critical import polish_crossing, speed_gradient
from .damping import DampingMargin, damping_margin, damping_speeds
from .evaluation import DesignEvaluation
from .parameters import (DesignParameter, mass_derivative, matrix_derivatives,
                         projected_derivatives)
from .reduced import ReducedStructure, reduce
from .settings import EnvelopePoint, SizingSettings
from .unsteady_critical import basis_forces, unsteady_critical_speed

MATCH_STEPS = 8       # secant steps of the matched point V = V_crit(equilibrium at V): 2-4 do


@dataclass
class _Tally:
    """Evaluations of a sizing run: computed here, and the designs replayed from the log."""

    computed: int = 0
    made: set = field(default_factory=set)
    replayed: set = field(default_factory=set)


@dataclass
class _Basis:
    """Per stabilizer setting: the Ritz basis, its labels, the aerodynamics per point."""

    shapes: np.ndarray
    labels: list[str]
    modes: ModalResult
    aero: dict = field(default_factory=dict)      # point index -> (Cq, Cqdot) or Q(k) on it


class SizingProblem:
    """Minimum total mass subject to ``V_crit(point) >= V_req`` at every envelope point.

    Parameters
    ----------
    build : design values (n,) -> the aeroelastic model of that design (at phi_st = 0).
    parameters : what each design variable is, for the derivatives of K, M and the mass.
    lower, upper, initial : (n,) bounds and starting design.
    points : the envelope.
    settings : requirement and analysis settings.
    names : variable names for reports.
    basis_values : the design whose modes span the basis (default: ``initial``).
    cache : a mapping that keeps evaluations (e.g. backed by the results store).
    counter : the shared tally of evaluations (re-based copies share it): computed here, or
        replayed from the cache of an interrupted run.
    cases : the failure cases the points with ``case`` > 0 are in (each its own Ritz basis
        and requirement; the mass is the nominal design's).
    factors : (p,) per point, what its required speed is multiplied by in the constraints
        (a correction for the error of the sizing's model measured on a converged one;
        empty: none).
    """

    def __init__(self, build: Callable[[np.ndarray], AeroelasticModel],
                 parameters: tuple[DesignParameter, ...], lower, upper, initial,
                 points: tuple[EnvelopePoint, ...], settings: SizingSettings,
                 names: tuple[str, ...] | None = None, basis_values=None,
                 cache: MutableMapping | None = None, counter: "_Tally | None" = None,
                 cases: tuple[DesignCase, ...] = (), factors: tuple[float, ...] = ()) -> None:
        self.build = build
        self.cases = tuple(cases)
        self.factors = tuple(factors)
        # per configuration, whether each design variable is held by it
        self._held = [[False] * len(parameters)] + [
            [case.holds(p) for p in parameters] for case in self.cases]
        self.parameters = tuple(parameters)
        self.lower = np.asarray(lower, dtype=float)
        self.upper = np.asarray(upper, dtype=float)
        self.initial = np.asarray(initial, dtype=float)
        self.points = tuple(points)
        self.settings = settings
        self.names = tuple(names or (f"x{i}" for i in range(len(self.parameters))))
        self.basis_values = np.array(self.initial if basis_values is None else basis_values,
                                     dtype=float)
        self.cache = {} if cache is None else cache
        self._bases: dict[tuple[int, float], _Basis] | None = None
        self._count = counter if counter is not None else _Tally()
        if not (len(self.lower) == len(self.upper) == len(self.initial)
                == len(self.parameters)) or np.any(self.lower >= self.upper):
            raise InputError("design variables need lower < upper and one value each",
                             field="variables")

    @property
    def size(self) -> int:
        return len(self.parameters)

    def with_basis(self, values) -> "SizingProblem":
        """The same problem on the Ritz basis of design ``values`` (shares the cache)."""
        return SizingProblem(self.build, self.parameters, self.lower, self.upper,
                             self.initial, self.points, self.settings, self.names, values,
                             self.cache, self._count, self.cases, self.factors)

    def in_case(self, model: AeroelasticModel, case: int) -> AeroelasticModel:
        """``model`` in configuration ``case`` (0: itself)."""
        if case == 0:
            return model
        return replace(model, base_structure=self.cases[case - 1].applied(
            model.base_structure, self.parameters))

    def required_speed(self, point: EnvelopePoint) -> float:
        """The critical speed ``point`` must reach [m/s]."""
        return (self.settings.required_speed if point.case == 0 else
                self.cases[point.case - 1].required_speed)

    @property
    def evaluations(self) -> int:
        """Designs evaluated by this problem and its re-based copies: computed here, or
        replayed from the log of an interrupted run (a resumed run counts both)."""
        return self._count.computed + len(self._count.replayed)

    @property
    def computed_evaluations(self) -> int:
        return self._count.computed

    @property
    def replayed_evaluations(self) -> int:
        return len(self._count.replayed)

    # -- basis --------------------------------------------------------------------------
    def _basis(self) -> dict[tuple[int, float], _Basis]:
        if self._bases is None:
            model = self.build(self.basis_values)
            self._bases = {}
            for index, point in enumerate(self.points):
                at = self._bases.get((point.case, point.phi_st))
                turned = self.in_case(model, point.case).with_setting(point.phi_st)
                if at is None:
                    assembly = assemble(turned.structure)
                    modes = modal_analysis(assembly, self.settings.n_modes)
                    modes.check_restrained()
                    if modes.mechanisms:
                        raise InputError("sizing needs a structure without zero-frequency "
                                         "modes", field="structure")
                    at = _Basis(modes.shapes, [l.description for l in modes.labels], modes)
                    self._bases[(point.case, point.phi_st)] = at
                if self.settings.aerodynamics == "unsteady":
                    at.aero[index] = basis_forces(
                        turned, self._condition(point, 1.0), self.settings.linearization,
                        at.modes.assembly, at.shapes, self.settings.unsteady)
                elif not self.settings.deformed:
                    base = linearisation_base(turned, self._condition(point, 1.0),
                                              self.settings.linearization, at.modes.assembly)
                    at.aero[index] = base.linearise(at.shapes)
        return self._bases

    def _condition(self, point: EnvelopePoint, speed: float) -> FlightCondition:
        """The envelope point's flight condition at ``speed`` [m/s] and the study's Mach
        (``settings.unsteady.mach``: the vortex lattice's and the doublet lattice's)."""
        return FlightCondition(speed, self.settings.density, point.alpha, 0.0, {},
                               self.settings.unsteady.mach)

    def _key(self, values: np.ndarray) -> str:
        digest = hashlib.sha256(np.ascontiguousarray(self.basis_values).tobytes()
                                + np.ascontiguousarray(values).tobytes())
        return digest.hexdigest()[:24]

    # -- evaluation ---------------------------------------------------------------------
    def mass(self, values) -> float:
        """Total mass [kg] of design ``values`` (no flutter analysis)."""
        model = self.build(np.asarray(values, dtype=float))
        return float(mass_breakdown(assemble(model.structure))["total_kg"].sum())

    def evaluate(self, values) -> DesignEvaluation:
        """Mass, critical speeds and their derivatives at design ``values`` (cached)."""
        values = np.asarray(values, dtype=float)
        key = self._key(values)
        if key in self.cache:
            if key not in self._count.made:        # in the log before this run: replayed
                self._count.replayed.add(key)
            cached = self.cache[key]
            return cached if isinstance(cached, DesignEvaluation) else \
                DesignEvaluation.from_dict(cached)
        bases = self._basis()
        model = self.build(values)
        assembly = assemble(model.structure)
        mass = float(mass_breakdown(assembly)["total_kg"].sum())
        mass_gradient = np.array([mass_derivative(p, assembly, matrix_derivatives(p, assembly)[1])
                                  for p in self.parameters])
        speeds = np.zeros(len(self.points))
        gradients = np.zeros((len(self.points), self.size))
        kinds, frequencies, modes, unconverged = [], [], [], []
        margins: dict[int, DampingMargin] = {}
        solves = 0
        settings = self.settings
        for (case, phi_st), basis in bases.items():
            turned = self.in_case(model, case).with_setting(phi_st)
            turned_assembly = assemble(turned.structure)
            reduced = reduce(basis.shapes, turned_assembly, settings.damping)
            held = np.zeros((basis.shapes.shape[1],) * 2)     # a held variable: no derivative
            # a variable a tolerance case scales by f moves K and M f times as fast there
            scales = dict(self.cases[case - 1].scales) if case else {}
            derivatives = [(held, held) if self._held[case][i] else tuple(
                scales.get(i, 1.0) * d for d in projected_derivatives(
                    parameter, turned_assembly, basis.shapes))
                for i, parameter in enumerate(self.parameters)]
            for index, point in enumerate(self.points):
                if (point.case, point.phi_st) != (case, phi_st):
                    continue
                aero = None
                if settings.aerodynamics == "unsteady":
                    unsteady = basis.aero[index]
                    critical = unsteady_critical_speed(reduced, unsteady, settings.density,
                                                       settings.speeds(), basis.labels,
                                                       settings.tolerance)
                    cq = cqdot = None
                    aero = unsteady.rational
                elif settings.deformed:
                    critical, cq, cqdot, used, equilibrium = self._deformed(
                        turned, turned_assembly, basis, reduced, point)
                    solves += used
                else:
                    cq, cqdot = basis.aero[index]
                    critical = critical_speed(reduced, cq, cqdot, settings.density,
                                              settings.speeds(), basis.labels,
                                              settings.tolerance)
                speeds[index] = critical.speed
                gradients[index] = speed_gradient(critical, reduced, cq, cqdot,
                                                  settings.density, derivatives, aero)
                if settings.deformed and critical.kind == "flutter":
                    gradients[index] = self._with_deformation(
                        gradients[index], critical, reduced, cq, equilibrium, derivatives)
                if not critical.converged:
                    unconverged.append(index)
                if settings.damping_margin is not None and point.case == 0 and \
                        not settings.deformed:
                    margins[index] = damping_margin(
                        reduced, cq, cqdot, settings.density, damping_speeds(
                            settings.target_speed, settings.damping_speeds),
                        settings.damping_margin, derivatives)
                kinds.append((index, critical.kind))
                frequencies.append((index, critical.frequency_hz))
                modes.append((index, critical.mode))
        evaluation = DesignEvaluation(
            values=values.copy(), mass=mass, mass_gradient=mass_gradient, speeds=speeds,
            speed_gradients=gradients, kinds=tuple(v for _, v in sorted(kinds)),
            frequencies_hz=tuple(v for _, v in sorted(frequencies)),
            modes=tuple(v for _, v in sorted(modes)),
            required_speed=settings.required_speed, static_solves=solves,
            unconverged=tuple(sorted(unconverged)),
            required_speeds=tuple(self.required_speed(p) * f for p, f in zip(
                self.points, self.factors or (1.0,) * len(self.points)))
            if self.cases or self.factors else (),
            damping_points=tuple(sorted(margins)),
            damping=tuple(margins[i].value for i in sorted(margins)),
            damping_gradients=np.array([margins[i].gradient for i in sorted(margins)])
            if margins else None,
            damping_lowest=tuple((margins[i].lowest, margins[i].speed, margins[i].frequency_hz)
                                 for i in sorted(margins)))
        self._count.computed += 1
        self._count.made.add(key)
        self.cache[key] = evaluation.to_dict() if not isinstance(self.cache, dict) \
            else evaluation
        return evaluation

    def _coefficients(self, model, assembly, basis, point, reference, amplitudes):
        """(Cq, Cqdot) on the basis, unit speed and density, about the geometry displaced by
        ``basis @ amplitudes`` (the static equilibrium is always solved with the full
        linearisation; the classical one then sees the deformed planform)."""
        base = displaced_base(model, self._condition(point, 1.0), "full", assembly, reference,
                              basis.shapes @ amplitudes)
        if self.settings.linearization == "classical":
            base = linearisation_base(model, self._condition(point, 1.0), "classical",
                                      assembly, base.state.lattice, base.coupling)
        elif self.settings.linearization != "full":
            base = replace(base, linearization=self.settings.linearization)
        return base.linearise(basis.shapes)

    def _deformed(self, model: AeroelasticModel, assembly: Assembly, basis: _Basis,
                  reduced: ReducedStructure, point: EnvelopePoint):
        """Matched-point critical speed on the deformed geometry (see the module notes).

        Returns the critical point, its (Cq, Cqdot) on the basis, the static solves and the
        equilibrium data the gradient needs (``None`` without an equilibrium)."""
        settings = self.settings
        modes = self._design_modes(basis, reduced, assembly)
        reference = linearisation_base(model, self._condition(point, 1.0), "full", assembly)
        cq, cqdot = self._coefficients(model, assembly, basis, point, reference,
                                       np.zeros(reduced.size))
        critical = critical_speed(reduced, cq, cqdot, settings.density, settings.speeds(),
                                  basis.labels, settings.tolerance)
        guesses: list[tuple[float, float]] = []
        solves = 0
        speed = critical.speed
        amplitudes = None
        state = None
        matched = False
        for step in range(1, MATCH_STEPS + 1):
            equilibrium = static_equilibrium(model, self._condition(point, speed), modes,
                                             "full", initial_amplitudes=amplitudes,
                                             reference=reference)
            solves += 1
            if not equilibrium.converged:
                # no equilibrium at this speed: it bounds the critical speed (conservative);
                # a divergence is a result, an equilibrium not found is flagged unconverged
                divergence = equilibrium.divergence_speed or speed
                critical = Stability("divergence", min(speed, divergence), 0.0,
                                         "static divergence (deformed)" if equilibrium.diverged
                                         else "no static equilibrium (deformed)", 0j, None,
                                         None, critical.speed_max,
                                         converged=equilibrium.diverged, iterations=step)
                return critical, cq, cqdot, solves, None
            amplitudes = equilibrium.amplitudes
            fixed = reduced.vectors @ amplitudes            # on the basis
            cq, cqdot = self._equilibrium_coefficients(model, assembly, basis, reduced, point,
                                                       reference, equilibrium)
            critical = critical_speed(reduced, cq, cqdot, settings.density,
                                      settings.speeds(), basis.labels, settings.tolerance)
            state = (model, assembly, basis, point, reference, fixed, speed)
            guesses.append((speed, critical.speed - speed))
            if abs(critical.speed - speed) <= settings.tolerance * speed or \
                    critical.kind == "none":
                matched = True
                break
            if len(guesses) >= 2 and guesses[-1][1] != guesses[-2][1]:
                (u0, r0), (u1, r1) = guesses[-2], guesses[-1]
                speed = u1 - r1 * (u1 - u0) / (r1 - r0)
            else:
                speed = critical.speed
            speed = float(np.clip(speed, settings.speeds()[0], settings.speeds()[-1]))
        critical = replace(critical, converged=critical.converged and matched, iterations=step)
        return critical, cq, cqdot, solves, state

    def _equilibrium_coefficients(self, model, assembly, basis: _Basis,
                                  reduced: ReducedStructure, point: EnvelopePoint, reference,
                                  equilibrium) -> tuple[np.ndarray, np.ndarray]:
        """(Cq, Cqdot) on the basis, unit speed and density, linearised about the static
        ``equilibrium`` (solved on the design's modes ``basis @ reduced.vectors``)."""
        if self.settings.linearization == "full":
            # the equilibrium's own linearisation, on the design's modes Phi0 Psi, is the
            # one wanted: back to the basis by Psi^-1 = Psi^T M~ (the linearisation is
            # bilinear in the motions), instead of a lattice rebuilt and linearised again
            to_basis = reduced.vectors.T @ reduced.mass
            return tuple(to_basis.T @ matrix @ to_basis for matrix in equilibrium.coefficients)
        return self._coefficients(model, assembly, basis, point, reference,
                                  reduced.vectors @ equilibrium.amplitudes)

    def _design_modes(self, basis: _Basis, reduced: ReducedStructure, assembly: Assembly):
        """The design's Ritz modes on the basis, as the static solver takes them."""
        return replace(basis.modes, assembly=assembly, shapes=basis.shapes @ reduced.vectors,
                       omega=reduced.omega, frequencies_hz=reduced.omega / (2 * np.pi))

    def damping_assessment(self, values) -> tuple[tuple[int, float, float, float], ...]:
        """The damping margin of design ``values`` (n,) on the deformed geometry, where it is
        assessed rather than constrained: per nominal point ``(index, lowest damping ratio,
        its speed [m/s], its frequency [Hz])`` over the margin's grid up to ``V_D``, each grid
        speed with the static equilibrium at that speed (the design's own modes).  An
        equilibrium not found at a grid speed (a divergence below ``V_D``) is a damping of
        ``-inf`` there."""
        settings = self.settings
        own = self.with_basis(np.asarray(values, dtype=float))
        model = own.build(np.asarray(values, dtype=float))
        grid = damping_speeds(settings.target_speed, settings.damping_speeds)
        found = []
        for (case, phi_st), basis in own._basis().items():
            if case != 0:
                continue
            turned = model.with_setting(phi_st)
            assembly = assemble(turned.structure)
            reduced = reduce(basis.shapes, assembly, settings.damping)
            modes = self._design_modes(basis, reduced, assembly)
            for index, point in enumerate(self.points):
                if (point.case, point.phi_st) != (0, phi_st):
                    continue
                reference = linearisation_base(turned, self._condition(point, 1.0), "full",
                                               assembly)
                lowest, amplitudes = (np.inf, np.nan, np.nan), None
                for speed in grid:
                    equilibrium = static_equilibrium(
                        turned, self._condition(point, float(speed)), modes, "full",
                        initial_amplitudes=amplitudes, reference=reference)
                    if not equilibrium.converged:
                        lowest = (-np.inf, float(speed), 0.0)
                        break
                    amplitudes = equilibrium.amplitudes
                    cq, cqdot = self._equilibrium_coefficients(turned, assembly, basis, reduced,
                                                               point, reference, equilibrium)
                    margin = damping_margin(reduced, cq, cqdot, settings.density,
                                            np.array([speed]), settings.damping_margin, [])
                    if margin.lowest < lowest[0]:
                        lowest = (margin.lowest, margin.speed, margin.frequency_hz)
                found.append((index, *map(float, lowest)))
        return tuple(found)

    def _with_deformation(self, frozen: np.ndarray, critical: Stability,
                          reduced: ReducedStructure, cq: np.ndarray, state,
                          derivatives) -> np.ndarray:
        """Add the change of the static deformation to a frozen-equilibrium gradient.

        With the equilibrium ``(K~ - q Cq) dxi = -dK~ xi`` for a design change and
        ``(K~ - q Cq) dxi = (2 / V) K~ xi`` for a speed change, and ``D V_c[v]`` the change
        of the critical speed when the aerodynamics are linearised about the geometry
        displaced along ``v`` (a forward difference of the relinearisation, 1e-4 of the
        deformation, and the polished crossing), the matched speed ``V = V_c(xi(V, x), x)`` moves by
        ``(dV_c/dx + D V_c[dxi/dx]) / (1 - D V_c[dxi/dV])``.
        """
        if state is None:
            return frozen
        model, assembly, basis, point, reference, fixed, speed = state
        density = self.settings.density
        tangent = reduced.stiffness - scaled_forces(cq, None, speed, density)[0]
        directions = [-np.linalg.solve(tangent, d_stiffness @ fixed)
                      for d_stiffness, _ in derivatives]
        by_speed = np.linalg.solve(tangent, 2.0 / speed * (reduced.stiffness @ fixed))
        scale = max(float(np.linalg.norm(fixed)), 1e-12)

        def along(direction: np.ndarray) -> float:
            norm = float(np.linalg.norm(direction))
            if norm == 0.0:
                return 0.0
            step = 1e-4 * scale / norm
            cq_s, cqdot_s = self._coefficients(model, assembly, basis, point, reference,
                                               fixed + step * direction)
            moved = polish_crossing(reduced, cq_s, cqdot_s, density, critical).speed
            return (moved - critical.speed) / step

        through_speed = along(by_speed)
        corrected = np.array([frozen[i] + along(d) for i, d in enumerate(directions)])
        return corrected / (1.0 - through_speed)
