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

#: README "Validation": the short sloshing run (the quick validation's h = 2.5 mm and its
#: largest dt, 2.4 ms, 2 periods + 1 step; about 1 minute), recorded 2026-12-18 on main (one
#: thread), against the third-order wave with the air's frequency correction
SLOSHING_SHORT = dict(correlation_error=0.0004957, period_rel_error=0.001158, amplitude_loss_per_period=-0.006797)
SHORT_MESH, SHORT_STEP = 2.5e-3, 2.4e-3     # m, s


@pytest.fixture(scope="module")
def sloshing_short():
    case = sloshing_case(SHORT_MESH, SHORT_STEP)
    mode = sloshing_mode(case)
    t, p, volumes, eta, triangles = run_sloshing(SHORT_MESH, SHORT_STEP, 2 * mode.period + SHORT_STEP)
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
    """Two periods of V.2.1 on the 2.5 mm mesh: correlation error and period error against
    the third-order standing wave with the air's frequency correction as recorded (README),
    that reference closer than the single-fluid one (the air lengthens the period by 0.12 %)
    and than the linear one, the volume kept."""
    mode, case, t, p, volumes, eta, triangles = sloshing_short
    assert triangles == 3704
    window = t <= 2 * mode.period + 1e-9
    error = correlation_error(p[window], mode.pressure(*GAUGE, t[window]))
    single_phase = sloshing_mode(case, air=False)
    assert error < correlation_error(p[window], single_phase.pressure(*GAUGE, t[window]))
    linear = LinearSloshingMode(tank_length=mode.tank_length, depth=mode.depth, amplitude=mode.amplitude,
                                gravity=mode.gravity, rho_water=mode.rho_water)
    assert error < correlation_error(p[window], linear.pressure(*GAUGE, t[window]))
    period = mean_period(t[window], p[window], direction="up", band=SLOSHING_PERIOD_BAND, remove_mean=True)
    assert error == pytest.approx(SLOSHING_SHORT["correlation_error"], rel=0.02)
    assert (period - mode.period) / mode.period == pytest.approx(SLOSHING_SHORT["period_rel_error"], rel=0.02)
    assert abs(period - mode.period) < abs(period - single_phase.period)
    assert np.abs(volumes / volumes[0] - 1).max() < 1e-10


def test_sloshing_short_run_amplitude(sloshing_short):
    """The gauge pressure's first harmonic period by period against the third-order one
    (the validation's amplitude_loss_per_period): at this largest step of the ladder a
    small numerical gain, recorded as SLOSHING_SHORT (docs/sloshing.md); asserted within
    0.01 % per period of it (the README quotes two digits; one thread is bit-reproducible)."""
    mode, case, t, p, volumes, eta, triangles = sloshing_short
    loss, ratios = amplitude_loss_per_period(t, p, mode.pressure(*GAUGE, t), mode.period, 2)
    assert len(ratios) == 2
    assert loss == pytest.approx(SLOSHING_SHORT["amplitude_loss_per_period"], abs=1e-4)
