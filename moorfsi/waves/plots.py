"""Plots of a wave (PNG files), from plain arguments: the wave object, the gauges, the
duration.  (``moorfsi waves CASE.toml`` reads them from a case: ``moorfsi.runs.waves_run``.)

- ``waves_elevation.png``: the elevation at the gauges against time;
- ``waves_spectrum.png`` (random, focused and measured waves): the target spectrum and
  the discretised components;
- ``waves_profile.png``: the elevation along x at one instant (the focus time for a
  focused wave);
- ``waves_velocity_profile.png``: horizontal and vertical velocity from the seabed (or
  half a wavelength down in deep water) to the surface, under a crest and a trough.
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from moorfsi.waves.irregular import Focused, Irregular, TimeSeriesWave  # noqa: E402
from moorfsi.waves.ramp import Ramp  # noqa: E402


def _inner(wave):
    return wave.wave if isinstance(wave, Ramp) else wave


def _reference_period(wave) -> float:
    inner = _inner(wave)
    if hasattr(inner, "period"):
        return float(inner.period)
    if hasattr(inner, "spectrum"):
        return float(inner.spectrum.tp)
    weights = inner.amplitudes**2
    return float(1.0 / (np.sum(weights * inner.frequencies) / np.sum(weights)))


def default_duration(wave) -> float:
    """A plot length (s) that shows the wave: twice the focus time (focused), the record
    (measured), 100 periods (random), else 10 periods plus the ramp."""
    inner = _inner(wave)
    if isinstance(inner, Focused):
        return 2.0 * inner.focus_time if inner.focus_time > 0 else 20 * _reference_period(wave)
    if isinstance(inner, TimeSeriesWave):
        return inner.record_duration
    if isinstance(inner, Irregular):
        return 100.0 * _reference_period(wave)
    ramp_time = wave.ramp_time if isinstance(wave, Ramp) else 0.0
    return 10.0 * _reference_period(wave) + ramp_time


def plot_wave(wave, out_dir, gauges_x=(0.0,), duration: float | None = None, *,
              label: str = "") -> list[Path]:
    """Write the plots of ``wave`` into ``out_dir`` and return their paths.

    ``gauges_x``: gauge positions (m, at y = 0), the first one also for the velocity
    profiles; ``duration`` (s): of the elevation record, ``default_duration(wave)`` if
    None; ``label``: names the wave in the titles (e.g. the case's wave type).
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    gauges = [float(x) for x in gauges_x]
    if not gauges:
        raise ValueError("plot_wave needs at least one gauge position (m)")
    duration = default_duration(wave) if duration is None else float(duration)
    period = _reference_period(wave)
    t = np.linspace(0.0, duration, max(2000, int(40 * duration / period)))
    paths = []

    fig, ax = plt.subplots(figsize=(8, 3.5))
    for x in gauges:
        ax.plot(t, wave.elevation(x, 0.0, t), lw=0.9, label=f"x = {x:g} m")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("elevation (m)")
    ax.set_title(f"{label + ' ' if label else ''}wave: elevation at the gauges")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    paths.append(_save(fig, out_dir / "waves_elevation.png"))

    inner = _inner(wave)
    if isinstance(inner, (Irregular, Focused, TimeSeriesWave)):
        fig, ax = plt.subplots(figsize=(6, 3.5))
        f = inner.frequencies
        if isinstance(inner, TimeSeriesWave):
            ax.plot(f, inner.amplitudes, "o-", ms=2, lw=0.8, label="FFT amplitudes")
            ax.set_ylabel("amplitude (m)")
        else:
            dense = np.linspace(0.5 * f.min(), 1.2 * f.max(), 800)
            ax.plot(dense, inner.spectrum(dense), "k-", lw=1, label=repr(inner.spectrum))
            ax.plot(f, inner.spectrum(f), "o", ms=3, label=f"{f.size} components")
            ax.set_ylabel("S (m$^2$/Hz)")
            if isinstance(inner, Focused):
                ax2 = ax.twinx()
                ax2.bar(f, inner.amplitudes, width=0.6 * inner.bandwidths[0], alpha=0.3,
                        color="C1")
                ax2.set_ylabel("component amplitude (m)", color="C1")
        ax.set_xlabel("f (Hz)")
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
        paths.append(_save(fig, out_dir / "waves_spectrum.png"))

    instant = inner.focus_time if isinstance(inner, Focused) else t[-1]
    length = _reference_length(wave, period)
    x0 = inner.focus_x if isinstance(inner, Focused) else gauges[0]
    x = np.linspace(x0 - 2 * length, x0 + 2 * length, 2000)
    fig, ax = plt.subplots(figsize=(8, 3))
    ax.plot(x, wave.elevation(x, 0.0, instant), lw=1)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("elevation (m)")
    ax.set_title(f"elevation along x at t = {instant:g} s")
    ax.grid(alpha=0.3)
    paths.append(_save(fig, out_dir / "waves_profile.png"))

    eta_gauge = wave.elevation(gauges[0], 0.0, t)
    crest_t, trough_t = t[np.argmax(eta_gauge)], t[np.argmin(eta_gauge)]
    bottom = -wave.depth if math.isfinite(wave.depth) else -0.5 * length
    fig, axes = plt.subplots(1, 2, figsize=(8, 4), sharey=True)
    for name, when in (("crest", crest_t), ("trough", trough_t)):
        top = float(wave.elevation(gauges[0], 0.0, when))
        z = np.linspace(bottom, top, 200)
        velocity = wave.velocity(gauges[0], 0.0, z, when)
        axes[0].plot(velocity[:, 0], z, label=f"{name} (t = {when:.3g} s)")
        axes[1].plot(velocity[:, 2], z, label=name)
    axes[0].set_xlabel("u (m/s)")
    axes[1].set_xlabel("w (m/s)")
    axes[0].set_ylabel("z (m)")
    axes[0].legend(fontsize=8)
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.suptitle(f"velocity under crest and trough at x = {gauges[0]:g} m")
    paths.append(_save(fig, out_dir / "waves_velocity_profile.png"))
    return paths


def _reference_length(wave, period):
    inner = _inner(wave)
    if hasattr(inner, "wavelength"):
        return float(inner.wavelength)
    from moorfsi.waves.dispersion import linear_wavelength

    return linear_wavelength(period, wave.depth, wave.gravity)


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
