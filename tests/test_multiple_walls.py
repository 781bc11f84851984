"""Several moving walls at once: each keeps its own motion in the mesh motion and its own
velocity in the fluid (a GridFunction.Set on one boundary zeroes every other dof, so a
Set per wall used to keep only the last wall's data), and the coupled loop hands the
stabilisation the whole 6N x 6N added mass."""

import numpy as np
import ngsolve
import pytest
from doubles import boundary_vertices

from moorfsi.fluid.ale import MeshMotion, WallPose
from moorfsi.fluid.body_mesh import BodyWall, Circle, box_domain_with_bodies, tank_mesh_with_bodies
from moorfsi.fluid.mesh_quality import mesh_points_and_elements

CENTRES = {"left_body": (-0.6, 0.0), "right_body": (0.6, 0.0)}




@pytest.fixture
def mesh():
    return box_domain_with_bodies((-2.0, -2.0), (2.0, 2.0),
                                  [BodyWall(Circle(c, 0.3), name=n, h_wall=0.08) for n, c in CENTRES.items()],
                                  h_far=0.5, grading=0.2)


@pytest.mark.parametrize("mode", ["total", "updated"])
def test_each_wall_follows_its_own_pose(mesh, mode):
    motion = MeshMotion(mesh, CENTRES, fixed="wall", mode=mode)
    initial, _ = mesh_points_and_elements(mesh)
    shifts = {"left_body": np.array([0.05, -0.02]), "right_body": np.array([-0.01, 0.04])}
    for fraction in (0.5, 1.0):
        motion.move({n: WallPose.planar(0.0, tuple(np.array(CENTRES[n]) + fraction * shifts[n])) for n in CENTRES},
                    time_step=0.01)
    present = motion.vertex_coordinates()
    for name, shift in shifts.items():
        vertices = boundary_vertices(mesh, name)
        assert np.allclose(present[vertices] - initial[vertices], shift, atol=1e-12), name
    # a wall left out of a total-ALE move stays where it was
    if mode == "total":
        motion.move({"left_body": WallPose.planar(0.0, CENTRES["left_body"])})
        present = motion.vertex_coordinates()
        right = boundary_vertices(mesh, "right_body")
        assert np.allclose(present[right] - initial[right], shifts["right_body"], atol=1e-12)


def test_each_wall_gets_its_own_velocity_in_the_fluid():
    from moorfsi.fluid.mesh import Tank
    from moorfsi.fluid.twophase import TwoPhaseSolver

    tank = Tank(length=4.0, height=3.0, depth=2.5, h_far=0.3, h_surface=0.2)
    centres = {"left_body": (1.3, -1.2), "right_body": (2.7, -1.2)}
    mesh = tank_mesh_with_bodies(tank, [BodyWall(Circle(c, 0.3), name=n, h_wall=0.1) for n, c in centres.items()])
    solver = TwoPhaseSolver(mesh, h_surface=0.2, moving_walls=list(centres))
    solver.set_initial(ngsolve.y)
    velocities = {"left_body": (0.0, 0.01), "right_body": (0.02, -0.005)}
    for name, value in velocities.items():
        solver.wall_velocities[name] = ngsolve.CF(value)
    solver.step(1e-3)
    for name, value in velocities.items():
        difference = solver.velocity - ngsolve.CF(value)
        mismatch = ngsolve.Integrate(difference * difference, mesh, ngsolve.BND,
                                     definedon=mesh.Boundaries(name))
        assert np.sqrt(mismatch) < 1e-10, name
