"""``moorfsi rao CASE.toml``: the frequency-domain response of a potential-flow body, for
quick checks before a time-domain run.

The linear model is the time-domain run's (``moorfsi.build.bodies.frequency_domain_model``):
the BEM's A(omega), B(omega) and excitation (cached), the body's mass, the hydrostatics in
use and the lines linearised at the quasi-static equilibrium, the body's linear dampers.
For each wave frequency the motion amplitude per unit wave amplitude solves
``[-omega^2 (M + A) - i omega (B + B_lin) + C] X = F``; the natural periods are the
eigen-analysis of ``moorfsi.hydro.frequency.natural_modes``.  Without viscous drag and mean
drift: the RAOs are those of linear potential flow.

Writes ``rao.csv`` (omega, period, per free DOF the amplitude per metre of wave amplitude,
m/m or deg/m, and the phase in degrees: the motion peaks ``phase / 360`` of a period after
the wave crest at the body's reference point), ``rao.json`` (natural periods, the
model's matrices) and ``rao.png``.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from moorfsi.io.results import pyplot, write_csv
from moorfsi.rotations import DOF_NAMES


def parse_periods(text: str) -> np.ndarray:
    """``START:STOP:N`` (s, s, count >= 2) as N wave periods, evenly spaced in frequency
    between them.  Raises ValueError naming what is wrong."""
    parts = text.split(":")
    try:
        start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
        if len(parts) != 3:
            raise ValueError
    except (ValueError, IndexError):
        raise ValueError(f"--periods {text!r}: expected START:STOP:N, e.g. 0.8:3.0:40 (s, s, count)") from None
    if not (start > 0 and stop > 0 and start != stop and count >= 2):
        raise ValueError(f"--periods {text!r}: START and STOP must be positive and different, N at least 2")
    omegas = np.linspace(2 * math.pi / max(start, stop), 2 * math.pi / min(start, stop), count)
    return omegas


def band_problem(omegas, solved, periods: str) -> None:
    """Raise ValueError when a wave frequency is outside the BEM's solved band ``solved``
    (rad/s), where A, B and the excitation would only be held at the band's ends."""
    low, high = float(np.min(solved)), float(np.max(solved))
    if np.min(omegas) < low * (1 - 1e-9) or np.max(omegas) > high * (1 + 1e-9):
        raise ValueError(f"--periods {periods}: outside the periods the BEM solved, "
                         f"{2 * math.pi / high:.4g} to {2 * math.pi / low:.4g} s ([potential] omega_min = "
                         f"{low:g}, omega_max = {high:g} rad/s); widen those or ask for periods inside")


def response_table(model: dict, omegas=None) -> dict:
    """The RAOs and natural modes of a ``frequency_domain_model``: ``omegas`` (rad/s),
    ``rao`` (n, 6) complex (m/m, rad/m; locked DOFs zero), ``modes`` (``natural_modes``)."""
    from moorfsi.hydro.frequency import natural_modes, response_amplitude_operators

    coefficients = model["coefficients"]
    omegas, rao = response_amplitude_operators(
        coefficients, model["mass"], omegas, heading=model["heading"], free_dofs=model["free_dofs"],
        stiffness=model["stiffness"], extra_damping=model["damping"])
    modes = natural_modes(coefficients, model["mass"], free_dofs=model["free_dofs"],
                          stiffness=model["stiffness"], extra_damping=model["damping"])
    return {"omegas": omegas, "rao": rao, "modes": modes}


def rao_command(case, case_path: Path, out_dir: Path, periods: str | None = None, log=None) -> list[Path]:
    """Write rao.csv, rao.json and rao.png of ``case`` into ``out_dir``; return their paths."""
    from moorfsi.build.bodies import frequency_domain_model

    omegas = parse_periods(periods) if periods else None
    model = frequency_domain_model(case, Path(case_path).parent, log)
    if omegas is not None:
        band_problem(omegas, model["coefficients"].omegas, periods)
    table = response_table(model, omegas)
    omegas, rao = table["omegas"], table["rao"]
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    free = model["free_dofs"]
    header = ["omega_rad_s", "period_s"]
    for dof in free:
        unit = "m_per_m" if dof < 3 else "deg_per_m"
        header += [f"{DOF_NAMES[dof]}_amplitude_{unit}", f"{DOF_NAMES[dof]}_phase_deg"]
    rows = []
    for k, omega in enumerate(omegas):
        row = [float(omega), float(2 * math.pi / omega)]
        for dof in free:
            value = rao[k, dof] * (1.0 if dof < 3 else 180.0 / math.pi)
            row += [float(abs(value)), float(math.degrees(np.angle(value)))]
        rows.append(row)
    paths = [write_csv(out / "rao.csv", header, rows)]
    modes = [{"dof": DOF_NAMES[mode["dof"]], "period_s": mode["period"], "damped_period_s": mode["damped_period"],
              "damping_ratio": mode["zeta"]} for mode in table["modes"]]
    summary = {"case": str(case_path), "free_dofs": [DOF_NAMES[d] for d in free], "heading_rad": model["heading"],
               "equilibrium": [float(v) for v in model["equilibrium"]], "natural_modes": modes,
               "mass": model["mass"].tolist(), "stiffness": model["stiffness"].tolist(),
               "linear_damping": model["damping"].tolist(),
               "note": "linear potential flow: no viscous drag, no mean drift"}
    path = out / "rao.json"
    path.write_text(json.dumps(summary, indent=2) + "\n")
    paths.append(path)
    paths.append(_plot(case, omegas, rao, free, modes, out / "rao.png"))
    return paths


def _plot(case, omegas, rao, free, modes, path: Path) -> Path:
    plt = pyplot()
    periods = 2 * math.pi / omegas
    fig, axes = plt.subplots(len(free), 1, figsize=(8, 2.2 * len(free) + 0.8), sharex=True, squeeze=False)
    wave_period = getattr(case.waves, "period", None) if case.waves is not None else None
    for ax, dof in zip(axes[:, 0], free):
        scale = 1.0 if dof < 3 else 180.0 / math.pi
        ax.plot(periods, np.abs(rao[:, dof]) * scale, "o-", ms=3)
        ax.set_ylabel(f"{DOF_NAMES[dof]} ({'m/m' if dof < 3 else 'deg/m'})")
        for mode in modes:
            if mode["dof"] == DOF_NAMES[dof]:
                ax.axvline(mode["period_s"], color="grey", ls=":", lw=0.8)
        if wave_period is not None:
            ax.axvline(wave_period, color="r", ls="--", lw=0.8, label=f"the case's wave, T = {wave_period:g} s")
            ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("wave period (s)")
    fig.suptitle(f"{case.name}: response amplitude operators (linear potential flow)\n"
                 "dotted: natural periods", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
