"""The fluid numbers the README quotes, in CI (issue 14 item 6): short versions of the
still-water and sloshing validations (seconds each; the quick validations take minutes
and are `slow` tests in tests/test_fluid_validation.py, their numbers in docs/fluid.md and
docs/sloshing.md).

Each runs the validation's own tank through `moorfsi.validation.fluid` (case file, builder,
fixed steps, one NGSolve thread: bit-reproducible here) and compares with an independent
reference where one exists (rest for still water; the third-order Tadjbakhsh & Keller
standing wave, docs/sloshing.md, for sloshing), and with the recorded value of the number
itself, so that a change that moves it turns CI red.  Tolerances: 2 % of the recorded
value for the sloshing errors (a solver change that moves them less than that is not a
change of the README's two-digit numbers); the still-water numbers are roundoff and are
bounded by their order of magnitude.
"""

import numpy as np
import pytest

from moorfsi.analysis import correlation_error, mean_period
from moorfsi.fluid.sloshing import LinearSloshingMode
from moorfsi.validation.fluid import (GAUGE, SLOSHING_PERIOD_BAND, amplitude_loss_per_period,
                                      run_still_water, run_sloshing, sloshing_case, sloshing_mode,
                                      still_water_case)

#: README "Validation": the short sloshing run (h = 5 mm, dt = 2.4 ms, 2 periods + 1 step),
#: recorded 2026-12-17 on main (one thread)
SLOSHING_SHORT = dict(correlation_error=0.002233, period_rel_error=0.006599, amplitude_loss_per_period=-0.01379)


@pytest.fixture(scope="module")
def sloshing_short():
    case = sloshing_case(5e-3, 2.4e-3)
    mode = sloshing_mode(case)
    t, p, volumes, eta, triangles = run_sloshing(5e-3, 2.4e-3, 2 * mode.period + 2.4e-3)
    return mode, case, t, p, volumes, eta, triangles


def test_still_water_stays_still_in_ci():
    """The quick still-water tank for 0.2 s (100 steps): the balanced-force split keeps the
    velocity at roundoff (README: 1.1e-14 m/s and a volume change of 3.5e-16 here; 1.2e-13
    m/s over the quick validation's 5 s)."""
    case = still_water_case(quick=True, duration=0.2)
    rows, triangles, wall, stopped = run_still_water(case)
    assert stopped is None
    assert len(rows) == 100
    assert rows[:, 1].max() < 1e-12            # m/s; the validation's goal is 1e-3
    assert np.abs(rows[:, 2]).max() < 1e-13     # relative volume change


def test_sloshing_short_run_against_the_third_order_wave(sloshing_short):
    """Two periods of V.2.1 on the 5 mm mesh: correlation error and period error against
    the third-order standing wave as recorded (README), the third-order reference closer
    than the linear one, the volume kept."""
    mode, case, t, p, volumes, eta, triangles = sloshing_short
    assert triangles == 914
    window = t <= 2 * mode.period + 1e-9
    error = correlation_error(p[window], mode.pressure(*GAUGE, t[window]))
    linear = LinearSloshingMode(tank_length=mode.tank_length, depth=mode.depth, amplitude=mode.amplitude,
                                gravity=mode.gravity, rho_water=mode.rho_water)
    assert error < correlation_error(p[window], linear.pressure(*GAUGE, t[window]))
    period = mean_period(t[window], p[window], direction="up", band=SLOSHING_PERIOD_BAND, remove_mean=True)
    assert error == pytest.approx(SLOSHING_SHORT["correlation_error"], rel=0.02)
    assert (period - mode.period) / mode.period == pytest.approx(SLOSHING_SHORT["period_rel_error"], rel=0.02)
    assert np.abs(volumes / volumes[0] - 1).max() < 1e-10


def test_sloshing_short_run_amplitude(sloshing_short):
    """The gauge pressure's first harmonic period by period against the third-order one
    (the validation's amplitude_loss_per_period): on this coarse mesh a numerical gain,
    recorded as SLOSHING_SHORT (docs/sloshing.md, refinement study: 1.8 % per period over 3
    periods); asserted within 0.2 % per period of it."""
    mode, case, t, p, volumes, eta, triangles = sloshing_short
    loss, ratios = amplitude_loss_per_period(t, p, mode.pressure(*GAUGE, t), mode.period, 2)
    assert len(ratios) == 2
    assert loss == pytest.approx(SLOSHING_SHORT["amplitude_loss_per_period"], abs=0.002)
