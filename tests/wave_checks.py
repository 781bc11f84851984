"""Checks shared by the wave tests."""

import numpy as np


def assert_derivatives_match_finite_differences(wave, x, y, z, t, atol):
    """Local acceleration and velocity gradient of ``wave`` against central differences
    (time step 1e-5 s, space step 1e-4 m), to the absolute tolerance ``atol``."""
    dt = 1e-5
    fd_t = (wave.velocity(x, y, z, t + dt) - wave.velocity(x, y, z, t - dt)) / (2 * dt)
    assert np.allclose(wave.acceleration(x, y, z, t, kind="local"), fd_t, atol=atol)
    h = 1e-4
    gradient = wave.velocity_gradient(x, y, z, t)
    for axis, (ex, ey, ez) in enumerate([(h, 0, 0), (0, h, 0), (0, 0, h)]):
        fd = (wave.velocity(x + ex, y + ey, z + ez, t)
              - wave.velocity(x - ex, y - ey, z - ez, t)) / (2 * h)
        assert np.allclose(gradient[..., axis], fd, atol=atol)
    return gradient
