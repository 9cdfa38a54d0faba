"""The one line that says what a flutter search found, for people (both sweep engines)."""

from __future__ import annotations

from .onset import describe_from_zero


def describe(flutter_speed: float | None, frequency_hz: float | None, mode: str | None,
             divergence_speed: float | None, speed_max: float, first_speed: float,
             stopped: str | None = None, from_zero: tuple[str, ...] = ()) -> str:
    """The one line that says what a flutter search found (speeds [m/s]), with the branches
    set aside as unstable from zero speed (``from_zero``: :func:`.onset.branch_names`)."""
    line = _describe(flutter_speed, frequency_hz, mode, divergence_speed, speed_max,
                     first_speed, stopped)
    return line + ("; " + describe_from_zero(from_zero) if from_zero else "")


def _describe(flutter_speed, frequency_hz, mode, divergence_speed, speed_max, first_speed,
              stopped) -> str:
    if divergence_speed is not None and (flutter_speed is None or divergence_speed
                                          < flutter_speed):
        message = f"static divergence at {divergence_speed:.4g} m/s before any flutter"
        return message + (f" ({stopped})" if stopped else "")
    if flutter_speed is None:
        return f"no flutter up to {speed_max:.4g} m/s"
    if flutter_speed == 0.0:
        return (f"unstable from zero speed: {frequency_hz:.4g} Hz ({mode} branch) "
                "has negative damping without air (check the damping and the structure)")
    message = f"flutter at {flutter_speed:.4g} m/s, {frequency_hz:.4g} Hz ({mode} branch)"
    if flutter_speed < first_speed:
        message += f", below the first speed of the sweep ({first_speed:.4g} m/s)"
    if stopped:
        message += f"; the sweep stopped past it ({stopped})"
    return message
