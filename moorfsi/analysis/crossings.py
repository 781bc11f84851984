"""Zero crossings, periods, extrema, logarithmic decrement and zero-crossing wave heights.

Sign convention for crossings: a sample is negative when its sign bit is set
(``numpy.signbit``: -0.0 is negative, +0.0 positive).
"""

from __future__ import annotations

import math

import numpy as np

DIRECTIONS = ("up", "down", "both")


def _check_direction(direction: str) -> None:
    if direction not in DIRECTIONS:
        raise ValueError(f"direction must be one of {DIRECTIONS}, got {direction!r}")


def _sign_changes(s: np.ndarray, direction: str) -> np.ndarray:
    """Indices i where the sign of s changes between samples i and i + 1 in ``direction``."""
    negative = np.signbit(s)
    if direction == "both":
        i = np.flatnonzero(negative[:-1] != negative[1:])
    elif direction == "up":
        i = np.flatnonzero(negative[:-1] & ~negative[1:])
    else:
        i = np.flatnonzero(~negative[:-1] & negative[1:])
    return i[s[i] != s[i + 1]]          # -0.0 next to +0.0 is no crossing


def zero_crossings(time, signal, direction: str = "up", band: float = 0.0) -> np.ndarray:
    """Times (s) where ``signal`` crosses zero in ``direction`` ("up", "down", "both").

    band = 0: every sign change between two samples, its time interpolated linearly
    between them.  band > 0 (for records with step-to-step noise): a crossing is counted
    when the signal goes from beyond -level to beyond +level (up; the reverse for down),
    level = band * sqrt(2) * std(signal) (band times the amplitude of a sinusoid of that
    standard deviation), and its time is the root of a straight line fitted (least
    squares) to the samples of that flank, from the last sample beyond the starting
    level to the first beyond the other.  The signal is used as given: subtract its
    mean first if it oscillates about a non-zero level.
    """
    _check_direction(direction)
    time, s = np.asarray(time, dtype=float), np.asarray(signal, dtype=float)
    if band == 0.0:
        i = _sign_changes(s, direction)
        return time[i] - s[i] * (time[i + 1] - time[i]) / (s[i + 1] - s[i])
    if band < 0.0:
        raise ValueError(f"band must be >= 0, got {band!r}")
    level = band * math.sqrt(2.0) * s.std()
    up, down = direction in ("up", "both"), direction in ("down", "both")
    crossings, last_low, last_high = [], None, None
    for i, value in enumerate(s):
        if value < -level:
            if down and last_high is not None:
                crossings.append(_flank_root(time, s, last_high, i))
            last_high, last_low = None, i
        elif value > level:
            if up and last_low is not None:
                crossings.append(_flank_root(time, s, last_low, i))
            last_low, last_high = None, i
    return np.array(crossings, dtype=float)


def _flank_root(time, s, first, last):
    flank = slice(first, last + 1)
    slope, intercept = np.polyfit(time[flank], s[flank], 1)
    return -intercept / slope


def mean_period(time, signal, direction: str = "up", band: float = 0.0,
                remove_mean: bool = False) -> float:
    """Mean period (s) from the first to the last zero crossing of ``signal`` (see
    :func:`zero_crossings` for ``direction`` and ``band``): (t_last - t_first) / (n - 1)
    for up or down crossings, twice that for both.  remove_mean: subtract the record's
    mean first.  NaN when the crossings do not span one period (fewer than 2 up or down
    crossings, 3 in both directions)."""
    _check_direction(direction)
    s = np.asarray(signal, dtype=float)
    if remove_mean:
        s = s - s.mean()
    crossings = zero_crossings(time, s, direction, band)
    per_crossing = 2.0 if direction == "both" else 1.0
    if len(crossings) < (3 if direction == "both" else 2):
        return math.nan
    return float(per_crossing * (crossings[-1] - crossings[0]) / (len(crossings) - 1))


# ---------------------------------------------------------------------- extrema
def extrema(signal) -> np.ndarray:
    """Indices of the interior samples where the slope of ``signal`` changes sign
    (local maxima and minima in time order; a flat top counts at its last sample when
    the signal then falls)."""
    d = np.diff(np.asarray(signal, dtype=float))
    return np.flatnonzero(np.signbit(d[:-1]) != np.signbit(d[1:])) + 1


def peaks(time, signal) -> tuple[np.ndarray, np.ndarray]:
    """(times (s), values (signal's unit)) of the local maxima of ``signal`` (sample
    resolution, no interpolation)."""
    time, s = np.asarray(time, dtype=float), np.asarray(signal, dtype=float)
    i = extrema(s)
    i = i[np.signbit(np.diff(s)[i])]          # falling after the extremum
    return time[i], s[i]


def troughs(time, signal) -> tuple[np.ndarray, np.ndarray]:
    """(times (s), values (signal's unit)) of the local minima of ``signal``."""
    time, s = np.asarray(time, dtype=float), np.asarray(signal, dtype=float)
    i = extrema(s)
    i = i[~np.signbit(np.diff(s)[i])]         # rising after the extremum
    return time[i], s[i]


def swing_amplitudes(signal) -> np.ndarray:
    """|signal| at its successive extrema, one per swing (half period) of an oscillation
    about zero (signal's unit)."""
    s = np.asarray(signal, dtype=float)
    return np.abs(s[extrema(s)])


def log_increment_per_swing(signal) -> float:
    """Least-squares slope of ln|extremum| against the swing number (1/swing; negative
    for a decaying oscillation about zero).  NaN below 3 non-zero extrema."""
    amplitudes = swing_amplitudes(signal)
    amplitudes = amplitudes[amplitudes > 0]
    if len(amplitudes) < 3:
        return math.nan
    return float(np.polyfit(np.arange(len(amplitudes)), np.log(amplitudes), 1)[0])


def logarithmic_decrement(signal) -> float:
    """Logarithmic decrement delta = ln(x_n / x_{n+1}) per period (dimensionless) of a free
    decay about zero, from the least-squares fit over all its swings:
    delta = -2 * :func:`log_increment_per_swing`.  For x = x0 e^{-zeta omega t} cos(omega_d t),
    delta = 2 pi zeta / sqrt(1 - zeta^2)."""
    return -2.0 * log_increment_per_swing(signal)


def damping_ratio(decrement: float) -> float:
    """Damping ratio zeta (dimensionless) from the logarithmic decrement per period:
    zeta = delta / sqrt(4 pi^2 + delta^2)."""
    return decrement / math.sqrt(4 * math.pi ** 2 + decrement ** 2)


# ---------------------------------------------------------------------- wave heights
def zero_crossing_heights(time, elevation, mean_level: float | None = None) -> np.ndarray:
    """Heights (m, or the signal's unit) of the individual waves between successive zero
    up-crossings of eta - mean_level (mean of the record by default): max - min of the
    samples of each wave, from the first sample after an up-crossing to the last sample
    before the next."""
    eta = np.asarray(elevation, dtype=float)
    level = float(np.mean(eta)) if mean_level is None else mean_level
    up = _sign_changes(eta - level, "up") + 1
    return np.array([eta[a:b].max() - eta[a:b].min() for a, b in zip(up[:-1], up[1:])])
