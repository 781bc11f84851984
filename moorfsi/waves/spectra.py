"""Wave spectra S(f) in m^2/Hz of frequency f in Hz.

JONSWAP as thesis III.54-56 with Goda's coefficient beta_J.  Goda's beta_J is fitted to
the significant height H_1/3 of zero-crossing analysis, which is about 0.97 H_m0
(= 4 sqrt(m0)) for gamma = 3.3: integrated, the literal III.54-56 spectrum has
4 sqrt(m0) = 1.034 Hs (gamma = 3.3; 1.046 at gamma = 1, 1.028 at gamma = 7).  The default
``normalisation="m0"`` keeps Goda's shape and rescales it so that 4 sqrt(m0) = Hs
exactly over f in (0, inf); ``normalisation="goda"`` is the literal thesis formula.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import quad

NORMALISATIONS = ("m0", "goda")


class Spectrum:
    """A one-sided frequency spectrum; call it with f (Hz) to get S (m^2/Hz)."""

    hs: float
    tp: float

    @property
    def peak_frequency(self) -> float:
        """f_p = 1/T_p (Hz)."""
        return 1.0 / self.tp

    def __call__(self, f):
        raise NotImplementedError

    def moment(self, order: int = 0, f_min: float = 0.0, f_max: float = math.inf) -> float:
        """Spectral moment m_n = integral f^n S(f) df (m^2 Hz^n), by adaptive quadrature."""
        lower = max(f_min, 1e-3 * self.peak_frequency)
        upper = min(f_max, 1000.0 * self.peak_frequency)
        points = [p for p in (self.peak_frequency,) if lower < p < upper]
        value, _ = quad(lambda f: f**order * float(self(f)), lower, upper, points=points,
                        limit=400, epsabs=0.0, epsrel=1e-12)
        return value

    def significant_height(self, f_min: float = 0.0, f_max: float = math.inf) -> float:
        """H_m0 = 4 sqrt(m0) (m) over the band."""
        return 4.0 * math.sqrt(self.moment(0, f_min, f_max))


def _check(hs, tp):
    if not (hs > 0 and math.isfinite(hs)):
        raise ValueError(f"hs must be positive (m), got {hs!r}")
    if not (tp > 0 and math.isfinite(tp)):
        raise ValueError(f"tp must be positive (s), got {tp!r}")


class PiersonMoskowitz(Spectrum):
    """S(f) = (5/16) Hs^2 f_p^4 f^-5 exp(-(5/4) (f_p/f)^4); 4 sqrt(m0) = Hs exactly."""

    def __init__(self, hs: float, tp: float):
        _check(hs, tp)
        self.hs = float(hs)
        self.tp = float(tp)

    def __call__(self, f):
        f = np.asarray(f, dtype=float)
        fp = self.peak_frequency
        with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
            s = 5.0 / 16.0 * self.hs**2 * fp**4 * f**-5.0 * np.exp(-1.25 * (fp / f) ** 4)
        return np.where(f > 0, s, 0.0)

    def __repr__(self):
        return f"PiersonMoskowitz(hs={self.hs}, tp={self.tp})"


def goda_beta(gamma: float) -> float:
    """Goda's beta_J (thesis III.56)."""
    return (0.0624 * (1.094 - 0.01915 * math.log(gamma))
            / (0.230 + 0.0336 * gamma - 0.185 / (1.9 + gamma)))


class JONSWAP(Spectrum):
    """S(f) = beta Hs^2 Tp^-4 f^-5 exp(-(5/4)(Tp f)^-4) gamma^exp(-(f Tp - 1)^2 / (2 sigma^2)),
    sigma = 0.07 for f <= f_p and 0.09 above (thesis III.54-56).

    ``gamma``: peak enhancement, 1 to 10 (typically 1-7, mean 3.3).
    ``normalisation``: ``"m0"`` (default, beta such that 4 sqrt(m0) = Hs) or ``"goda"``
    (beta = Goda's beta_J of III.56 literally).
    """

    def __init__(self, hs: float, tp: float, gamma: float = 3.3, *,
                 normalisation: str = "m0"):
        _check(hs, tp)
        if not (1.0 <= gamma <= 10.0):
            raise ValueError(f"gamma must be between 1 and 10, got {gamma!r}")
        if normalisation not in NORMALISATIONS:
            raise ValueError(f"normalisation must be one of {NORMALISATIONS}, "
                             f"got {normalisation!r}")
        self.hs = float(hs)
        self.tp = float(tp)
        self.gamma = float(gamma)
        self.normalisation = normalisation
        self.beta = goda_beta(self.gamma)
        self.goda_beta = self.beta
        if normalisation == "m0":
            self.beta *= (self.hs / self.significant_height()) ** 2

    def __call__(self, f):
        f = np.asarray(f, dtype=float)
        tp = self.tp
        sigma = np.where(f <= 1.0 / tp, 0.07, 0.09)
        with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
            s = (self.beta * self.hs**2 * tp**-4 * f**-5.0 * np.exp(-1.25 * (tp * f) ** -4)
                 * self.gamma ** np.exp(-((f * tp - 1.0) ** 2) / (2 * sigma**2)))
        return np.where(f > 0, s, 0.0)

    def __repr__(self):
        return (f"JONSWAP(hs={self.hs}, tp={self.tp}, gamma={self.gamma}, "
                f"normalisation={self.normalisation!r})")
