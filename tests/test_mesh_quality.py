"""Element quality metrics (thesis IV.62-68) and Jacobi Laplacian smoothing (IV.69)."""

import math

import numpy as np
import pytest

from moorfsi.fluid import mesh_quality as mq

EQUILATERAL = mq.IDEAL_TRIANGLE
REGULAR_TET = np.vstack([[0.0, 0.0, 0.0], mq.ideal_jacobian(3).T])
RIGHT = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])


def _rotation_2d(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s], [s, c]])


def _rotation_3d(angles):
    a, b, c = angles
    rx = np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])
    rz = np.array([[math.cos(b), -math.sin(b), 0], [math.sin(b), math.cos(b), 0], [0, 0, 1]])
    ry = np.array([[math.cos(c), 0, math.sin(c)], [0, 1, 0], [-math.sin(c), 0, math.cos(c)]])
    return rz @ ry @ rx


def test_ideal_elements_give_ideal_values():
    for ideal in (EQUILATERAL, REGULAR_TET):
        dim = ideal.shape[1]
        rotation = _rotation_2d(0.7) if dim == 2 else _rotation_3d((0.3, 1.1, -0.4))
        # the ideal element, and a rotated, scaled (x 3.5) and shifted copy of it
        elements = np.stack([ideal, 3.5 * ideal @ rotation.T + 2.0])
        np.testing.assert_allclose(mq.distortion(elements), 1.0, rtol=1e-12)
        np.testing.assert_allclose(mq.bounded_distortion(elements), 0.0, atol=1e-12)
        np.testing.assert_allclose(mq.inverse_mean_ratio(elements), 1.0, rtol=1e-12)
        same = np.stack([ideal, ideal])
        np.testing.assert_allclose(mq.dilation(same, same), 1.0)
        np.testing.assert_allclose(mq.bounded_dilation(same, same), 0.0)
        np.testing.assert_allclose(mq.combined_quality(same, same, 0.5), 0.0, atol=1e-12)
        assert mq.count_inverted(elements) == 0


def test_stretched_right_triangle_hand_computed():
    # (0,0), (2,0), (0,1): edges 2, 1, sqrt5, area 1.  For a triangle IV.62 with the
    # equilateral normalisation is beta = sum(l^2) / (4 sqrt3 area) = 10 / (4 sqrt3).
    stretched = np.array([[[0.0, 0.0], [2.0, 0.0], [0.0, 1.0]]])
    reference = RIGHT[None]
    beta = 10.0 / (4.0 * math.sqrt(3.0))
    np.testing.assert_allclose(mq.distortion(stretched), beta, rtol=1e-12)
    np.testing.assert_allclose(mq.bounded_distortion(stretched), 1.0 - 1.0 / beta, rtol=1e-12)
    np.testing.assert_allclose(mq.element_volumes(stretched), 1.0)
    # det J = 2 against det J0 = 1: mu = (1/2 + 2) / 2, mu_p saturates at 2 - 1 = 1
    np.testing.assert_allclose(mq.dilation(stretched, reference), 1.25)
    np.testing.assert_allclose(mq.bounded_dilation(stretched, reference), 1.0)
    np.testing.assert_allclose(mq.combined_quality(stretched, reference, 0.5),
                               0.5 * (1.0 - 1.0 / beta) + 0.5)
    # A = J J0^-1 = diag(2, 1): ||A||_F^2 / (2 det A) = 5 / 4
    np.testing.assert_allclose(mq.inverse_mean_ratio(stretched, reference), 1.25)
    # the right isosceles triangle itself: edges 1, 1, sqrt2, area 1/2 -> beta = 2/sqrt3
    np.testing.assert_allclose(mq.distortion(reference), 2.0 / math.sqrt(3.0), rtol=1e-12)


def test_sheared_and_scaled_triangle_hand_computed():
    # shear (x, y) -> (x + 0.5 y, 1.5 y) of the right triangle: A = [[1, 0.5], [0, 1.5]]
    sheared = np.array([[[0.0, 0.0], [1.0, 0.0], [0.5, 1.5]]])
    reference = RIGHT[None]
    np.testing.assert_allclose(mq.inverse_mean_ratio(sheared, reference),
                               (1 + 0.25 + 2.25) / (2 * 1.5))
    np.testing.assert_allclose(mq.dilation(sheared, reference), 0.5 * (1 / 1.5 + 1.5))
    np.testing.assert_allclose(mq.bounded_dilation(sheared, reference), 0.5)
    # edges 1, sqrt(2.5), sqrt(0.25 + 2.25): sum l^2 = 6, area 0.75
    np.testing.assert_allclose(mq.distortion(sheared), 6.0 / (4.0 * math.sqrt(3.0) * 0.75))


def test_tetrahedron_scaled_and_stretched():
    reference = REGULAR_TET[None]
    scaled = 3.0 * reference
    # scale invariance of the 3D inverse mean ratio (exponent 2/3 on |det A|)
    np.testing.assert_allclose(mq.inverse_mean_ratio(scaled, reference), 1.0)
    np.testing.assert_allclose(mq.dilation(scaled, reference), 0.5 * (1 / 27 + 27))
    np.testing.assert_allclose(mq.bounded_dilation(scaled, reference), 1.0)
    stretched = reference * np.array([2.0, 1.0, 1.0])  # A = diag(2, 1, 1)
    np.testing.assert_allclose(mq.inverse_mean_ratio(stretched, reference), 6.0 / (3.0 * 2.0 ** (2 / 3)))
    np.testing.assert_allclose(mq.distortion(stretched), (6.0 / 3.0) ** 1.5 / 2.0)
    np.testing.assert_allclose(mq.element_volumes(reference), 1.0 / (6.0 * math.sqrt(2.0)))


def test_rigid_rotation_has_unit_inverse_mean_ratio():
    rng = np.random.default_rng(1)
    triangles = rng.random((50, 3, 2))
    rotated = triangles @ _rotation_2d(2.1).T + np.array([0.3, -4.0])
    np.testing.assert_allclose(mq.inverse_mean_ratio(rotated, triangles), 1.0, rtol=1e-9)
    np.testing.assert_allclose(mq.dilation(rotated, triangles), 1.0, rtol=1e-9)
    np.testing.assert_allclose(mq.distortion(rotated), mq.distortion(triangles), rtol=1e-9)
    tets = rng.random((50, 4, 3))
    rotated = tets @ _rotation_3d((0.4, -1.3, 2.0)).T
    np.testing.assert_allclose(mq.inverse_mean_ratio(rotated, tets), 1.0, rtol=1e-8)


def test_inverted_element_detected():
    flipped = EQUILATERAL[[0, 2, 1]][None]  # clockwise: det J < 0
    good = EQUILATERAL[None]
    assert mq.count_inverted(np.concatenate([good, flipped])) == 1
    assert mq.count_inverted(flipped, reference=good) == 1
    assert mq.count_inverted(flipped, reference=flipped) == 0  # same orientation as reference
    assert mq.distortion(flipped)[0] < 0
    assert mq.bounded_distortion(flipped)[0] > 1
    assert mq.bounded_dilation(flipped, good)[0] == 1.0
    degenerate = np.array([[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]])
    assert mq.count_inverted(degenerate) == 1
    # vertex (1, 0) of the ideal triangle pushed across the opposite edge
    metrics = mq.triangle_vertex_metrics(np.array([1.0, -0.2]), np.array([0.0, 1.5]))
    assert list(metrics["inverted"]) == [False, True]


def test_ngsolve_mesh_vertices_and_deformation():
    import ngsolve
    from ngsolve.meshes import MakeStructured2DMesh

    mesh = MakeStructured2DMesh(quads=False, nx=4, ny=3)
    vertices = mq.element_vertices(mesh)
    assert vertices.shape == (24, 3, 2)
    np.testing.assert_allclose(mq.element_volumes(vertices).sum(), 1.0)
    assert mq.count_inverted(vertices) == 0
    points, _ = mq.mesh_points_and_elements(mesh)
    displacement = np.column_stack([points[:, 0], 0.5 * points[:, 0] * points[:, 1]])
    expected = points + displacement
    deformation = ngsolve.GridFunction(ngsolve.VectorH1(mesh, order=1))
    for component, values in zip(deformation.components, displacement.T):
        component.vec.FV().NumPy()[:] = values  # vertex values (order-1 dofs = vertices)
    moved = mq.element_vertices(mesh, deformation)
    np.testing.assert_allclose(mq.mesh_vertices(mesh, deformation)[0], expected, atol=1e-12)
    _, elements = mq.mesh_points_and_elements(mesh)
    np.testing.assert_allclose(moved, expected[elements], atol=1e-12)
    # the boundary stays straight except the top, y = 1 -> 1 + x/2: area 2 * 1.25
    np.testing.assert_allclose(mq.element_volumes(moved).sum(), 2.5, rtol=1e-12)
    interleaved = ngsolve.GridFunction(ngsolve.H1(mesh, order=1, dim=2))
    interleaved.vec.FV().NumPy()[:] = displacement.ravel()
    np.testing.assert_allclose(mq.vertex_displacements(interleaved), expected - points, atol=1e-12)


def test_smoothing_restores_a_perturbed_structured_grid():
    from ngsolve.meshes import MakeStructured2DMesh

    n = 8
    points, elements = mq.mesh_points_and_elements(MakeStructured2DMesh(quads=False, nx=n, ny=n))
    boundary = mq.boundary_vertices(elements)
    assert boundary.sum() == 4 * n
    rng = np.random.default_rng(3)
    perturbed = points.copy()
    perturbed[~boundary] += rng.uniform(-0.3, 0.3, (int((~boundary).sum()), 2)) / n
    one_sweep = mq.laplacian_smoothing(perturbed, elements)
    np.testing.assert_array_equal(one_sweep[boundary], points[boundary])
    error = lambda p: np.abs(p - points).max()  # noqa: E731
    assert error(one_sweep) < error(perturbed)
    restored = mq.laplacian_smoothing(perturbed, elements, iterations=400)
    assert error(restored) < 1e-8
    # the structured grid is a fixed point of the Jacobi sweep
    np.testing.assert_allclose(mq.laplacian_smoothing(points, elements), points, atol=1e-15)
    # a vertex held fixed by the mask stays put
    fixed = boundary.copy()
    fixed[np.flatnonzero(~boundary)[0]] = True
    held = mq.laplacian_smoothing(perturbed, elements, fixed=fixed, iterations=5)
    np.testing.assert_array_equal(held[fixed], perturbed[fixed])


def test_triangle_vertex_metrics_and_figure(tmp_path):
    metrics = mq.triangle_vertex_metrics(1.0, 0.0)
    for key in ("beta_p", "mu_p", "q_alpha", "imr"):
        assert abs(float(metrics[key])) < 1e-12, key
    # moving the vertex to (2, 0) doubles the area: mu_p = 1 (saturated)
    assert float(mq.triangle_vertex_metrics(2.0, 0.0)["mu_p"]) == pytest.approx(1.0)
    path = mq.plot_triangle_vertex_metrics(tmp_path / "a5.png", n=41)
    assert path.stat().st_size > 10_000
