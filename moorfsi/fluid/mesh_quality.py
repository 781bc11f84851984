"""Element quality metrics and Laplacian smoothing of simplex meshes (thesis IV.62-69).

Pure numpy on vertex coordinates per element: ``vertices`` has shape
``(n_elements, 3, 2)`` (triangles) or ``(n_elements, 4, 3)`` (tetrahedra), in any
length unit (m in moorfsi); ``reference`` has the same shape (the element at the
reference time, e.g. the undeformed mesh).  Every metric is dimensionless.

- ``jacobians``: J_E = [x_1 - x_0, x_2 - x_0(, x_3 - x_0)] (edge vectors as columns), the
  map from the unit reference simplex; ``det J_E`` = 2 * area (2D) or 6 * volume (3D).
- ``distortion`` beta_E (IV.62) and ``bounded_distortion`` beta_pE = 1 - 1/beta_E (IV.64).
  The Jacobian in IV.62 is taken relative to the **ideal element**, the equilateral
  triangle / regular tetrahedron: A = J_E W^-1 with W the Jacobian of the ideal element
  with unit edges (``ideal_jacobian``).  Then beta_E = ((1/n_d) tr(A^T A))^(n_d/2) / det A
  is 1 for an equilateral element of any size and orientation, > 1 otherwise (it is the
  reciprocal of the mean ratio), and < 0 for an inverted element.
- ``dilation`` mu_E (IV.63), ``bounded_dilation`` mu_pE (IV.65, the min reading:
  min(max(det J, det J0) / min(det J, det J0), 2) - 1, saturating at 1 for a dilation
  factor of 2), ``combined_quality`` q_alpha = (1 - alpha) beta_pE + alpha mu_pE (IV.66).
- ``inverse_mean_ratio`` q_IMR (IV.68) of A = J_E J0^-1: ||A||_F^2 / (n_d |det A|^(2/n_d)).
  In 2D this is the thesis's ||A||_F^2 / (2 |det A|) exactly; in 3D the exponent 2/3 makes
  it the scale-invariant inverse mean ratio of Knupp (the thesis's ref [93]); the literal
  "/ (n_d |det A|)" would give 1/s for a tetrahedron scaled by s.  1 for A a similarity.
- ``count_inverted``: elements with det J <= 0 (relative to the reference orientation).
- ``mesh_vertices`` / ``element_vertices``: the arrays above from an NGSolve mesh, moved by
  an optional order-1 vector H1 deformation GridFunction.
- ``laplacian_smoothing``: Jacobi (simultaneous) smoothing IV.69 of the interior vertices.
- ``triangle_vertex_metrics`` / ``plot_triangle_vertex_metrics``: the metrics of one
  triangle while its vertex (1, 0) moves about its ideal position (thesis Fig. IV.8).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import scipy.sparse as sp


def ideal_jacobian(dim: int) -> np.ndarray:
    """Jacobian (edge vectors from vertex 0 as columns) of the ideal element with unit
    edges: the equilateral triangle (0,0), (1,0), (1/2, sqrt3/2) for ``dim`` = 2, the
    regular tetrahedron with those three vertices and (1/2, sqrt3/6, sqrt(2/3)) for 3."""
    if dim == 2:
        return np.array([[1.0, 0.5], [0.0, np.sqrt(3.0) / 2]])
    if dim == 3:
        return np.array([[1.0, 0.5, 0.5],
                         [0.0, np.sqrt(3.0) / 2, np.sqrt(3.0) / 6],
                         [0.0, 0.0, np.sqrt(2.0 / 3.0)]])
    raise ValueError(f"dim must be 2 or 3, got {dim!r}")


def _check(vertices) -> np.ndarray:
    vertices = np.asarray(vertices, dtype=float)
    if vertices.ndim != 3 or vertices.shape[1] != vertices.shape[2] + 1 or vertices.shape[2] not in (2, 3):
        raise ValueError("vertices must have shape (n_elements, 3, 2) or (n_elements, 4, 3), "
                         f"got {vertices.shape}")
    return vertices


def jacobians(vertices) -> np.ndarray:
    """J_E of every element, shape (n_elements, n_d, n_d): column k is x_{k+1} - x_0."""
    vertices = _check(vertices)
    return np.swapaxes(vertices[:, 1:, :] - vertices[:, :1, :], 1, 2)


def jacobian_determinants(vertices) -> np.ndarray:
    """det J_E (2 x area in 2D, 6 x volume in 3D; negative for a clockwise triangle or a
    left-handed tetrahedron), shape (n_elements,)."""
    return np.linalg.det(jacobians(vertices))


def element_volumes(vertices) -> np.ndarray:
    """Element areas (2D) or volumes (3D), |det J_E| / n_d! (IV.45, exact for simplices)."""
    vertices = _check(vertices)
    factorial = 2.0 if vertices.shape[2] == 2 else 6.0
    return np.abs(jacobian_determinants(vertices)) / factorial


def _ideal_relative(vertices) -> np.ndarray:
    vertices = _check(vertices)
    return jacobians(vertices) @ np.linalg.inv(ideal_jacobian(vertices.shape[2]))


def distortion(vertices) -> np.ndarray:
    """beta_E = ((1/n_d) tr(A^T A))^(n_d/2) / det A with A = J_E W^-1 (IV.62): 1 for the
    equilateral element, > 1 for a distorted one, < 0 for an inverted one, inf for a
    degenerate one."""
    a = _ideal_relative(vertices)
    dim = a.shape[-1]
    mean_square = np.einsum("eij,eij->e", a, a) / dim
    with np.errstate(divide="ignore"):
        return mean_square ** (dim / 2) / np.linalg.det(a)


def bounded_distortion(vertices) -> np.ndarray:
    """beta_pE = 1 - 1/beta_E (IV.64): 0 for the equilateral element, tending to 1 as the
    element degenerates, > 1 for an inverted element."""
    return 1.0 - 1.0 / distortion(vertices)


def dilation(vertices, reference) -> np.ndarray:
    """mu_E = (det J0 / det J + det J / det J0) / 2 (IV.63): 1 for an unchanged volume."""
    det, det0 = jacobian_determinants(vertices), jacobian_determinants(reference)
    with np.errstate(divide="ignore"):
        return 0.5 * (det0 / det + det / det0)


def bounded_dilation(vertices, reference, saturation: float = 2.0) -> np.ndarray:
    """mu_pE = min(max(|det J|, |det J0|) / min(|det J|, |det J0|), saturation) - 1 (IV.65,
    the min reading, saturation 2 as in the thesis): 0 for an unchanged volume, 1 from a
    volume ratio of 2 on; 1 also for an element inverted relative to its reference."""
    det, det0 = jacobian_determinants(vertices), jacobian_determinants(reference)
    big, small = np.maximum(np.abs(det), np.abs(det0)), np.minimum(np.abs(det), np.abs(det0))
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(det * det0 > 0, big / small, saturation)
    return np.minimum(ratio, saturation) - 1.0


def combined_quality(vertices, reference, alpha: float = 0.5) -> np.ndarray:
    """q_alpha = (1 - alpha) beta_pE + alpha mu_pE (IV.66), 0 <= alpha <= 1."""
    if not 0.0 <= alpha <= 1.0:
        raise ValueError(f"alpha must be in [0, 1], got {alpha!r}")
    return (1.0 - alpha) * bounded_distortion(vertices) + alpha * bounded_dilation(vertices, reference)


def inverse_mean_ratio(vertices, reference=None) -> np.ndarray:
    """q_IMR = ||A||_F^2 / (n_d |det A|^(2/n_d)), A = J_E J0^-1 (IV.68; see the module
    docstring for 3D).  J0 is the reference element's Jacobian, or the ideal (equilateral)
    element's when ``reference`` is None (the "ideal weight" of the thesis).  1 when the
    element is a rotated and scaled reference, larger otherwise; inf if degenerate."""
    vertices = _check(vertices)
    if reference is None:
        a = _ideal_relative(vertices)
    else:
        a = jacobians(vertices) @ np.linalg.inv(jacobians(reference))
    dim = a.shape[-1]
    with np.errstate(divide="ignore"):
        return np.einsum("eij,eij->e", a, a) / (dim * np.abs(np.linalg.det(a)) ** (2.0 / dim))


def inverted(vertices, reference=None) -> np.ndarray:
    """Boolean mask of inverted (or degenerate) elements: det J <= 0, or, with a
    ``reference``, det J of the opposite sign to det J0 (or zero)."""
    det = jacobian_determinants(vertices)
    if reference is not None:
        det = det * np.sign(jacobian_determinants(reference))
    return det <= 0


def count_inverted(vertices, reference=None) -> int:
    """Number of inverted or degenerate elements (``inverted``)."""
    return int(np.count_nonzero(inverted(vertices, reference)))


# --- NGSolve meshes ------------------------------------------------------------------

def mesh_points_and_elements(mesh) -> tuple[np.ndarray, np.ndarray]:
    """(points (n_vertices, n_d), elements (n_elements, n_d + 1), 0-based vertex numbers)
    of the volume elements of an NGSolve simplex mesh.  The vertex numbers are NGSolve's
    (those of an order-1 H1 space's dofs)."""
    ngmesh = mesh.ngmesh
    dim = mesh.dim
    points = np.array(ngmesh.Coordinates(), dtype=float)[:, :dim].copy()  # a view of the mesh otherwise
    table = (ngmesh.Elements2D() if dim == 2 else ngmesh.Elements3D()).NumPy()["nodes"]
    if not len(table):   # a piece of a distributed mesh without elements (MPI rank 0)
        return points.reshape(-1, dim), np.zeros((0, dim + 1), dtype=int)
    if table.shape[1] > dim + 1 and np.any(table[:, dim + 1:] > 0):
        raise ValueError("mesh_points_and_elements needs a simplex mesh (triangles / tetrahedra)")
    elements = np.asarray(table[:, :dim + 1], dtype=int) - 1
    return points, elements


def vertex_displacements(deformation) -> np.ndarray:
    """Vertex values (n_vertices, n_d) of an order-1 vector H1 GridFunction (``VectorH1``
    or ``H1(dim=n_d)``), e.g. a mesh deformation (m)."""
    mesh = deformation.space.mesh
    nv = mesh.nv
    if len(deformation.components) == mesh.dim:  # VectorH1: one H1 block per component
        return np.column_stack([c.vec.FV().NumPy()[:nv] for c in deformation.components])
    values = np.asarray(deformation.vec.FV().NumPy())
    return values.reshape(-1, mesh.dim)[:nv]


def mesh_vertices(mesh, deformation=None) -> tuple[np.ndarray, np.ndarray]:
    """(points, elements) of ``mesh_points_and_elements``, the points moved by the vertex
    values of ``deformation`` (an order-1 vector H1 GridFunction) when given."""
    points, elements = mesh_points_and_elements(mesh)
    if deformation is not None:
        points = points + vertex_displacements(deformation)
    return points, elements


def element_vertices(mesh, deformation=None) -> np.ndarray:
    """Vertex coordinates per element, shape (n_elements, n_d + 1, n_d), of an NGSolve
    simplex mesh, moved by ``deformation`` when given (``mesh_vertices``)."""
    points, elements = mesh_vertices(mesh, deformation)
    return points[elements]


# --- Laplacian smoothing (IV.69) -------------------------------------------------------

def vertex_adjacency(elements, n_vertices: int | None = None) -> sp.csr_matrix:
    """Symmetric 0/1 matrix of the vertex pairs that share an element edge."""
    elements = np.asarray(elements, dtype=int)
    n_vertices = int(elements.max()) + 1 if n_vertices is None else n_vertices
    local = np.array([(i, j) for i in range(elements.shape[1]) for j in range(elements.shape[1]) if i != j])
    rows, cols = elements[:, local[:, 0]].ravel(), elements[:, local[:, 1]].ravel()
    adjacency = sp.csr_matrix((np.ones(rows.size), (rows, cols)), shape=(n_vertices, n_vertices))
    adjacency.data[:] = 1.0  # duplicates summed -> back to 0/1
    return adjacency


def boundary_vertices(elements, n_vertices: int | None = None) -> np.ndarray:
    """Boolean mask of the vertices on the mesh boundary: those of the facets (edges of
    triangles, faces of tetrahedra) that belong to one element only."""
    elements = np.asarray(elements, dtype=int)
    n_vertices = int(elements.max()) + 1 if n_vertices is None else n_vertices
    corners = elements.shape[1]
    facets = np.concatenate([np.delete(elements, k, axis=1) for k in range(corners)])
    facets = np.sort(facets, axis=1)
    unique, counts = np.unique(facets, axis=0, return_counts=True)
    mask = np.zeros(n_vertices, dtype=bool)
    mask[unique[counts == 1].ravel()] = True
    return mask


def laplacian_smoothing(points, elements, fixed=None, iterations: int = 1) -> np.ndarray:
    """Jacobi Laplacian smoothing (IV.69): every free vertex moves, all at once, to the
    mean of its edge neighbours' positions of the previous sweep; ``iterations`` sweeps.

    ``fixed``: boolean mask (n_vertices,) of the vertices that stay put; by default the
    boundary vertices (``boundary_vertices``).  Returns the new coordinates (a copy)."""
    points = np.array(points, dtype=float)
    n_vertices = points.shape[0]
    fixed = boundary_vertices(elements, n_vertices) if fixed is None else np.asarray(fixed, dtype=bool)
    adjacency = vertex_adjacency(elements, n_vertices)
    degree = np.asarray(adjacency.sum(axis=1)).ravel()
    free = ~fixed & (degree > 0)
    mean_of_neighbours = sp.diags(1.0 / np.where(degree > 0, degree, 1.0)) @ adjacency
    mean_of_neighbours = mean_of_neighbours[free]
    for _ in range(iterations):
        points[free] = mean_of_neighbours @ points
    return points


# --- Fig. IV.8: one triangle, one vertex moving -------------------------------------

#: the ideal triangle of Fig. IV.8: equilateral, unit edges, the moving vertex at (1, 0)
IDEAL_TRIANGLE = np.array([[0.0, 0.0], [1.0, 0.0], [0.5, np.sqrt(3.0) / 2]])


def triangle_vertex_metrics(x, y, alpha: float = 0.5) -> dict[str, np.ndarray]:
    """The metrics of the triangle ``IDEAL_TRIANGLE`` with its vertex (1, 0) moved to
    (x, y) (arrays of any one shape), the undisplaced triangle being both the ideal and
    the reference element: ``beta_p`` (IV.64), ``mu_p`` (IV.65), ``q_alpha`` (IV.66),
    ``imr`` = min(1, q_IMR - 1) (IV.68 as the thesis used it) and ``inverted``."""
    x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
    vertices = np.repeat(IDEAL_TRIANGLE[None], x.size, axis=0)
    vertices[:, 1, 0], vertices[:, 1, 1] = x.ravel(), y.ravel()
    reference = np.repeat(IDEAL_TRIANGLE[None], x.size, axis=0)
    out = {"beta_p": bounded_distortion(vertices), "mu_p": bounded_dilation(vertices, reference),
           "q_alpha": combined_quality(vertices, reference, alpha),
           "imr": np.minimum(1.0, inverse_mean_ratio(vertices, reference) - 1.0),
           "inverted": inverted(vertices, reference)}
    return {key: value.reshape(x.shape) for key, value in out.items()}


def plot_triangle_vertex_metrics(path, half_width: float = 1.0, n: int = 241,
                                 alpha: float = 0.5) -> Path:
    """Write Fig. IV.8 to ``path`` (PNG): beta_pE, mu_pE, q_alpha and min(1, q_IMR - 1) of
    ``IDEAL_TRIANGLE`` as colour maps over the position of its vertex (1, 0), moved within
    +-``half_width`` (edge lengths) of it on an ``n`` x ``n`` grid; inverted positions
    (det J <= 0) are grey, the ideal triangle is drawn in white."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    xs = np.linspace(1.0 - half_width, 1.0 + half_width, n)
    ys = np.linspace(-half_width, half_width, n)
    x, y = np.meshgrid(xs, ys)
    metrics = triangle_vertex_metrics(x, y, alpha)
    titles = {"beta_p": r"distortion $\beta_{pE}$ (IV.64)", "mu_p": r"dilation $\mu_{pE}$ (IV.65)",
              "q_alpha": rf"quality $q_\alpha$, $\alpha$ = {alpha:g} (IV.66)",
              "imr": r"min(1, $q_{IMR} - 1$) (IV.68)"}
    fig, axes = plt.subplots(2, 2, figsize=(9, 8), sharex=True, sharey=True)
    outline = np.vstack([IDEAL_TRIANGLE, IDEAL_TRIANGLE[:1]])
    for ax, (key, title) in zip(axes.ravel(), titles.items()):
        values = np.ma.masked_where(metrics["inverted"], np.clip(metrics[key], 0.0, 1.0))
        ax.set_facecolor("0.6")
        image = ax.pcolormesh(x, y, values, vmin=0.0, vmax=1.0, cmap="viridis", shading="auto")
        ax.contour(x, y, np.where(metrics["inverted"], np.nan, metrics[key]),
                   levels=[0.1, 0.25, 0.5, 0.75, 0.9], colors="k", linewidths=0.5)
        ax.plot(outline[:, 0], outline[:, 1], "w-", lw=1.0)
        ax.plot(1.0, 0.0, "wo", ms=4)
        ax.set_title(title)
        ax.set_aspect("equal")
        ax.set_xlim(xs[0], xs[-1])
        ax.set_ylim(ys[0], ys[-1])
        fig.colorbar(image, ax=ax, shrink=0.8)
    for ax in axes[-1]:
        ax.set_xlabel("x of the moving vertex (edge lengths)")
    for ax in axes[:, 0]:
        ax.set_ylabel("y of the moving vertex")
    fig.suptitle("Equilateral triangle, vertex (1, 0) moved (grey: inverted, det J <= 0)")
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
