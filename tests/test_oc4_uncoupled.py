"""OC4-DeepCwind 1:50 uncoupled mooring check (thesis V.6.2, moorfsi.validation.oc4_uncoupled):
the prescribed fairlead motion, and the quick validation against MoorDyn and the thesis's
findings."""

from __future__ import annotations

import math

import numpy as np
import pytest

from moorfsi.validation.oc4_uncoupled import (CENTRE_OF_GRAVITY_Z, FAIRLEADS, MEAN_SURGE_OFFSET,
                                             MOTION_AMPLITUDES, UncoupledSetup, fairlead_motion)


def test_fairlead_motion_velocity_and_acceleration_are_its_derivatives():
    """The analytic velocity and acceleration of each fairlead (surge, heave, pitch about
    the centre of gravity, ramped) against central differences of its position, during
    the ramp and after it."""
    setup = UncoupledSetup()
    for index in range(3):
        motion = fairlead_motion(index, setup)
        for t in (0.9, 2.5, 7.3):
            h = 1e-4
            velocity = (motion.position(t + h) - motion.position(t - h)) / (2 * h)
            acceleration = (motion.position(t + h) - 2 * motion.position(t) + motion.position(t - h)) / h ** 2
            np.testing.assert_allclose(motion.velocity(t), velocity, atol=1e-7)
            np.testing.assert_allclose(motion.acceleration(t), acceleration, atol=1e-4)


def test_fairlead_starts_at_the_mean_offset_and_pitch_turns_about_the_centre_of_gravity():
    """At t = 0 the fairlead is the platform's, moved by the mean surge only; after the
    ramp its distance from the moving centre of gravity is that of the rigid platform."""
    setup = UncoupledSetup()
    motion = fairlead_motion(0, setup)
    np.testing.assert_allclose(motion.position(0.0), FAIRLEADS[0] + [MEAN_SURGE_OFFSET, 0, 0], atol=1e-15)
    arm = np.linalg.norm(FAIRLEADS[0] - [0, 0, CENTRE_OF_GRAVITY_Z])
    from moorfsi.validation.oc4_uncoupled import platform_motion
    for t in (5.0, 6.1):
        m = platform_motion(t, setup)
        centre = np.array([m["surge"][0], 0.0, CENTRE_OF_GRAVITY_Z + m["heave"][0]])
        assert math.isclose(np.linalg.norm(motion.position(t) - centre), arm, rel_tol=1e-12)
    assert max(MOTION_AMPLITUDES.values()) < 0.1


@pytest.fixture(scope="module")
def quick_uncoupled(tmp_path_factory):
    import moordyn  # noqa: F401  (the peer: a test dependency, installed by the test extra)
    from moorfsi.validation.registry import run_validation
    out = tmp_path_factory.mktemp("oc4_uncoupled")
    result = run_validation("oc4-uncoupled", out, quick=True)
    assert (out / "oc4-uncoupled" / "oc4_uncoupled_tensions.csv").is_file()
    return result["metrics"]


@pytest.mark.slow      # CI checks the same run's numbers through the README row (test_readme_numbers)
def test_quick_dynamic_tension_agrees_with_moordyn(quick_uncoupled):
    """Both codes from one MoorDyn file under the same fairlead motion: the first-harmonic
    fairlead tensions within 2 % (measured 0.7 %, docs/oc4.md)."""
    for line in (1, 2, 3):
        assert quick_uncoupled[f"dynamic_vs_moordyn_line{line}"]["value"] < 0.02


@pytest.mark.slow
def test_quick_quasi_statics_miss_more_than_half_the_response_and_lag(quick_uncoupled):
    """The thesis's finding (V.6.2): the quasi-statics underestimate the tension response
    (its two models' ratio 0.25-0.35) and lag it (about 60 deg).  Ours: the ratio below
    0.5 on every line and the lag between 45 and 90 deg (a quasi-static tension follows
    the displacement, the drag-loaded dynamic one leads it by up to a quarter period)."""
    for line in (1, 2, 3):
        assert 0.0 < quick_uncoupled[f"quasi_static_over_dynamic_line{line}"]["value"] < 0.5
        assert 45.0 < quick_uncoupled[f"quasi_static_phase_lag_deg_line{line}"]["value"] < 90.0
