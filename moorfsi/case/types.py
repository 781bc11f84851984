"""Shared field types and the strict base model of the case-file sections.

Every number is strict: an integer or a float is a number (TOML ``depth = 200`` works),
but a bool (``mass = true``), a string (``EA = "6029.0"``), a list, NaN or infinity is an
error that names the key.  Integers (counts) take integers only, flags take ``true`` /
``false`` only.  Each number also has a range: by default magnitudes up to
:data:`MAX_MAGNITUDE`; physical quantities (depth, densities, gravity, masses, lengths)
carry their own range, stated in the message.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import AfterValidator, BaseModel, ConfigDict, Field
from pydantic import Strict as StrictInput

#: the largest magnitude of a number without its own range (SI units): beyond it a value
#: is a typo (1e300), not a structure
MAX_MAGNITUDE = 1e15


def _bounds_text(low, high, low_open, high_open, unit) -> str:
    left = "(" if low_open else "["
    right = ")" if high_open else "]"
    lo = "-inf" if low is None else f"{low:g}"
    hi = "inf" if high is None else f"{high:g}"
    return f"{left}{lo}, {hi}{right}{' ' + unit if unit else ''}"


def in_range(low=None, high=None, *, unit: str = "", low_open: bool = False,
             high_open: bool = False, note: str = ""):
    """An AfterValidator that refuses a number outside [low, high] (open ends as asked),
    the range (and ``note``, why) in the message."""
    text = _bounds_text(low, high, low_open, high_open, unit)

    def check(value):
        if not math.isfinite(value):
            raise ValueError(f"must be a finite number in {text}")
        below = low is not None and (value <= low if low_open else value < low)
        above = high is not None and (value >= high if high_open else value > high)
        if below:
            rule = f"greater than {low:g}" if low_open else f"greater than or equal to {low:g}"
        elif above:
            rule = f"less than {high:g}" if high_open else f"at most {high:g}"
        if below or above:
            raise ValueError(f"must be {rule}{' ' + unit if unit else ''}: outside the allowed "
                             f"range {text}{'; ' + note if note else ''}")
        return value

    return AfterValidator(check)


def Number(low=None, high=None, *, unit: str = "", low_open: bool = False,
           high_open: bool = False, note: str = ""):
    """A strict float field in a range (ints accepted, bools and strings refused)."""
    low = -MAX_MAGNITUDE if low is None else low
    high = MAX_MAGNITUDE if high is None else high
    return Annotated[float, StrictInput(), Field(allow_inf_nan=False),
                     in_range(low, high, unit=unit, low_open=low_open, high_open=high_open,
                              note=note)]


def Count(low=None, high=10**9):
    """A strict integer field (no bools, floats or strings) in [low, high]."""
    return Annotated[int, StrictInput(), Field(ge=low, le=high)]


FiniteFloat = Number()
PositiveFloat = Number(0, low_open=True)
NonNegativeFloat = Number(0)
Flag = Annotated[bool, StrictInput()]
Vector3 = Annotated[list[FiniteFloat], Field(min_length=3, max_length=3)]
Vector6 = Annotated[list[FiniteFloat], Field(min_length=6, max_length=6)]

# physical quantities (SI): the ranges say where the models hold and catch typos
Depth = Number(0, 11000.0, unit="m", low_open=True,
               note="the deepest ocean is about 10,994 m")
Gravity = Number(0.1, 100.0, unit="m/s^2", note="the Earth's is 9.81 m/s^2")
LiquidDensity = Number(500.0, 3000.0, unit="kg/m^3",
                       note="sea water is about 1025 kg/m^3, fresh water 998 kg/m^3")
GasDensity = Number(0, 100.0, unit="kg/m^3", low_open=True,
                    note="air is about 1.2 kg/m^3")
Mass = Number(0, 1e10, unit="kg", low_open=True,
              note="the largest floating structures weigh about 1e9 kg")
Length = Number(0, 1e5, unit="m", low_open=True)
Coordinate = Number(-1e5, 1e5, unit="m")
KinematicViscosity = Number(0, 10.0, unit="m^2/s")
Duration = Number(0, 1e9, unit="s", low_open=True)


DOF = Literal["surge", "sway", "heave", "roll", "pitch", "yaw"]


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", validate_default=True)


def column_sections_error(sections: list[list[float]]) -> str | None:
    """What is wrong with a stepped column's ``sections`` = [[radius, z_top, z_bottom], ...]
    (m, top to bottom, each section's top on the bottom of the one above), or None."""
    for k, (radius, top, bottom) in enumerate(sections):
        if radius <= 0:
            return f"sections.{k}: radius {radius} must be > 0 (m)"
        if bottom >= top:
            return f"sections.{k}: z_bottom {bottom} must be below z_top {top}"
        if k and abs(sections[k - 1][2] - top) > 1e-9:
            return (f"sections.{k}: z_top {top} must equal the z_bottom "
                    f"{sections[k - 1][2]} of the section above")
    return None
