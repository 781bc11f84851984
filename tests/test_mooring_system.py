"""Quasi-static mooring system: forces, stiffness, equilibrium."""

import numpy as np
import pytest

from moorfsi.case import load_case
from moorfsi.cli import default_case_path
from moorfsi.build import system_from_case
from moorfsi.rotations import rotation_matrix


@pytest.fixture(scope="module")
def oc4():
    return system_from_case(load_case(default_case_path()))


def test_symmetric_layout_has_no_sway_or_yaw_load(oc4):
    system, _ = oc4
    loads = system.loads(np.zeros(6))
    assert abs(loads.force[1]) < 1e-9
    assert abs(loads.moment[2]) < 1e-9
    assert loads.force[2] < 0  # the lines pull the body down
    tensions = [state.fairlead_tension for state in loads.lines]
    assert tensions[1] == pytest.approx(tensions[2], rel=1e-9)


def test_surge_stiffness_matches_finite_difference_of_line_forces(oc4):
    system, _ = oc4
    K = system.stiffness(np.zeros(6))
    h = 1e-3
    fx_plus = system.loads([h, 0, 0, 0, 0, 0]).force[0]
    fx_minus = system.loads([-h, 0, 0, 0, 0, 0]).force[0]
    assert K[0, 0] == pytest.approx(-(fx_plus - fx_minus) / (2 * h), rel=1e-4)
    assert K[0, 0] > 0 and K[1, 1] == pytest.approx(K[0, 0], rel=1e-6)  # 120 deg layout
    # the stiffness of a conservative system is symmetric in its translational block
    assert K[:3, :3] == pytest.approx(K[:3, :3].T, abs=1e-4 * K[0, 0])


def test_moment_is_r_cross_f(oc4):
    system, _ = oc4
    pose = np.array([0.1, -0.05, 0.01, 0.02, -0.03, 0.1])
    loads = system.loads(pose)
    expected = sum(np.cross(s.fairlead_position - pose[:3], s.fairlead_force) for s in loads.lines)
    assert loads.moment == pytest.approx(expected)
    R = rotation_matrix(*pose[3:])
    assert R @ R.T == pytest.approx(np.eye(3))
    # fairlead positions follow the rigid-body motion
    line = system.lines[0]
    assert loads.lines[0].fairlead_position == pytest.approx(pose[:3] + R @ line.fairlead)


def test_equilibrium_balances_all_forces(oc4):
    system, hydro = oc4
    external = np.array([2.0, 0.5, 0, 0, 0, 0.0])
    pose = system.equilibrium(hydro, external_force=external)
    total = system.generalised_force(pose) + hydro.generalised_force(pose) + external
    assert np.abs(total).max() < 1e-6
    assert pose[0] > 0 and pose[1] > 0  # pushed downstream


def test_equilibrium_under_surge_force_is_force_over_stiffness_when_small(oc4):
    system, hydro = oc4
    force = 0.05
    pose = system.equilibrium(hydro, external_force=[force, 0, 0, 0, 0, 0],
                              free_dofs=[0])
    K = system.stiffness(np.zeros(6))
    assert pose[0] == pytest.approx(force / K[0, 0], rel=2e-3)
