"""WAMIT-format coefficient files: ``.1`` (added mass and damping), ``.3`` (excitation,
Haskind or diffraction), ``.hst`` (hydrostatic stiffness), read into
:class:`~moorfsi.hydro.coefficients.HydroCoefficients` and written from it.

WAMIT's non-dimensional forms (``ULEN`` = L, m; rho, g of the case):

- ``.1``: ``PER I J Abar Bbar`` with ``A = rho L^k Abar``, ``B = rho omega L^k Bbar``,
  k = 3 (both translations), 4 (one rotation), 5 (both rotations); ``PER = 0`` is the
  infinite-frequency row (A only), ``PER < 0`` the zero-frequency one (skipped);
- ``.3``: ``PER BETA I |X| phase Re Im`` with ``X = rho g L^m Xbar`` per metre of wave
  amplitude, m = 2 (force), 3 (moment), ``BETA`` in degrees; WAMIT's time factor is
  ``e^{i omega t}``, so ``X = conj(Xbar)`` in the ``e^{-i omega t}`` convention used here;
- ``.hst``: ``I J Cbar`` with ``C = rho g L^k Cbar``, k = 2 (3,3), 3 (3,4/5...), 4 (rotations).

``PER`` is the wave period in s (WAMIT's default ``IPERIN = 1``).  DOF indices 1..6.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from moorfsi.hydro.coefficients import HydroCoefficients


def _rows(path: Path, columns: int):
    rows = []
    for number, line in enumerate(Path(path).read_text().splitlines(), 1):
        parts = line.replace("D", "E").split()
        if not parts:
            continue
        try:
            values = [float(p) for p in parts[:columns]]
        except ValueError:
            raise ValueError(f"{path}:{number}: expected {columns} numbers, got {line!r}") from None
        if len(values) < columns:
            raise ValueError(f"{path}:{number}: expected {columns} numbers, got {line!r}")
        rows.append(values)
    if not rows:
        raise ValueError(f"{path}: no data rows")
    return np.array(rows)


def _k_radiation(i, j):
    return 3 + (i >= 3) + (j >= 3)


def read_wamit(prefix, *, density: float, gravity: float = 9.81, ulen: float = 1.0,
               depth: float = math.inf, reference=(0.0, 0.0, 0.0), volume: float = 0.0
               ) -> HydroCoefficients:
    """Read ``prefix.1``, ``prefix.3`` and ``prefix.hst`` (``prefix`` a path without the
    extension).  ``reference``: the point the coefficients are about (WAMIT's body origin),
    which must be the CoG of the body that uses them."""
    prefix = Path(prefix)
    one = _rows(prefix.with_suffix(".1"), 4)
    periods = one[:, 0]
    freq_periods = np.unique(periods[periods > 0])[::-1]          # ascending omega
    omegas = 2 * math.pi / freq_periods
    index = {p: k for k, p in enumerate(freq_periods)}
    A = np.zeros((len(omegas), 6, 6))
    B = np.zeros((len(omegas), 6, 6))
    A_inf = np.zeros((6, 6)) if np.any(periods == 0) else None
    for row in _rows(prefix.with_suffix(".1"), 4):
        per, i, j = row[0], int(row[1]) - 1, int(row[2]) - 1
        if not (0 <= i < 6 and 0 <= j < 6):
            continue            # generalised modes beyond the rigid body
        scale = density * ulen ** _k_radiation(i, j)
        if per == 0:
            A_inf[i, j] = row[3] * scale
        elif per > 0:
            A[index[per], i, j] = row[3] * scale
    # the damping column is the 5th: read it with its own pass (rows at PER = 0 have 4)
    for line in prefix.with_suffix(".1").read_text().splitlines():
        parts = line.replace("D", "E").split()
        if len(parts) < 5:
            continue
        per, i, j = float(parts[0]), int(float(parts[1])) - 1, int(float(parts[2])) - 1
        if per > 0 and 0 <= i < 6 and 0 <= j < 6:
            k = index[per]
            B[k, i, j] = float(parts[4]) * density * omegas[k] * ulen ** _k_radiation(i, j)
    three = _rows(prefix.with_suffix(".3"), 7)
    headings_deg = np.unique(three[:, 1])
    X = np.zeros((len(omegas), len(headings_deg), 6), complex)
    for per, beta, i, _, _, re, im in three:
        i = int(i) - 1
        if per <= 0 or not 0 <= i < 6 or per not in index:
            continue
        scale = density * gravity * ulen ** (2 + (i >= 3))
        X[index[per], int(np.searchsorted(headings_deg, beta)), i] = (re - 1j * im) * scale
    C = np.zeros((6, 6))
    for i, j, value in _rows(prefix.with_suffix(".hst"), 3):
        i, j = int(i) - 1, int(j) - 1
        if 0 <= i < 6 and 0 <= j < 6:
            C[i, j] = value * density * gravity * ulen ** (2 + (i >= 3) + (j >= 3))
    return HydroCoefficients(omegas=omegas, added_mass=A, damping=B, excitation=X,
                             headings=np.radians(headings_deg), stiffness=C,
                             reference=np.asarray(reference, float), volume=volume,
                             density=density, gravity=gravity, depth=depth,
                             added_mass_infinite=A_inf, source=f"WAMIT files {prefix}.1/.3/.hst")


def write_wamit(coefficients: HydroCoefficients, prefix, ulen: float = 1.0) -> None:
    """Write ``prefix.1``, ``prefix.3``, ``prefix.hst`` (the inverse of :func:`read_wamit`)."""
    prefix = Path(prefix)
    prefix.parent.mkdir(parents=True, exist_ok=True)
    rho, g = coefficients.density, coefficients.gravity
    lines = []
    if coefficients.added_mass_infinite is not None:
        for i in range(6):
            for j in range(6):
                lines.append(f"{0.0:14.6E} {i + 1:5d} {j + 1:5d} "
                             f"{coefficients.added_mass_infinite[i, j] / (rho * ulen ** _k_radiation(i, j)):14.6E}")
    for k, omega in enumerate(coefficients.omegas[::-1]):
        kk = len(coefficients.omegas) - 1 - k
        per = 2 * math.pi / omega
        for i in range(6):
            for j in range(6):
                scale = rho * ulen ** _k_radiation(i, j)
                lines.append(f"{per:14.8E} {i + 1:5d} {j + 1:5d} "
                             f"{coefficients.added_mass[kk, i, j] / scale:14.8E} "
                             f"{coefficients.damping[kk, i, j] / (scale * omega):14.8E}")
    prefix.with_suffix(".1").write_text("\n".join(lines) + "\n")
    lines = []
    for k, omega in enumerate(coefficients.omegas[::-1]):
        kk = len(coefficients.omegas) - 1 - k
        per = 2 * math.pi / omega
        for h, beta in enumerate(coefficients.headings):
            for i in range(6):
                x = np.conj(coefficients.excitation[kk, h, i]) / (rho * g * ulen ** (2 + (i >= 3)))
                lines.append(f"{per:14.8E} {math.degrees(beta):10.4f} {i + 1:5d} {abs(x):14.8E} "
                             f"{math.degrees(np.angle(x)):12.6f} {x.real:14.8E} {x.imag:14.8E}")
    prefix.with_suffix(".3").write_text("\n".join(lines) + "\n")
    lines = [f"{i + 1:5d} {j + 1:5d} "
             f"{coefficients.stiffness[i, j] / (rho * g * ulen ** (2 + (i >= 3) + (j >= 3))):14.8E}"
             for i in range(6) for j in range(6)]
    prefix.with_suffix(".hst").write_text("\n".join(lines) + "\n")
