"""Mooring lines outside a CFD tank see the case's waves (``[mooring] line_kinematics``).

A line of the OC4 mooring (cases/mooring_dynamics_oc4.toml, line 1 alone) with its fairlead
held still under the thesis's V.6 wave, as a linear (Airy) wave without a ramp: with
``line_kinematics = "waves"`` (the default) the nodes' fluid velocity is the wave's own and
the fairlead tension oscillates at the wave period; with ``"still"`` the line hangs in
water at rest and its tension does not move.
"""

from __future__ import annotations

import io
import math
from pathlib import Path

import numpy as np
import pytest

from moorfsi.analysis import first_harmonic
from moorfsi.case.loader import load_case_text
from moorfsi.io.series import read_series
from moorfsi.mooring.morison import still_water
from moorfsi.runs import run_case
from moorfsi.runs.mooring_dynamics import MooringDynamicsRun

ROOT = Path(__file__).resolve().parents[1]

WAVE_PERIOD = 1.71      # s
WAVE_HEIGHT = 0.20608   # m


def _case_text(line_kinematics: str | None, duration: float = 3.42) -> str:
    text = (ROOT / "cases" / "mooring_dynamics_oc4.toml").read_text()
    # line 1 alone, the platform held still
    start = text.index('[[mooring.lines]]\nname = "2"')
    end = text.index("[body]")
    text = text[:start] + text[end:]
    text = text.replace('motion = { dof = "surge", amplitude = 0.1, period = 1.71 }   # m, s; ramped over one period\n', "")
    text = text.replace("duration = 10.0 ", f"duration = {duration} ")
    if line_kinematics is not None:
        text = text.replace("[mooring]\n", f'[mooring]\nline_kinematics = "{line_kinematics}"\n')
    return text + (f'\n[waves]\ntype = "airy"\nheight = {WAVE_HEIGHT}\nperiod = {WAVE_PERIOD}\n')


def _load(text: str, path):
    path.write_text(text)
    return load_case_text(text, source=str(path))


def test_the_lines_take_the_wave_kinematics_by_default(tmp_path):
    case = _load(_case_text(None), tmp_path / "case.toml")
    assert case.mooring.line_kinematics == "waves"
    cable = MooringDynamicsRun(case, tmp_path).simulations["1"].cable
    assert cable.kinematics is not still_water
    points = np.array([[-1.0, 0.0, -0.3], [-3.0, 0.0, -1.0], [-1.0, 0.0, 0.5]])
    velocity, acceleration = cable.kinematics(points, 0.4)
    from moorfsi.build import build_wave

    wave = build_wave(case.waves, case.environment.depth, case.environment.gravity)
    expected = np.asarray(wave.velocity(points[:2, 0], points[:2, 1], points[:2, 2], 0.4)).reshape(-1, 3)
    np.testing.assert_allclose(velocity[:2], expected, rtol=1e-12, atol=1e-15)
    # linear theory's amplitude at z = -0.3 m: omega a e^{kz}, k from the dispersion relation
    assert np.all(np.abs(velocity[0]) < 2 * math.pi / WAVE_PERIOD * WAVE_HEIGHT / 2)
    assert np.linalg.norm(velocity[0]) > 0.0
    np.testing.assert_array_equal(velocity[2], 0.0)      # above the surface: dry
    np.testing.assert_array_equal(acceleration[2], 0.0)


def test_still_water_is_kept_on_request(tmp_path):
    case = _load(_case_text("still"), tmp_path / "case.toml")
    assert MooringDynamicsRun(case, tmp_path).simulations["1"].cable.kinematics is still_water


def test_a_bad_line_kinematics_names_the_key(tmp_path):
    with pytest.raises(Exception, match="line_kinematics"):
        _load(_case_text("cfd"), tmp_path / "case.toml")


@pytest.mark.parametrize("line_kinematics", ["waves", "still"])
def test_the_fairlead_tension_moves_with_the_wave_only_when_the_line_sees_it(tmp_path, line_kinematics):
    """Two wave periods of the held line; the first harmonic of the fairlead tension over
    the second.  Reference: the line in still water, whose tension stays at its static
    value (numerical drift only); the wave's drag and inertia on the upper line move it."""
    case_path = tmp_path / "case.toml"
    case = _load(_case_text(line_kinematics), case_path)
    from rich.console import Console

    assert run_case(case, case_path, tmp_path / "out", console=Console(file=io.StringIO())) == 0
    data = read_series(tmp_path / "out" / "fairlead_tension.csv")
    harmonic = first_harmonic(data[:, 0], data[:, 1], WAVE_PERIOD, WAVE_PERIOD, 1)
    if line_kinematics == "waves":
        # measured 2026-12-25: 0.0216 N on a mean of 8.32 N (still water: 3e-5 N)
        assert harmonic.amplitude > 0.01
    else:
        assert harmonic.amplitude < 1e-3
