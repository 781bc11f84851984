"""The ``[waves]`` table of a case file, and the wave object it describes.

```toml
[environment]
depth = 0.4

[waves]
type = "focused"          # airy | fenton | jonswap | pierson-moskowitz | focused | timeseries
tp = 1.0
n_components = 29
f_min = 0.6
f_max = 1.6
focus_x = 7.0
focus_time = 20.0
focus_amplitude = 0.06
focus_shift = 0.5         # thesis V.16
```

:class:`WavesSection` checks each key on its own and which keys go with which type;
:meth:`WavesSection.environment_problems` checks the wave against the water depth
(breaking, range of the theory); ``moorfsi.build.waves.build_wave`` makes the wave object.
Units SI, angles in radians.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from moorfsi.case.types import Count, FiniteFloat, Flag, NonNegativeFloat, Number, PositiveFloat

from moorfsi.waves.dispersion import fenton_breaking_height, linear_wavelength

WAVE_TYPES = ("airy", "fenton", "jonswap", "pierson-moskowitz", "focused", "timeseries")

_COMMON = {"type", "heading", "deep_water", "stretching", "ramp_time", "gauges_x",
           "duration", "allow_out_of_range"}
_SPECTRAL = {"hs", "tp", "n_components", "f_min", "f_max", "spacing"}
#: keys allowed for each type (besides the common ones) and the keys each type needs
ALLOWED = {
    "airy": {"height", "period", "phase"},
    "fenton": {"height", "period", "phase", "n_fourier", "current", "current_criterion",
               "height_steps"},
    "jonswap": _SPECTRAL | {"gamma", "normalisation", "seed", "spreading"},
    "pierson-moskowitz": _SPECTRAL | {"seed", "spreading"},
    "focused": _SPECTRAL | {"gamma", "normalisation", "spectrum", "focus_x", "focus_time",
                            "focus_amplitude", "focus_shift"},
    "timeseries": {"file", "times", "elevation", "gauge_x", "f_min", "f_max"},
}
REQUIRED = {
    "airy": ("height", "period"),
    "fenton": ("height", "period"),
    "jonswap": ("hs", "tp", "n_components"),
    "pierson-moskowitz": ("hs", "tp", "n_components"),
    "focused": ("tp", "n_components", "f_min", "f_max", "focus_x", "focus_time",
                "focus_amplitude"),
    "timeseries": (),
}
#: Ursell number H lambda^2 / d^3 above which linear (Airy) theory is out of range
URSELL_LIMIT_AIRY = 26.0
#: lambda / d above which Fenton's Fourier method is out of range (cnoidal regime)
WAVELENGTH_DEPTH_LIMIT_FENTON = 50.0


class WavesSection(BaseModel):
    """The ``[waves]`` table.  ``type`` picks the theory; every other key is checked
    against the keys that type uses (see ``ALLOWED``)."""

    model_config = ConfigDict(extra="forbid")

    type: Literal["airy", "fenton", "jonswap", "pierson-moskowitz", "focused", "timeseries"]
    # regular waves
    height: PositiveFloat | None = None
    period: PositiveFloat | None = None
    phase: FiniteFloat = 0.0
    n_fourier: Count(2, 100) = 20
    current: FiniteFloat = 0.0
    current_criterion: Literal["eulerian", "stokes"] = "eulerian"
    height_steps: Count(1, 200) | None = None
    # spectra and random / focused waves
    hs: PositiveFloat | None = None
    tp: PositiveFloat | None = None
    gamma: Number(1.0, 10.0) = 3.3
    normalisation: Literal["m0", "goda"] = "m0"
    spectrum: Literal["jonswap", "pierson-moskowitz"] = "jonswap"
    n_components: Count(1, 10000) | None = None
    f_min: PositiveFloat | None = None
    f_max: PositiveFloat | None = None
    spacing: Literal["centres", "endpoints"] | None = None
    seed: Count(0, 2**63 - 1) = 0
    spreading: Number(0, 1000.0, low_open=True) | None = None
    focus_x: FiniteFloat | None = None
    focus_time: FiniteFloat | None = None
    focus_amplitude: PositiveFloat | None = None
    focus_shift: FiniteFloat = 0.0
    # measured elevation record
    file: Annotated[str, Field(min_length=1)] | None = None
    times: Annotated[list[FiniteFloat], Field(min_length=4, max_length=10**6)] | None = None
    elevation: Annotated[list[FiniteFloat], Field(min_length=4, max_length=10**6)] | None = None
    gauge_x: FiniteFloat = 0.0
    # all types
    heading: FiniteFloat = 0.0
    deep_water: Flag = False
    stretching: Literal["none", "wheeler"] | None = None
    ramp_time: NonNegativeFloat = 0.0
    gauges_x: Annotated[list[FiniteFloat], Field(max_length=100)] | None = None
    duration: PositiveFloat | None = None
    allow_out_of_range: Flag = False

    @model_validator(mode="after")
    def _keys_fit_the_type(self):
        allowed = ALLOWED[self.type] | _COMMON
        problems = []
        extra = sorted(self.model_fields_set - allowed)
        for key in extra:
            problems.append(f"key {key!r} does not apply to type {self.type!r} (keys for "
                            f"{self.type!r}: {', '.join(sorted(allowed - {'type'}))})")
        for key in REQUIRED[self.type]:
            if getattr(self, key) is None:
                problems.append(f"type {self.type!r} needs the key {key!r}")
        if self.f_min is not None and self.f_max is not None and self.f_min >= self.f_max:
            problems.append(f"f_min = {self.f_min} Hz must be below f_max = {self.f_max} Hz")
        if self.type == "timeseries":
            inline = self.times is not None or self.elevation is not None
            if self.file is not None and inline:
                problems.append("give either 'file' or 'times' and 'elevation', not both")
            elif self.file is None and not (self.times is not None and self.elevation is not None):
                problems.append("type 'timeseries' needs 'file' (CSV: time s, elevation m) "
                                "or both 'times' and 'elevation'")
            elif inline and len(self.times) != len(self.elevation):
                problems.append(f"'times' has {len(self.times)} values but 'elevation' has "
                                f"{len(self.elevation)}")
        if self.tp is not None and self.f_min is not None and self.f_max is not None:
            if not self.f_min < 1.0 / self.tp < self.f_max:
                problems.append(f"the peak frequency 1/tp = {1.0 / self.tp:.4g} Hz is outside "
                                f"[f_min, f_max] = [{self.f_min}, {self.f_max}] Hz")
        if self.type == "focused" and self.n_components is not None and self.n_components < 2:
            problems.append("type 'focused' needs n_components >= 2")
        if problems:
            raise ValueError("; ".join(problems))
        return self

    # -- checks that need the environment ------------------------------------------------
    def environment_problems(self, depth: float, gravity: float = 9.81) -> list[str]:
        """Problems of this wave in water of ``depth`` (m): breaking steepness exceeded,
        or period / depth out of range of the theory.  Empty when the wave is usable."""
        depth = math.inf if self.deep_water else depth
        try:
            return self._environment_problems(depth, gravity)
        except (ValueError, ArithmeticError) as exc:
            return [f"waves ({self.type!r}) in depth {depth} m cannot be evaluated: {exc}"]

    def _environment_problems(self, depth: float, gravity: float) -> list[str]:
        problems = []
        if self.type in ("airy", "fenton"):
            problems += _regular_problems(self, depth, gravity)
        elif self.type in ("jonswap", "pierson-moskowitz", "focused"):
            limit = fenton_breaking_height(self.tp, depth, gravity)
            if self.hs is not None and self.hs > limit:
                problems.append(f"waves.hs = {self.hs} m exceeds the breaking limit "
                                f"{limit:.4g} m of a regular wave of period tp = {self.tp} s "
                                f"in depth {depth} m (Fenton 1990 highest wave)")
            if self.type == "focused" and math.isfinite(depth) and self.focus_amplitude >= depth:
                problems.append(f"waves.focus_amplitude = {self.focus_amplitude} m is not "
                                f"below the depth {depth} m")
        return problems

    def frequency_band(self) -> tuple[float, float]:
        """[f_min, f_max] (Hz); defaults 0.5/tp to 3/tp for spectra."""
        f_min = self.f_min if self.f_min is not None else 0.5 / self.tp
        f_max = self.f_max if self.f_max is not None else 3.0 / self.tp
        return f_min, f_max


def _regular_problems(section: WavesSection, depth, gravity):
    problems = []
    height, period = section.height, section.period
    length = linear_wavelength(period, depth, gravity)
    limit = fenton_breaking_height(period, depth, gravity)
    miche = 0.142 * length * (1.0 if math.isinf(depth) else math.tanh(2 * math.pi * depth / length))
    if height > limit:
        problems.append(
            f"waves.height = {height} m exceeds the breaking limit: H/H_max = "
            f"{height / limit:.3f} with H_max = {limit:.4g} m (Fenton 1990 highest wave; "
            f"Miche 0.142 lambda tanh(kd) = {miche:.4g} m) for period {period} s in depth "
            f"{depth} m; steepness H/lambda = {height / length:.4g}")
        return problems
    if section.allow_out_of_range or math.isinf(depth):
        return problems
    if section.type == "airy":
        ursell = height * length**2 / depth**3
        if ursell > URSELL_LIMIT_AIRY:
            problems.append(
                f"waves.period = {period} s in depth {depth} m is out of range for linear "
                f"theory: Ursell number H lambda^2/d^3 = {ursell:.3g} > {URSELL_LIMIT_AIRY} "
                "(use type = 'fenton', or allow_out_of_range = true)")
    else:
        ratio = length / depth
        if ratio > WAVELENGTH_DEPTH_LIMIT_FENTON:
            problems.append(
                f"waves.period = {period} s in depth {depth} m is out of range for Fenton's "
                f"Fourier method: lambda/d = {ratio:.3g} > {WAVELENGTH_DEPTH_LIMIT_FENTON} "
                "(cnoidal regime; allow_out_of_range = true to try anyway)")
    return problems
