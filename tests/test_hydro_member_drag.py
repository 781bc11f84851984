"""Morison drag on a body's members (moorfsi.hydro.drag.MemberDrag): the strip formula at
one instant, and the mean drag of a surface-piercing column wetted up to the wave's
elevation (the viscous drift force) against its exact integral."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from moorfsi.hydro.drag import MemberDrag
from moorfsi.waves.linear import Airy

RHO = 1000.0


def fixed_body(position=(0.0, 0.0, 0.0)):
    return SimpleNamespace(position=np.array(position, float), velocity=np.zeros(3),
                           angular_velocity=np.zeros(3), rotation=lambda: np.eye(3))


def test_a_submerged_strip_gets_half_rho_cd_d_u_abs_u():
    wave = Airy(height=0.2, period=2.0, depth=math.inf)
    member = MemberDrag([((0.0, -0.05, -0.5), (0.0, 0.05, -0.5), 0.1, 0.8)], (0, 0, 0), np.eye(3),
                        RHO, wave=wave, strip_length=0.1)        # one strip, normal to y
    t = 0.3
    u = wave.velocity(np.array([0.0]), np.array([0.0]), np.array([-0.5]), np.array([t]))[0]
    normal = np.array([u[0], 0.0, u[2]])
    expected = 0.5 * RHO * 0.8 * 0.1 * 0.1 * np.linalg.norm(normal) * normal
    force = member(fixed_body(), t)
    assert force[:3] == pytest.approx(expected, rel=1e-12)
    # the moment about the CoG at the origin: r x F with r = (0, 0, -0.5)
    assert force[3:] == pytest.approx(np.cross([0, 0, -0.5], expected), rel=1e-12, abs=1e-15)
    # a strip above the still water is dry by default
    dry = MemberDrag([((0.0, -0.05, 0.05), (0.0, 0.05, 0.05), 0.1, 0.8)], (0, 0, 0), np.eye(3),
                     RHO, wave=wave, strip_length=0.1)
    assert np.all(dry(fixed_body(), t) == 0.0)


def test_wave_surface_wetting_gives_the_viscous_drift_of_a_column():
    """A fixed vertical column (D = 0.1 m, cd = 1) through the surface of a deep-water Airy
    wave, a = 0.1 m, T = 1.5 s: the period-mean of the drag from the strips below the
    wave's elevation against the exact mean of int_{-inf}^{eta} 1/2 rho cd D u |u| dz for
    u = omega a e^{kz} cos(omega t), 1/2 rho cd D omega^2 a^2 / (2k) <cos|cos| e^{2ka cos}>;
    still-water wetting has no mean."""
    a, period, diameter, cd = 0.1, 1.5, 0.1, 1.0
    wave = Airy(height=2 * a, period=period, depth=math.inf)
    omega, k = 2 * math.pi / period, float(wave.k)
    column = [((0.0, 0.0, -3.0), (0.0, 0.0, 0.3), diameter, cd)]
    times = np.arange(400) * period / 400
    means = {}
    for wetting in ("still-water", "wave-surface"):
        drag = MemberDrag(column, (0, 0, 0), np.eye(3), RHO, wave=wave, strip_length=0.002,
                          wetting=wetting)
        means[wetting] = np.mean([drag(fixed_body(), t)[0] for t in times])
    phase = np.linspace(0, 2 * math.pi, 20001)[:-1]
    c = np.cos(phase)
    exact = 0.5 * RHO * cd * diameter * omega ** 2 * a ** 2 / (2 * k) * np.mean(c * np.abs(c) * np.exp(2 * k * a * c))
    leading = 2 / (3 * math.pi) * RHO * cd * diameter * omega ** 2 * a ** 3
    assert exact == pytest.approx(leading, rel=0.25)        # the small-amplitude estimate
    assert means["wave-surface"] == pytest.approx(exact, rel=0.01)
    assert abs(means["still-water"]) < 0.01 * exact
