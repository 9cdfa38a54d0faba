"""Flutter of a model about a flight condition, on the initial or the deformed geometry.

Initial geometry (paper Fig. 5): one aerodynamic build at unit speed and density serves every
speed (``Cq ~ rho U^2``, ``Cqdot ~ rho U``).  Deformed geometry (Fig. 6): every trial speed
needs its own static equilibrium; the coefficients are linearised about it.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..aero.flight import SEA_LEVEL_DENSITY, FlightCondition
from ..aero.linearised import LINEARIZATIONS
from ..coupling.generalized import linearisation_base, scaled_forces
from ..coupling.model import AeroelasticModel
from ..errors import InputError
from ..structure.assembly import assemble
from ..structure.modes import ModalResult, modal_analysis
from .flutter import FlutterResult, flutter_search
from .stability import ModalStructure, QuasiSteady, polish, search, with_stability
from .sweep_steps import DEFORMED_STRIDE
from .unsteady_analysis import AERODYNAMICS, unsteady_flutter
from .unsteady_settings import UnsteadySettings
from .deformed import deformed_coefficients


@dataclass(frozen=True)
class FlutterSettings:
    """How to search for flutter.

    Attributes
    ----------
    speed_max : upper end of the speed sweep [m/s]; speed_min its lower end (default
        speed_max / n_speeds).
    n_speeds : grid points of the sweep.
    n_modes : modes in the modal basis.
    damping : structural damping ratio zeta of every mode.
    density : air density [kg/m^3].
    linearization : ``full`` (eq. 12, the paper's), ``classical``, ``corrected`` (eq. 12 with
        the rotation of the steady induced velocity) or ``exact`` (the derivative of the
        nonlinear steady forces, by central differences on the modes).
    deformed : linearise about the static equilibrium at each speed (paper Fig. 6).
    tolerance : relative tolerance of the critical speed.
    symmetry : ``all``, or ``antisymmetric`` / ``symmetric``: flutter of the modes of that
        symmetry about 0xy among the ``n_modes`` (the paper's "antisymmetric flutter").  In a
        symmetric condition (no sideslip, no control deflection) the generalized forces do
        not couple the two symmetries, so each is a flutter problem of its own and the split
        is exact; the static deformation of the deformed geometry is solved on all modes.
    aerodynamics : ``quasi_steady`` (the paper's, eq. 16) or ``unsteady`` (doublet lattice
        plus the load terms, p-k; :mod:`.unsteady_analysis`), with ``unsteady`` its table.
    full_sweep : on the deformed geometry, solve the equilibria of the whole grid, for the
        V-g table and a divergence above the flutter speed; by default the sweep strides where
        every branch is well damped and stops at the first grid speed past the crossing (the
        same critical point, a fraction of the static solves, no divergence looked for above
        it).  The initial geometry always sweeps the whole grid (its divergence is exact).
    dense_to : on the deformed geometry, solve every grid speed below this one [m/s] and
        stride above it only: the V-g table a damping margin up to V_D is read from.
    """

    speed_max: float = 60.0
    n_speeds: int = 60
    n_modes: int = 16
    damping: float = 0.01
    density: float = SEA_LEVEL_DENSITY
    linearization: str = "full"
    deformed: bool = False
    tolerance: float = 1e-4
    speed_min: float | None = None
    symmetry: str = "all"
    aerodynamics: str = "quasi_steady"
    unsteady: UnsteadySettings = UnsteadySettings()
    full_sweep: bool = False
    dense_to: float | None = None

    def __post_init__(self) -> None:
        checks = (("speed_max", self.speed_max > 0), ("n_speeds", self.n_speeds >= 2),
                  ("n_modes", self.n_modes >= 1), ("damping", 0 <= self.damping < 1),
                  ("density", self.density > 0), ("tolerance", 0 < self.tolerance < 0.1))
        for name, ok in checks:
            if not ok:
                raise InputError(f"invalid value {getattr(self, name)!r}", field=name)
        if self.linearization not in LINEARIZATIONS:
            raise InputError(f"expected one of {', '.join(LINEARIZATIONS)}",
                             field="linearization")
        if self.speed_min is not None and not 0 < self.speed_min < self.speed_max:
            raise InputError("expected 0 < speed_min < speed_max", field="speed_min")
        if self.symmetry not in SYMMETRIES:
            raise InputError(f"expected one of {', '.join(SYMMETRIES)}", field="symmetry")
        if self.dense_to is not None and not self.dense_to > 0:
            raise InputError(f"invalid value {self.dense_to!r}: expected a speed > 0",
                             field="dense_to")

    def speeds(self) -> np.ndarray:
        low = self.speed_min if self.speed_min is not None else self.speed_max / self.n_speeds
        return np.linspace(low, self.speed_max, self.n_speeds)


SYMMETRIES = ("all", "antisymmetric", "symmetric")


def _kept_modes(modes: ModalResult, condition: FlightCondition, symmetry: str) -> np.ndarray:
    """Indices of the modes the flutter search keeps: all, or those of one symmetry."""
    if symmetry == "all":
        return np.arange(len(modes.omega))
    if condition.beta != 0.0 or any(angle != 0.0 for angle in condition.deflections.values()):
        raise InputError(f"flutter of the {symmetry} modes alone needs a symmetric condition "
                         "(no sideslip, no control deflection): otherwise the symmetries "
                         "couple", field="symmetry")
    kept = np.array([i for i, label in enumerate(modes.labels) if label.symmetry == symmetry],
                    dtype=int)
    if kept.size == 0:
        raise InputError(f"no {symmetry} mode among the {len(modes.omega)} modes",
                         field="symmetry")
    return kept


def flutter_analysis(model: AeroelasticModel, condition: FlightCondition,
                     settings: FlutterSettings = FlutterSettings(),
                     modes: ModalResult | None = None) -> FlutterResult:
    """Critical flutter speed of ``model`` at the angles and deflections of ``condition``."""
    modes = modes or modal_analysis(assemble(model.structure), settings.n_modes)
    modes.check_restrained()
    if modes.mechanisms:
        raise InputError("flutter needs a structure without zero-frequency modes "
                         f"(mode {modes.mechanisms[0] + 1} is a mechanism: "
                         f"{modes.labels[modes.mechanisms[0]].description})", field="structure")
    kept = _kept_modes(modes, condition, settings.symmetry)
    block = np.ix_(kept, kept)
    labels = [modes.labels[i].description for i in kept]
    omega = modes.omega[kept]
    rho = settings.density
    extra = {"deformed": settings.deformed, "linearization": settings.linearization,
             "n_modes": len(omega), "damping": settings.damping,
             "symmetry": settings.symmetry, "aerodynamics": settings.aerodynamics}
    if settings.aerodynamics not in AERODYNAMICS:
        raise InputError(f"expected one of {', '.join(AERODYNAMICS)}", field="aerodynamics")
    if settings.aerodynamics == "unsteady":
        result = unsteady_flutter(model, condition, settings, modes, kept, labels)
        return replace(result, extra={**extra, **result.extra})
    if not settings.deformed:
        base = linearisation_base(model, condition, settings.linearization, modes.assembly)
        cq, cqdot = base.linearise(modes.shapes[:, kept])
        _, result = search(ModalStructure(omega, settings.damping), cq, cqdot, rho,
                           settings.speeds(), labels, settings.tolerance)
        return replace(result, extra={**extra, "iterations": 0})

    unit_at, solved = deformed_coefficients(model, condition, settings.linearization, modes,
                                            rho)

    def aero_at(speed: float):
        cq_unit, cqdot_unit = unit_at(speed)
        return scaled_forces(cq_unit[block], cqdot_unit[block], speed, rho)

    structure = ModalStructure(omega, settings.damping)

    def crossing_at(speed: float, near: complex) -> float:
        # the crossing of the coefficients about this speed's equilibrium, held fixed: the
        # sizing's matched point (design/problem.py), one algorithm for one root
        cq_unit, cqdot_unit = unit_at(speed)
        point = polish(structure, QuasiSteady(cq_unit[block], cqdot_unit[block]), rho, speed,
                       near, "")
        return point.speed if point.converged else np.nan

    result = with_stability(flutter_search(omega, settings.damping, aero_at, settings.speeds(),
                                           labels, settings.tolerance,
                                           static_solves=lambda: len(solved),
                                           past_crossing=settings.full_sweep,
                                           stride=1 if settings.full_sweep else DEFORMED_STRIDE,
                                           crossing_at=crossing_at,
                                           dense_to=settings.dense_to))
    at_flutter = solved.get(result.flutter_speed) if result.flutter_speed else None
    iterations = at_flutter.iterations if at_flutter is not None else None
    return replace(result, extra={**extra, "iterations": iterations})
