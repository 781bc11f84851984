"""Mesh motion by a monitor function (thesis IV.3.2.2, IV.45-60; METHODS.md section 18).

The method of Grajewski, Koester & Turek (the thesis's refs [59-61]): move the vertices of
a 2D triangle mesh, keeping its connectivity, so that element areas follow a target
("monitor") function f, the wanted relative element area.

1. element areas V(E) (IV.45, exact for a triangle) and nodal areas V(N), the mean of the
   areas of the elements around N (IV.46); the area function g0 is V(N) interpolated by
   P1 (IV.48, ``area_function="nodal"``, the thesis's choice) or V(E) per element (IV.47);
2. scaled reciprocals g~0 = 1/g0 and f~ = 1/(f C) with C = int 1/f dx / int g~0 dx, so that
   int f~ = int g~0 (IV.51-53; for g0^E, int g~0 = n_E and C is IV.53's);
3. w from the pure-Neumann Poisson problem -lap w = f~ - g~0, grad w . n = 0 (IV.55), P1,
   its constant null space removed by a Lagrange multiplier (int w = 0, an NGSolve
   ``NumberSpace``), which also absorbs any quadrature mismatch in int (f~ - g~0);
4. grad w recovered at the vertices, the element gradients averaged with area weights
   (IV.57, ``gradient_weights="volume"``) or equal weights (IV.56, ``"simple"``), and
   interpolated by P1 (IV.59);
5. the pseudo-time IVP dphi/dt_s = grad w(phi) / (t_s f~(phi) + (1 - t_s) g~0(phi)) (IV.58)
   by explicit Euler steps of dt_s from t_s = 0 to 1, grad w and g~0 evaluated on the
   background (original) mesh at the moved points (NGSolve's point search ``mesh(x, y)``
   stands in for the particle localisation of IV.4.3), f~ evaluated at the moved points;
   phi(x, 1) are the new vertex coordinates (IV.60).

Boundary vertices stay on the boundary of a straight-sided (polygonal) domain: a vertex
on the inside of a straight boundary segment moves only along it (the normal component
of its velocity removed; grad w . n = 0 holds only weakly in P1), and a vertex where the
boundary turns (a corner) stays put.  Curved boundaries are not handled.

The monitor ``f`` is an NGSolve CoefficientFunction of ``ngsolve.x``, ``ngsolve.y``
(positive, dimensionless: only its relative values matter), so that it can be integrated
on the mesh and evaluated at the moved points.  Lengths in the mesh's unit (m), areas in
its square.  Serial only.
"""

from __future__ import annotations

from dataclasses import dataclass

import ngsolve
import numpy as np

from moorfsi.fluid.mesh_quality import element_volumes, mesh_points_and_elements


def _minimum(a, b):
    return ngsolve.IfPos(a - b, b, a)


def _maximum(a, b):
    return ngsolve.IfPos(a - b, a, b)


def ring_monitor(eps: float = 0.025, radius: float = 0.25, centre=(0.5, 0.5)) -> ngsolve.CoefficientFunction:
    """The monitor of the thesis's demonstration (IV.61, case A4):
    f = min(1, max(eps, |radius - r| / radius)), r the distance to ``centre``: the target
    area is smallest (eps times the largest) on the circle r = radius."""
    r = ngsolve.sqrt((ngsolve.x - centre[0]) ** 2 + (ngsolve.y - centre[1]) ** 2)
    distance = ngsolve.IfPos(radius - r, radius - r, r - radius)
    return _minimum(1.0, _maximum(eps, distance / radius))


def nodal_volumes(points, elements) -> np.ndarray:
    """V(N): the mean area of the elements around each vertex (IV.46), shape (n_vertices,)."""
    areas = element_volumes(points[elements])
    n = points.shape[0]
    total = np.bincount(elements.ravel(), weights=np.repeat(areas, elements.shape[1]), minlength=n)
    count = np.bincount(elements.ravel(), minlength=n)
    return total / np.maximum(count, 1)


def element_gradients(points, elements, values) -> np.ndarray:
    """Gradient of the P1 interpolant of vertex ``values`` in every element, (n_elements, 2)."""
    corners = points[elements]
    jacobian = np.swapaxes(corners[:, 1:, :] - corners[:, :1, :], 1, 2)  # columns: edges
    differences = values[elements[:, 1:]] - values[elements[:, :1]]
    # J^T grad = differences
    return np.linalg.solve(np.swapaxes(jacobian, 1, 2), differences[..., None])[..., 0]


def recovered_gradients(points, elements, values, weights: str = "volume") -> np.ndarray:
    """grad of the P1 ``values`` averaged at the vertices over their elements, with area
    weights (IV.57, ``"volume"``) or equal weights (IV.56, ``"simple"``), (n_vertices, 2)."""
    if weights not in ("volume", "simple"):
        raise ValueError(f"weights must be 'volume' or 'simple', got {weights!r}")
    gradients = element_gradients(points, elements, values)
    w = element_volumes(points[elements]) if weights == "volume" else np.ones(len(elements))
    n = points.shape[0]
    flat = elements.ravel()
    weight_sum = np.bincount(flat, weights=np.repeat(w, elements.shape[1]), minlength=n)
    out = np.empty((n, 2))
    for k in range(2):
        out[:, k] = np.bincount(flat, weights=np.repeat(w * gradients[:, k], elements.shape[1]), minlength=n)
    return out / weight_sum[:, None]


def boundary_motion(points, elements) -> tuple[np.ndarray, np.ndarray]:
    """(fixed, tangent) for the boundary vertices of a 2D mesh: ``fixed`` (n_vertices,)
    marks the corners (vertices where the boundary direction turns by more than ~1.4e-6
    rad), ``tangent`` (n_vertices, 2) the unit direction of the straight boundary through
    every other boundary vertex (zero for interior vertices)."""
    edges = np.sort(np.concatenate([elements[:, [0, 1]], elements[:, [1, 2]], elements[:, [2, 0]]]), axis=1)
    unique, counts = np.unique(edges, axis=0, return_counts=True)
    boundary_edges = unique[counts == 1]
    direction = points[boundary_edges[:, 1]] - points[boundary_edges[:, 0]]
    direction /= np.linalg.norm(direction, axis=1)[:, None]
    # orientation-free: the outer product t t^T summed over the (two) edges at a vertex
    n = points.shape[0]
    projector = np.zeros((n, 2, 2))
    outer = direction[:, :, None] * direction[:, None, :]
    for column in (0, 1):
        np.add.at(projector, boundary_edges[:, column], outer)
    count = np.bincount(boundary_edges.ravel(), minlength=n)
    on_boundary = count > 0
    eigenvalues, eigenvectors = np.linalg.eigh(projector[on_boundary])
    # straight: t t^T twice -> eigenvalues (0, 2); a corner has a non-zero smaller one
    corner = eigenvalues[:, 0] > 1e-12  # 1 - |cos(turn)|: a turn of more than ~1.4e-6 rad
    fixed = np.zeros(n, dtype=bool)
    fixed[np.flatnonzero(on_boundary)[corner]] = True
    tangent = np.zeros((n, 2))
    tangent[np.flatnonzero(on_boundary)] = eigenvectors[:, :, 1]
    tangent[fixed] = 0.0
    return fixed, tangent


@dataclass
class MonitorMotion:
    """The result of ``move_mesh``: ``points`` the new vertex coordinates (n_vertices, 2),
    ``points0`` the original ones, ``elements`` (n_elements, 3) 0-based, ``w`` the P1
    potential (GridFunction, units of area^-1 x length^2 = 1), ``scaling`` C of IV.52-53,
    ``deformation`` the VectorH1 order-1 GridFunction points - points0 when asked for,
    ``path`` the vertex positions after every pseudo-step (n_steps + 1, n_vertices, 2)."""

    points: np.ndarray
    points0: np.ndarray
    elements: np.ndarray
    w: ngsolve.GridFunction
    scaling: float
    path: np.ndarray
    deformation: ngsolve.GridFunction | None = None


def deformation_function(mesh, displacement) -> ngsolve.GridFunction:
    """An order-1 VectorH1 GridFunction with the vertex ``displacement`` (n_vertices, 2);
    ``mesh.SetDeformation(gf)`` then shows the moved mesh."""
    gf = ngsolve.GridFunction(ngsolve.VectorH1(mesh, order=1))
    for component, values in zip(gf.components, np.asarray(displacement).T):
        component.vec.FV().NumPy()[:] = values
    return gf


def _locate(mesh, xy):
    located = mesh(xy[:, 0], xy[:, 1])
    lost = located["nr"] < 0
    if np.any(lost):
        raise RuntimeError(f"{int(lost.sum())} moved vertices are outside the background mesh, "
                           f"e.g. at {xy[np.flatnonzero(lost)[0]]}; try a smaller pseudo-time step")
    return located


def move_mesh(mesh, monitor: ngsolve.CoefficientFunction, time_step: float = 0.1,
              area_function: str = "nodal", gradient_weights: str = "volume",
              bonus_intorder: int = 6, deformation: bool = False) -> MonitorMotion:
    """Move the vertices of the 2D triangle ``mesh`` so that element areas follow
    ``monitor`` (the steps of the module docstring); the mesh itself is not changed.

    ``time_step``: dt_s, 1 / time_step pseudo-steps (the thesis: 0.1, ten steps);
    ``bonus_intorder``: extra quadrature order for the integrals of f~ (kinks in f).
    Returns a ``MonitorMotion``."""
    if mesh.dim != 2:
        raise ValueError("move_mesh handles 2D triangle meshes only")
    n_steps = round(1.0 / time_step)
    if not (time_step > 0 and abs(n_steps * time_step - 1.0) < 1e-9):
        raise ValueError(f"time_step must divide 1 into whole steps, got {time_step!r}")
    if area_function not in ("nodal", "element"):
        raise ValueError(f"area_function must be 'nodal' or 'element', got {area_function!r}")
    points0, elements = mesh_points_and_elements(mesh)

    if area_function == "nodal":  # IV.48
        g0 = ngsolve.GridFunction(ngsolve.H1(mesh, order=1))
        g0.vec.FV().NumPy()[:] = nodal_volumes(points0, elements)
    else:  # IV.47; L2 order 0 dofs are the elements in order
        g0 = ngsolve.GridFunction(ngsolve.L2(mesh, order=0))
        g0.vec.FV().NumPy()[:] = element_volumes(points0[elements])
    g_tilde = 1.0 / g0
    scaling = (ngsolve.Integrate(1.0 / monitor, mesh, order=2 + bonus_intorder)
               / ngsolve.Integrate(g_tilde, mesh, order=2 + bonus_intorder))
    f_tilde = 1.0 / (scaling * monitor)

    # IV.55 with int w = 0 by a Lagrange multiplier
    space = ngsolve.H1(mesh, order=1) * ngsolve.NumberSpace(mesh)
    (u, multiplier), (v, test_multiplier) = space.TnT()
    a = ngsolve.BilinearForm(space)
    a += ngsolve.grad(u) * ngsolve.grad(v) * ngsolve.dx
    a += (u * test_multiplier + multiplier * v) * ngsolve.dx
    a.Assemble()
    rhs = ngsolve.LinearForm(space)
    rhs += (f_tilde - g_tilde) * v * ngsolve.dx(bonus_intorder=bonus_intorder)
    rhs.Assemble()
    solution = ngsolve.GridFunction(space)
    solution.vec.data = a.mat.Inverse(space.FreeDofs(), inverse="umfpack") * rhs.vec
    w = ngsolve.GridFunction(ngsolve.H1(mesh, order=1))
    w.vec.data = solution.components[0].vec
    nv = mesh.nv

    # IV.57 / IV.56, then P1 interpolation (IV.59)
    grad_w = deformation_function(
        mesh, recovered_gradients(points0, elements, w.vec.FV().NumPy()[:nv].copy(), gradient_weights))

    fixed, tangent = boundary_motion(points0, elements)
    on_side = np.linalg.norm(tangent, axis=1) > 0
    x = points0.copy()
    path = [x.copy()]
    for step in range(n_steps):  # IV.58, explicit Euler in pseudo-time
        t_s = step * time_step
        located = _locate(mesh, x)
        denominator = t_s * f_tilde(located)[:, 0] + (1.0 - t_s) * g_tilde(located)[:, 0]
        velocity = grad_w(located) / denominator[:, None]
        velocity[on_side] = np.sum(velocity[on_side] * tangent[on_side], axis=1)[:, None] * tangent[on_side]
        velocity[fixed] = 0.0
        x = x + time_step * velocity
        path.append(x.copy())
    result = MonitorMotion(points=x, points0=points0, elements=elements, w=w, scaling=float(scaling),
                           path=np.array(path))
    if deformation:
        result.deformation = deformation_function(mesh, x - points0)
    return result
