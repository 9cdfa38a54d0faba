"""The one central-difference check the derivative tests share."""

from __future__ import annotations

from typing import Callable, TypeVar

Value = TypeVar("Value")


def central(at: Callable[[float], Value], step: float) -> Value:
    """``(at(+step) - at(-step)) / (2 step)``: ``at(offset)`` evaluates the function a signed
    ``offset`` away from the point (along a parameter or a direction).  Second-order accurate,
    so with a step of 1e-4 ... 1e-6 of the scale it checks an exact derivative to about 1e-8
    ... 1e-10 relative, far below any error a wrong derivative makes."""
    return (at(step) - at(-step)) / (2.0 * step)
