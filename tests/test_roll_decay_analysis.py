"""The roll-decay analysis (moorfsi.validation.roll_decay) on decays whose answers are
known in closed form, and the case it runs."""

import math

import numpy as np
import pytest

from moorfsi.validation.roll_decay import (decay_measures, hinge_damping, linear_extinction_slope,
                                           roll_stiffness)


def released_at_rest(t, amplitude, omega, eta):
    """Linear decay x'' + 2 eta omega x' + omega^2 x = 0 from x = amplitude, x' = 0."""
    damped = omega * math.sqrt(1 - eta ** 2)
    return amplitude * np.exp(-eta * omega * t) * (np.cos(damped * t) + eta / math.sqrt(1 - eta ** 2)
                                                  * np.sin(damped * t))


@pytest.mark.parametrize("eta", [0.02, 0.106, 0.2])
def test_periods_and_extinction_of_a_linear_decay(eta):
    """Extrema at k pi / omega_d, ratio q per swing: the periods are 2 pi / omega_d and the
    extinction slope is 2 (1 - q) / (1 + q) (1e-4 relative, the 1 ms sampling)."""
    t = np.arange(0.0, 4.2, 1e-3)
    omega = 6.78
    measures = decay_measures(t, released_at_rest(t, math.radians(15), omega, eta))
    assert len(measures["periods"]) == 4
    assert measures["periods"] == pytest.approx(2 * math.pi / (omega * math.sqrt(1 - eta ** 2)), rel=1e-4)
    assert measures["extinction_slope"] == pytest.approx(linear_extinction_slope(eta), rel=1e-4)


def test_experiment_fit_slope_and_the_hinge_damper():
    """CASES.md's derived check: eta = 0.106 gives the slope 0.332; the box's roll
    stiffness about the waterline hinge, rho g (B^3/12 - B d^2/2), and C_d = 0.275 N m s/rad
    over the 0.9 m span."""
    assert linear_extinction_slope(0.106) == pytest.approx(0.332, abs=5e-4)
    assert roll_stiffness() == pytest.approx(998.2 * 9.81 * (0.3 ** 3 / 12 - 0.3 * 0.05 ** 2 / 2), rel=1e-12)
    assert hinge_damping(0.275) == pytest.approx(0.275 / 0.9, rel=1e-12)


def test_the_roll_decay_validation_case_is_the_example_case():
    """`moorfsi validate roll-decay` runs the same coupled model as cases/fluid_roll_decay.toml."""
    from pathlib import Path

    from moorfsi.case.loader import load_case
    from moorfsi.validation.registry import ValidationContext

    validation = load_case(ValidationContext.case_path("fluid_roll_decay.toml")).model_dump()
    example = load_case(Path(__file__).parents[1] / "cases" / "fluid_roll_decay.toml").model_dump()
    validation.pop("source", None), example.pop("source", None)
    assert validation == example
    # the analysis puts the release (t = 0, at rest) before the first row of motions.csv
    from moorfsi.validation.roll_decay import RELEASE_DEG

    assert example["fluid"]["bodies"][0]["initial_pitch_deg"] == RELEASE_DEG


@pytest.mark.slow
def test_roll_decay_validation_quick(tmp_path):
    """The quick V.4.2 runs (coarse mesh, the whole 4.2 s, both scenarios side by side,
    about 35 core-minutes): four peak-to-peak periods each, the mean within 3 % of the
    experiment's 0.93 s, the C_d = 0.275 extinction slope within 15 % of the experiment's
    fit (0.332)."""
    from moorfsi.validation.registry import run_validation

    metrics = run_validation("roll-decay", tmp_path, quick=True)["metrics"]
    assert len(metrics["periods_cd0"]["value"]) == 4 and len(metrics["periods_cd0275"]["value"]) == 4
    assert metrics["mean_period_s"]["value"] == pytest.approx(0.93, rel=0.03)
    assert metrics["extinction_slope"]["value"] == pytest.approx(0.332, rel=0.15)


def test_the_scenarios_change_only_the_damper_and_the_quick_mesh():
    """_scenario_text: C_d = 0.275 sets pitch_damping = 0.275 / 0.9 N m s/rad per metre; the
    quick version coarsens the mesh and keeps the record and the physics."""
    from pathlib import Path

    from moorfsi.case.loader import load_case_text
    from moorfsi.validation.roll_decay import _scenario_text

    text = (Path(__file__).parents[1] / "cases" / "fluid_roll_decay.toml").read_text()
    base = load_case_text(text, source="case").fluid
    full = load_case_text(_scenario_text(text, 0.275, quick=False), source="full").fluid
    quick = load_case_text(_scenario_text(text, 0.0, quick=True), source="quick").fluid
    assert full.bodies[0].pitch_damping == pytest.approx(0.275 / 0.9, rel=1e-5)
    assert full.tank == base.tank and full.duration == base.duration
    assert quick.bodies[0].pitch_damping == 0.0 and quick.duration == base.duration
    assert (quick.tank.h_surface, quick.bodies[0].h_wall) == (0.02, 0.01)
    assert quick.rotational_viscosity == base.rotational_viscosity
