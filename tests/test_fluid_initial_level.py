"""``[fluid.initial] level``: still water that starts above z = 0 (the closed tank's level
while a released body is held down; docs/fsi.md, V.4.1)."""

from __future__ import annotations

from pathlib import Path

import pytest

from moorfsi.case import CaseError, load_case_text

SLOSHING = (Path(__file__).resolve().parents[1] / "cases" / "fluid_sloshing_short.toml").read_text()


def _still(level: str) -> str:
    text = SLOSHING.replace('kind = "sloshing_third_order"   # or "sloshing_linear", "still"',
                            f'kind = "still"\nlevel = {level}').replace("amplitude = 0.005", "")
    assert "level" in text
    return text


def test_the_water_starts_at_the_level_and_holds_its_volume():
    """A 0.1 m tank 5 cm deep started 1 mm high: the water volume is 0.1 x 0.051 m^2 (within
    the smoothed interface's quadrature, 1e-6 relative), the elevation gauges read 1 mm,
    and a few steps later the level has not moved (still water, no forcing)."""
    from moorfsi.build.fluid import build_solver
    from moorfsi.fluid.probes import ElevationGauge
    from moorfsi.fluid.run import stable_time_step

    fluid = load_case_text(_still("1e-3")).fluid
    solver = build_solver(fluid)
    assert solver.water_volume() == pytest.approx(0.1 * 0.051, rel=1e-6)
    gauge = ElevationGauge(solver.mesh, [0.02, 0.05, 0.08], -0.01, 0.01, samples=401)
    assert gauge(solver.phi) == pytest.approx([1e-3] * 3, abs=1e-5)
    for _ in solver.steps(lambda s: stable_time_step(s, 1e-3, 0.3), 0.005):
        pass
    assert gauge(solver.phi) == pytest.approx([1e-3] * 3, abs=1e-5)


def test_a_level_with_a_sloshing_start_is_refused_by_name():
    text = SLOSHING.replace("amplitude = 0.005", "amplitude = 0.005\nlevel = 0.001")
    with pytest.raises(CaseError) as info:
        load_case_text(text)
    assert "fluid.initial.level" in str(info.value) and "still" in str(info.value)
