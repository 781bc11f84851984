"""ALE mesh motion by elastostatics (moorfsi.fluid.ale): exact wall motion, fixed and
sliding walls, total ALE's reversibility against updated ALE's path dependence, mesh
velocity, checkpoints."""

import numpy as np
import ngsolve
import pytest
from doubles import boundary_vertices

from moorfsi.fluid.ale import MeshMotion, WallPose
from moorfsi.fluid.body_mesh import BodyWall, Rectangle, box_domain_with_bodies
from moorfsi.fluid.mesh_quality import mesh_points_and_elements


@pytest.fixture
def mesh():
    return box_domain_with_bodies((-2.0, -2.0), (2.0, 2.0),
                                  [BodyWall(Rectangle((0.0, 0.0), 0.5, 0.5), h_wall=0.06)],
                                  h_far=0.5, grading=0.2)




def _cycle(k, steps=40):
    phase = 2 * np.pi * k / steps
    return WallPose.planar(0.3 * np.sin(phase), (0.25 * np.sin(phase + 1.0) - 0.25 * np.sin(1.0),
                                                  0.2 * np.sin(2 * phase)))


@pytest.mark.parametrize("mode", ["total", "updated"])
def test_wall_vertices_follow_the_rigid_motion_exactly(mesh, mode):
    motion = MeshMotion(mesh, {"body": (0.0, 0.0)}, fixed="wall", mode=mode)
    initial, _ = mesh_points_and_elements(mesh)
    for k in range(1, 4):
        pose = _cycle(k)
        motion.move({"body": pose}, time_step=0.01)
    body, wall = boundary_vertices(mesh, "body"), boundary_vertices(mesh, "wall")
    present = motion.vertex_coordinates()
    expected = initial[body] @ pose.rotation.T + pose.reference_point
    assert np.allclose(present[body], expected, atol=1e-12)
    assert np.allclose(present[wall], initial[wall], atol=1e-14)
    assert motion.quality()["inverted_elements"] == 0


def test_total_ale_is_reversible_and_updated_ale_is_not(mesh):
    """Two cycles of surge + heave + pitch that end at the initial pose: total ALE gives back
    the initial mesh to roundoff; updated ALE keeps a displacement of the interior (the
    path dependence the thesis names as the cause of tangling in long runs)."""
    drift = {}
    for mode in ("total", "updated"):
        mesh.UnsetDeformation()
        motion = MeshMotion(mesh, {"body": (0.0, 0.0)}, fixed="wall", mode=mode)
        for k in range(1, 81):
            motion.move({"body": _cycle(k)}, time_step=0.01)
        drift[mode] = np.abs(motion.deformation.vec.FV().NumPy()).max()
    assert drift["total"] < 1e-12
    assert drift["updated"] > 1e-2      # measured 0.094 m on this mesh (2.5e-16 m for total)


def test_sliding_walls_keep_vertices_on_their_lines(mesh):
    motion = MeshMotion(mesh, {"body": (0.0, 0.0)}, sliding={0: "wall", 1: "wall"}, mode="total")
    motion.move({"body": WallPose.planar(0.0, (0.6, 0.0))})
    # a wall sliding in both axes cannot move at all: the check that per-axis clamps apply
    initial, _ = mesh_points_and_elements(mesh)
    wall = boundary_vertices(mesh, "wall")
    assert np.allclose(motion.vertex_coordinates()[wall], initial[wall])
    mesh.UnsetDeformation()
    left_right_only = box_domain_with_bodies((-2.0, -2.0), (2.0, 2.0),
                                             [BodyWall(Rectangle((0.0, 0.0), 0.5, 0.5), h_wall=0.06)],
                                             h_far=0.5, grading=0.2)
    motion = MeshMotion(left_right_only, {"body": (0.0, 0.0)}, sliding={1: "wall"}, mode="total")
    motion.move({"body": WallPose.planar(0.0, (0.6, 0.0))})
    present = motion.vertex_coordinates()
    initial, _ = mesh_points_and_elements(left_right_only)
    wall = boundary_vertices(left_right_only, "wall")
    on_top_or_bottom = np.abs(np.abs(initial[wall, 1]) - 2.0) < 1e-9
    # z held, x free: top and bottom vertices slide along x, towards the body's motion
    assert np.allclose(present[wall, 1], initial[wall, 1])
    assert np.max(present[wall[on_top_or_bottom], 0] - initial[wall[on_top_or_bottom], 0]) > 1e-3


@pytest.fixture
def one_thread():
    """NGSolve's threaded assembly sums in a varying order (1e-17 m differences); a resumed
    run is bit for bit only at a fixed thread count, as runs are (fluid.threads)."""
    previous = ngsolve.GetNumThreads()
    ngsolve.SetNumThreads(1)
    yield
    ngsolve.SetNumThreads(previous)


def test_mesh_velocity_and_checkpoint(mesh, one_thread):
    motion = MeshMotion(mesh, {"body": (0.0, 0.0)}, fixed="wall", mode="updated")
    motion.move({"body": WallPose.planar(0.0, (0.01, 0.0))}, time_step=0.1)
    state = motion.snapshot()
    velocity = motion.move({"body": WallPose.planar(0.0, (0.02, 0.0))}, time_step=0.1)
    body = boundary_vertices(mesh, "body")
    assert np.allclose(velocity.components[0].vec.FV().NumPy()[body], 0.1)
    after = motion.deformation.vec.FV().NumPy().copy()
    motion.restore(state)
    motion.move({"body": WallPose.planar(0.0, (0.02, 0.0))}, time_step=0.1)
    assert np.array_equal(motion.deformation.vec.FV().NumPy(), after)


def test_bad_names_are_reported(mesh):
    with pytest.raises(ValueError, match="'hull' is not a boundary"):
        MeshMotion(mesh, {"hull": (0.0, 0.0)})
    with pytest.raises(ValueError, match="mode must be one of"):
        MeshMotion(mesh, {"body": (0.0, 0.0)}, mode="lagrangian")
    motion = MeshMotion(mesh, {"body": (0.0, 0.0)}, fixed="wall")
    with pytest.raises(ValueError, match="no moving wall named"):
        motion.move({"hull": WallPose.planar(0.0, (0.0, 0.0))})
