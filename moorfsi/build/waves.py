"""The wave object of a case's ``[waves]`` table (``moorfsi.case.waves.WavesSection``)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from moorfsi.case.waves import WavesSection


class WaveInputError(ValueError):
    """A ``[waves]`` table that describes no usable wave; the message names the key."""


def _record(section: WavesSection, base_dir):
    if section.file is None:
        return np.asarray(section.times, float), np.asarray(section.elevation, float)
    path = Path(section.file)
    if not path.is_absolute() and base_dir is not None:
        path = Path(base_dir) / path
    try:
        data = np.loadtxt(path, delimiter=",", comments="#", ndmin=2)
    except (OSError, ValueError) as exc:
        raise WaveInputError(f"waves.file = {section.file!r}: cannot read a two-column CSV "
                             f"(time s, elevation m): {exc}") from None
    if data.shape[1] < 2 or data.shape[0] < 4:
        raise WaveInputError(f"waves.file = {section.file!r}: need at least 4 rows of "
                             "two columns (time s, elevation m)")
    return data[:, 0], data[:, 1]


def build_wave(section: WavesSection, depth: float, gravity: float = 9.81,
               base_dir: str | Path | None = None):
    """The wave object of a validated ``[waves]`` table in water of ``depth`` (m).

    Raises :class:`WaveInputError` (a ``ValueError``) naming the key when the wave is
    not usable (breaking, out of range, a solver failure, an unreadable record).
    ``base_dir``: the folder relative paths (``file``) are read from.
    """
    from moorfsi import waves

    problems = section.environment_problems(depth, gravity)
    if problems:
        raise WaveInputError("; ".join(problems))
    depth = math.inf if section.deep_water else float(depth)
    kind = section.type
    stretching = section.stretching
    try:
        if kind == "airy":
            wave = waves.Airy(section.height, section.period, depth, section.heading,
                              section.phase, gravity=gravity, stretching=stretching or "none")
        elif kind == "fenton":
            if stretching not in (None, "none"):
                raise WaveInputError("waves.stretching: Fenton waves are exact up to the "
                                     "surface; only 'none' applies")
            wave = waves.Fenton(section.height, section.period, depth, section.n_fourier,
                                current=section.current, criterion=section.current_criterion,
                                heading=section.heading, phase=section.phase,
                                gravity=gravity, height_steps=section.height_steps)
        elif kind in ("jonswap", "pierson-moskowitz"):
            spectrum = _spectrum(section, kind)
            f_min, f_max = section.frequency_band()
            wave = waves.Irregular(spectrum, depth, section.n_components, f_min, f_max,
                                   section.seed, heading=section.heading,
                                   spreading=section.spreading, gravity=gravity,
                                   stretching=stretching or "wheeler",
                                   spacing=section.spacing or "centres")
        elif kind == "focused":
            spectrum = _spectrum(section, section.spectrum)
            wave = waves.Focused(spectrum, depth, section.n_components, section.f_min,
                                 section.f_max, section.focus_x, section.focus_time,
                                 section.focus_amplitude, focus_shift=section.focus_shift,
                                 heading=section.heading, gravity=gravity,
                                 stretching=stretching or "wheeler",
                                 spacing=section.spacing or "endpoints")
        else:
            times, elevation = _record(section, base_dir)
            wave = waves.TimeSeriesWave(times, elevation, depth, gauge_x=section.gauge_x,
                                        heading=section.heading, f_min=section.f_min,
                                        f_max=section.f_max, gravity=gravity,
                                        stretching=stretching or "wheeler")
    except waves.FentonConvergenceError as exc:
        raise WaveInputError(f"waves (type 'fenton', height {section.height} m, period "
                             f"{section.period} s): {exc}") from None
    except WaveInputError:
        raise
    except (ValueError, ArithmeticError, np.linalg.LinAlgError) as exc:
        raise WaveInputError(f"waves (type {kind!r}): {exc}") from None
    if section.ramp_time > 0:
        wave = waves.Ramp(wave, section.ramp_time)
    return wave


def _spectrum(section: WavesSection, kind: str):
    from moorfsi import waves

    hs = section.hs if section.hs is not None else 1.0  # a focused wave uses the shape only
    if kind == "jonswap":
        return waves.JONSWAP(hs, section.tp, section.gamma, normalisation=section.normalisation)
    return waves.PiersonMoskowitz(hs, section.tp)
