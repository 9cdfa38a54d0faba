"""Field types shared by the model and study schemas (pydantic)."""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field

from ..geometry.spacing import SPACINGS


def number(value):
    # YAML gives bools and strings for `yes` or `"1"`: neither is a number here.
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError("expected a number")
    if not math.isfinite(value):
        raise ValueError("expected a finite number")
    return float(value)


def integer(value):
    if isinstance(value, bool) or not isinstance(value, int):
        raise ValueError("expected an integer")
    return value


Number = Annotated[float, BeforeValidator(number)]
PositiveNumber = Annotated[float, BeforeValidator(number), Field(gt=0.0)]
Fraction = Annotated[float, BeforeValidator(number), Field(ge=0.0, le=1.0)]
NonNegativeNumber = Annotated[float, BeforeValidator(number), Field(ge=0.0)]
Count = Annotated[int, BeforeValidator(integer), Field(ge=1, le=10000)]
Index = Annotated[int, BeforeValidator(integer), Field(ge=0)]
Point = Annotated[list[Number], Field(min_length=3, max_length=3)]
SpacingName = Literal["uniform", "cosine", "sine", "sine_start"]
assert set(SpacingName.__args__) == set(SPACINGS)  # one list of spacings


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)
