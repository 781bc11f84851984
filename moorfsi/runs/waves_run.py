"""``moorfsi waves CASE.toml``: the plots of a case's ``[waves]`` table.

The glue between the case schema and :mod:`moorfsi.waves.plots` (which takes plain
arguments): build the wave of the table, pick the gauges and the duration, plot.
"""

from __future__ import annotations

from pathlib import Path

from moorfsi.build.waves import build_wave
from moorfsi.constants import GRAVITY
from moorfsi.waves.plots import plot_wave


def waves_command(section, depth: float, out_dir, gauges_x=None, *, gravity: float = GRAVITY,
                  base_dir=None) -> list[Path]:
    """Write the plots of a ``[waves]`` section into ``out_dir``; return their paths.

    ``gauges_x`` (m) defaults to the table's ``gauges_x`` (or x = 0), the duration to the
    table's ``duration`` (or :func:`moorfsi.waves.plots.default_duration`).  Raises
    :class:`moorfsi.build.waves.WaveInputError` when the wave cannot be built.
    """
    wave = build_wave(section, depth, gravity, base_dir=base_dir)
    gauges = list(gauges_x if gauges_x is not None else (section.gauges_x or [0.0]))
    return plot_wave(wave, out_dir, gauges, section.duration, label=section.type)
