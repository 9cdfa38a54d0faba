"""Flight conditions, the freestream of eq. (1) and the wind axes."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from ..errors import InputError

SEA_LEVEL_DENSITY = 1.225    # kg/m^3, ISA sea level: the one default air density


@dataclass(frozen=True)
class FlightCondition:
    """Speed, density, flow angles and control deflections.

    Attributes
    ----------
    speed : freestream speed U [m/s], > 0.
    density : air density rho [kg/m^3], > 0.
    alpha : angle of attack [rad].
    beta : sideslip angle [rad].
    deflections : control deflection [rad] by control or family name.
    mach : freestream Mach number, 0 <= M < 1 (Prandtl-Glauert / Goethert in the vortex
        lattice, the doublet lattice's kernel Mach); linear subsonic theory, trustworthy to
        about M 0.85 on thin surfaces (transonic effects beyond are outside it).
    """

    speed: float = 1.0
    density: float = 1.0
    alpha: float = 0.0
    beta: float = 0.0
    deflections: Mapping[str, float] = field(default_factory=dict)
    mach: float = 0.0

    def __post_init__(self) -> None:
        if not (isinstance(self.mach, (int, float)) and math.isfinite(self.mach)
                and 0.0 <= self.mach < 1.0):
            raise InputError(f"expected a subsonic Mach number 0 <= M < 1 (got {self.mach!r})",
                             field="mach")
        for name in ("speed", "density"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0.0):
                raise InputError(f"must be a finite number > 0 (got {value})", field=name)
        for name in ("alpha", "beta"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value)
                    and abs(value) < 0.5 * math.pi):
                shown = (f"{math.degrees(value):g} deg" if isinstance(value, (int, float))
                         and math.isfinite(value) else repr(value))
                raise InputError(f"must be a finite angle within (-90, 90) deg (got {shown})",
                                 field=f"{name}_deg")
        for name, angle in self.deflections.items():
            if not (isinstance(angle, (int, float)) and math.isfinite(angle)
                    and abs(angle) < 0.5 * math.pi):
                shown = (f"{math.degrees(angle):g} deg" if isinstance(angle, (int, float))
                         and math.isfinite(angle) else repr(angle))
                raise InputError("deflection must be a finite angle within (-90, 90) deg "
                                 f"(got {shown})", field=f"deflections.{name}")
        object.__setattr__(self, "deflections", dict(self.deflections))

    @property
    def dynamic_pressure(self) -> float:
        """q = rho U^2 / 2 [Pa]."""
        return 0.5 * self.density * self.speed**2

    @property
    def freestream(self) -> np.ndarray:
        """Freestream velocity (3,) [m/s], eq. (1)."""
        return self.speed * freestream_direction(self.alpha, self.beta)


def freestream_direction(alpha: float, beta: float) -> np.ndarray:
    """Unit freestream direction (3,) of eq. (1): ``[-cos a cos b, sin a cos b, -sin b]``."""
    return np.array([-math.cos(alpha) * math.cos(beta), math.sin(alpha) * math.cos(beta),
                     -math.sin(beta)])


def wind_axes(alpha: float, beta: float) -> np.ndarray:
    """Unit drag, side-force and lift directions as rows of a (3, 3) array.

    Drag is along the freestream; lift is normal to it in the 0xy plane (up at zero angles);
    side force completes the frame (+z, starboard, at zero angles).
    """
    drag = freestream_direction(alpha, beta)
    lift = np.cross(drag, [0.0, 0.0, 1.0])
    lift /= np.linalg.norm(lift)
    side = np.cross(lift, drag)
    return np.vstack([drag, side, lift])


def condition_from_degrees(alpha_deg: float, beta_deg: float = 0.0,
                           deflections_deg: dict | None = None, speed: float = 1.0,
                           density: float = SEA_LEVEL_DENSITY,
                           mach: float = 0.0) -> FlightCondition:
    """A :class:`FlightCondition` from edge quantities in degrees."""
    return FlightCondition(speed, density, math.radians(alpha_deg), math.radians(beta_deg),
                           {k: math.radians(v) for k, v in (deflections_deg or {}).items()},
                           mach)
