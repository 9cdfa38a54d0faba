"""What a sizing problem asks: its envelope points and its settings (the requirement, the
critical-speed search, the damping margin)."""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from ..aeroelastic.analysis import FlutterSettings
from ..errors import InputError


@dataclass(frozen=True)
class EnvelopePoint:
    """One flight condition of the envelope: angle of attack and stabilizer setting [rad],
    in configuration ``case`` (0 the nominal one, ``k`` the problem's k-th failure case)."""

    alpha: float
    phi_st: float
    case: int = 0

    @property
    def label(self) -> str:
        return (f"alpha {np.degrees(self.alpha):+.4g} deg, "
                f"phi_st {np.degrees(self.phi_st):+.4g} deg")


@dataclass(frozen=True)
class SizingSettings(FlutterSettings):
    """The requirement and the critical-speed search of a sizing problem.

    The search fields are :class:`FlutterSettings`'; besides: target_speed ``V_target``
    [m/s]; margin, required ``V >= (1 + margin) V_target``; speed_max, the upper end of each
    search [m/s] (default 1.5 V_req); deformed, include the static aeroelastic deformation
    (matched-point speed); damping_margin, the damping ratio every branch must keep up to
    ``V_target`` (= ``V_D``) at ``damping_speeds`` grid speeds, at the nominal points
    (:mod:`.damping`; ``None``: no such requirement): a constraint on the initial geometry;
    on the deformed one, whose margin needs the static equilibrium at every grid speed, it
    is assessed on a design instead (:meth:`SizingProblem.damping_assessment`).
    """

    speed_max: float | None = None
    n_speeds: int = 40
    target_speed: float = 1.0
    margin: float = 0.0
    damping_margin: float | None = None
    damping_speeds: int = 12

    def __post_init__(self) -> None:
        if not (self.target_speed > 0.0 and self.margin >= 0.0):
            raise InputError("expected target_speed > 0 and margin >= 0",
                             field="target_speed")
        search = {f.name: getattr(self, f.name) for f in fields(FlutterSettings)}
        FlutterSettings(**{**search, "speed_max": self.top_speed})   # validates the search
        if self.damping_margin is not None:
            if not 0.0 < self.damping_margin < min(0.2, self.damping):
                raise InputError("expected a damping margin in (0, 0.2) below the structural "
                                 f"damping {self.damping:g} (every branch starts there at zero "
                                 "speed)", field="damping_margin")
            if self.aerodynamics == "unsteady":
                raise InputError("the damping margin is available with quasi-steady "
                                 "aerodynamics only", field="damping_margin")
        if self.aerodynamics == "unsteady" and self.deformed:
            raise InputError("a sizing on the deformed geometry with unsteady aerodynamics is "
                             "not available yet: use the initial geometry, or quasi_steady",
                             field="settings.aerodynamics")

    @property
    def required_speed(self) -> float:
        return (1.0 + self.margin) * self.target_speed

    @property
    def top_speed(self) -> float:
        return self.speed_max or 1.5 * self.required_speed

    def speeds(self) -> np.ndarray:
        return np.linspace(self.top_speed / self.n_speeds, self.top_speed, self.n_speeds)
