"""Particle localisation by a walk through the (deformed) mesh (moorfsi.fluid.locate)."""

import numpy as np
import ngsolve
import pytest
from ngsolve import CF, sin, x, y, z

from moorfsi.fluid.ale import MeshMotion, WallPose
from moorfsi.fluid.body_mesh import BodyWall, Rectangle, box_domain_with_bodies
from moorfsi.fluid.locate import PointLocator, face_neighbours
from moorfsi.fluid.mesh import Tank, tank_mesh


def test_face_neighbours_of_two_triangles():
    """Two triangles sharing the edge (1, 2): each is the other's neighbour across the
    face opposite its vertex not on that edge; every other face is boundary."""
    neighbours = face_neighbours(np.array([[0, 1, 2], [3, 2, 1]]))
    np.testing.assert_array_equal(neighbours, [[1, -1, -1], [0, -1, -1]])


@pytest.mark.parametrize("width", [None, 0.1])
def test_located_values_equal_ngsolve_point_search_on_a_fixed_mesh(width):
    """On an undeformed mesh the walk finds the element NGSolve's search finds (2D
    triangles and 3D tetrahedra), and a P2 field evaluated there agrees to roundoff."""
    h = 0.01 if width is None else 0.02
    mesh = tank_mesh(Tank(length=0.2, height=0.1, depth=0.05, h_far=h, h_surface=h, width=width))
    field = ngsolve.GridFunction(ngsolve.H1(mesh, order=2))
    field.Set(sin(30 * x) * (y if width is None else z) + x * x)
    rng = np.random.default_rng(0)
    columns = [rng.uniform(0, 0.2, 40)] + ([] if width is None else [rng.uniform(0, width, 40)])
    points = np.column_stack(columns + [rng.uniform(-0.05, 0.05, 40)])
    locator = PointLocator(mesh)
    location = locator.locate(points)
    assert location.found.all()
    reference = np.array([field(mesh(*p)) for p in points])
    np.testing.assert_allclose(locator.evaluate(field, location), reference, rtol=0, atol=1e-14)


@pytest.fixture
def moved_mesh():
    """A 4 m box with a 0.5 m body, the body moved 0.2 m right, 0.1 m up and pitched 0.3 rad
    by total ALE."""
    mesh = box_domain_with_bodies((-2.0, -2.0), (2.0, 2.0),
                                  [BodyWall(Rectangle((0.0, 0.0), 0.5, 0.5), h_wall=0.06)],
                                  h_far=0.5, grading=0.2)
    motion = MeshMotion(mesh, {"body": (0.0, 0.0)}, fixed="wall", mode="total")
    motion.move({"body": WallPose.planar(0.3, (0.2, 0.1))}, time_step=0.01)
    return mesh, motion


def test_walk_on_the_deformed_mesh_finds_the_physical_point(moved_mesh):
    """On the moved mesh the coordinates CF evaluated at a located point is the point
    itself (an identity check of the walk and the reference coordinates); NGSolve's own
    search, on the undeformed mesh, is off by the mesh displacement (up to 0.2 m here)."""
    mesh, motion = moved_mesh
    rng = np.random.default_rng(1)
    points = rng.uniform(-1.9, 1.9, (400, 2))
    points = points[np.max(np.abs(points - [0.2, 0.1]), axis=1) > 0.45]    # outside the moved body
    locator = PointLocator(mesh, motion.deformation)
    location = locator.locate(points)
    assert location.found.all()
    coordinates = CF((x, y))
    np.testing.assert_allclose(locator.evaluate(coordinates, location), points, rtol=0, atol=1e-12)
    naive = np.array([coordinates(mesh(*p)) for p in points])
    assert np.abs(naive - points).max() > 0.05
    # from the last location after a small further motion: short walks, same answer
    motion.move({"body": WallPose.planar(0.32, (0.21, 0.1))}, time_step=0.01)
    again = locator.locate(points, start=location.elements)
    assert again.found.all() and again.walk_steps.max() <= 3
    np.testing.assert_allclose(locator.evaluate(coordinates, again), points, rtol=0, atol=1e-12)


def test_points_behind_the_body_and_outside_the_mesh(moved_mesh):
    """A walk that starts on the far side of the body hits the body's wall; the point is
    then found among all elements.  A point inside the body or outside the box is not
    found (nan values)."""
    mesh, motion = moved_mesh
    locator = PointLocator(mesh, motion.deformation)
    start = locator.locate([[-1.0, 0.1]]).elements
    location = locator.locate([[1.0, 0.1], [0.2, 0.1], [3.0, 0.0]], start=np.repeat(start, 3))
    np.testing.assert_array_equal(location.found, [True, False, False])
    assert location.walk_steps[0] == -1
    values = locator.evaluate(CF((x, y)), location)
    np.testing.assert_allclose(values[0], [1.0, 0.1], atol=1e-12)
    assert np.isnan(values[1:]).all()
    with pytest.raises(ValueError, match="2 coordinates"):
        locator.locate([[0.0, 0.0, 0.0]])


def test_gauges_read_the_moved_mesh(moved_mesh):
    """PointProbe and ElevationGauge given the mesh deformation read the fields at their
    fixed physical points: the coordinates CF at a probe is the probe's point, and the
    elevation of the level set z - 0.3 (a P1 field on the moved mesh) is 0.3 m next to the
    body; without the deformation they read where the points were before the mesh moved."""
    from moorfsi.fluid.probes import ElevationGauge, PointProbe
    mesh, motion = moved_mesh
    phi = ngsolve.GridFunction(ngsolve.H1(mesh, order=1))
    phi.Set(y - 0.3)          # on the moved mesh: the vertex values of the moved vertices
    probe = PointProbe(mesh, [[0.6, 0.3]], deformation=motion.deformation)
    np.testing.assert_allclose(probe(CF((x, y))), [[0.6, 0.3]], atol=1e-12)
    gauge = ElevationGauge(mesh, [0.6, -1.0], -1.99, 1.99, samples=400, deformation=motion.deformation)
    np.testing.assert_allclose(gauge(phi), [0.3, 0.3], atol=1e-12)
    fixed = ElevationGauge(mesh, [0.6], -1.99, 1.99, samples=400)
    assert abs(fixed(phi)[0] - 0.3) > 1e-3


def test_locate_benchmark_writes_its_contract(tmp_path, monkeypatch):
    """benchmarks/locate.py on a small mesh (6^3 x 6 tetrahedra, 3 steps): the JSON keys
    issue 16 names, every one of moorfsi's answers contained (no timing is asserted)."""
    import json
    import runpy
    import sys
    from pathlib import Path

    path = tmp_path / "locate.json"
    monkeypatch.setattr(sys, "argv", ["locate.py", "--cells", "6", "--steps", "3", "--json", str(path)])
    runpy.run_path(str(Path(__file__).resolve().parents[1] / "benchmarks" / "locate.py"), run_name="__main__")
    result = json.loads(path.read_text())
    assert set(result["us_per_point"]) == {"moorfsi", "ngsolve", "kdtree"}
    assert result["ratio_ngsolve_over_moorfsi"] > 0
    assert result["all_contained"] is True
    assert result["tetrahedra"] == 6 ** 3 * 6 and result["points"] == 300


def test_a_locator_on_a_mesh_piece_without_elements_finds_nothing():
    # rank 0 of a distributed mesh holds no element: its locator answers "not here"
    from moorfsi.fluid.locate import PointLocator

    class EmptyPiece:
        dim = 2

        class ngmesh:
            @staticmethod
            def Coordinates():
                return np.zeros((0, 2))

            @staticmethod
            def Elements2D():
                class Table:
                    @staticmethod
                    def NumPy():
                        return {"nodes": np.zeros((0, 3), dtype=int)}
                return Table()

    locator = PointLocator(EmptyPiece())
    location = locator.locate(np.array([[0.1, 0.2], [0.3, 0.4]]))
    assert not location.found.any() and location.elements.tolist() == [-1, -1]
