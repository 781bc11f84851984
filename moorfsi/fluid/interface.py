"""Free-surface representation: smoothed Heaviside, level-set transport, redistancing,
global mass correction (thesis III.22-III.30, METHODS.md section 3).

Sign convention of the thesis: phi < 0 in water, phi > 0 in air, H = 1 in air.
"""

from __future__ import annotations

import math
import os
import shutil
import sys
import warnings

import numpy as np
import ngsolve
import ngsolve.krylovspace
from ngsolve import IfPos, cos
from scipy.spatial import cKDTree

from moorfsi.fluid import parallel


# --- smoothed Heaviside and its integrals (CoefficientFunctions) -------------------------
_SINE_TAYLOR = [(-1) ** k / math.factorial(2 * k + 1) for k in range(14)]   # x, x^3, ..., x^27


def sine_on_half_period(x):
    """sin(x) for |x| <= pi as its Taylor polynomial to x^27 (Horner in x^2; truncation
    error < pi^29/29! = 3e-17, measured max error 5e-16 against sin), x clamped to
    [-pi, pi] first (outside it the result is sin(+-pi) = 0, not sin(x)).  A
    CoefficientFunction, cheaper than NGSolve's sin in compiled integrands: with it in
    H_eps the velocity matrix assembles 16 % faster (10k triangles, C++ compiled)."""
    clamped = IfPos(x - math.pi, math.pi, IfPos(-math.pi - x, -math.pi, x))
    square = clamped * clamped
    polynomial = ngsolve.CF(_SINE_TAYLOR[-1])
    for coefficient in reversed(_SINE_TAYLOR[:-1]):
        polynomial = polynomial * square + coefficient
    return clamped * polynomial


def heaviside(phi, eps: float):
    """H_eps(phi) of thesis III.23 (0 in water, 1 in air); phi a CoefficientFunction.
    The sine is sine_on_half_period: its argument pi phi / eps is within [-pi, pi] where
    the inner branch is taken, so H equals the formula with sin to roundoff."""
    inner = 0.5 * (1 + phi / eps + sine_on_half_period(math.pi * phi / eps) / math.pi)
    return IfPos(phi - eps, 1.0, IfPos(-eps - phi, 0.0, inner))


def heaviside_derivative(phi, eps: float):
    """dH_eps/dphi: (1 + cos(pi phi/eps)) / (2 eps) inside the band, 0 outside."""
    return IfPos(eps - IfPos(phi, phi, -phi), 0.5 / eps * (1 + cos(math.pi * phi / eps)), 0.0)


def heaviside_integral(phi, eps: float):
    """G(phi) = integral_0^phi H_eps(s) ds, in closed form (m)."""
    def from_minus_eps(s):  # integral_{-eps}^{s} H, for |s| <= eps
        return 0.5 * ((s + eps) + (s * s - eps * eps) / (2 * eps)
                      - eps / math.pi ** 2 * (cos(math.pi * s / eps) + 1))
    at_zero = eps * (0.25 - 1 / math.pi ** 2)
    return IfPos(phi - eps, eps + (phi - eps), IfPos(-eps - phi, 0.0, from_minus_eps(phi))) - at_zero


def heaviside_numpy(phi: np.ndarray, eps: float) -> np.ndarray:
    """H_eps on an array (for post-processing and tests)."""
    inner = 0.5 * (1 + phi / eps + np.sin(np.pi * phi / eps) / np.pi)
    return np.where(phi > eps, 1.0, np.where(phi < -eps, 0.0, inner))


def hydrostatic_potential(phi, eps: float, rho_water: float, rho_air: float, gravity: float):
    """P(phi) = -g integral_0^phi rho(s) ds (Pa), rho(s) = rho_w + (rho_a - rho_w) H_eps(s).

    With p = p_d + P(phi) the chain rule gives exactly
    -grad p + rho g_vec = -grad p_d + g rho(phi) (grad phi - e_z),
    which vanishes for still water phi = z: the balanced-force form.
    """
    return -gravity * (rho_water * phi + (rho_air - rho_water) * heaviside_integral(phi, eps))


# --- compiled coefficient functions ------------------------------------------------------
def compile_cf(cf, real: bool = False):
    """cf.Compile(): common subexpressions evaluated once (realcompile=False), or C++ code
    compiled and loaded (real=True: ~3x faster assembly, ~5-10 s of compiler time per
    expression).  Falls back to the non-real compile if the compiler fails."""
    if real:
        from moorfsi.fluid import compile_cache

        _put_compiler_on_path()
        compile_cache.install()      # compiled forms kept across runs (compile_cache)
        try:
            return cf.Compile(realcompile=True, wait=True)
        except Exception as error:   # no compiler / headers: same numbers, slower
            warnings.warn(f"compile_cf: realcompile failed ({error}); using Compile(realcompile=False)")
    return cf.Compile()


def _put_compiler_on_path() -> None:
    """NGSolve calls its compiler wrapper ``ngscxx`` through the shell: when Python runs
    from a virtual environment that is not activated (``.venv/bin/python ...``) the wrapper
    is beside the interpreter but not on PATH, and every compile would fall back."""
    bin_dir = os.path.dirname(sys.executable)
    if shutil.which("ngscxx") is None and os.path.exists(os.path.join(bin_dir, "ngscxx")):
        os.environ["PATH"] = bin_dir + os.pathsep + os.environ.get("PATH", "")


# --- level set transport ------------------------------------------------------------------
class LevelSetTransport:
    """Backward-Euler (or BDF2) SUPG step of d(phi)/dt + u . grad(phi) = 0 (thesis III.25), in place.

    phi: P1 GridFunction; velocity: vector CoefficientFunction (m/s), read at every call
    (a GridFunction updated by the caller); dx_rule: the measure (quadrature rule).  The
    forms are built once (the matrix graph is reused); each call assembles them with the
    new dt and solves with GMRES + Jacobi from phi^n (the matrix is the P1 mass / dt plus
    the advection, well conditioned at CFL < 1: ~20 iterations), stopping at a
    preconditioned residual of ``tol`` times that of the right-hand side; a direct solve
    (UMFPACK) is the fallback if GMRES does not get there.  No inflow boundary
    condition: walls have u.n = 0 and the atmosphere top stays in air.

    element_tau: use the element mean of the SUPG tau (an L2 order-0 ``Set`` at every
    call) instead of its value at each quadrature point: the pointwise tau makes the
    compiled matrix integrand ~2x costlier; tau = (dt/2) / sqrt(1 + C^2), C = |u| dt / h
    the Courant number, varies within an element by less than C^2 / 2 relative (0.5 % at
    C = 0.1), so the mean changes phi by little (measured in tests/test_fluid_speed.py
    and docs/fluid.md, Speed).
    """

    def __init__(self, phi: ngsolve.GridFunction, velocity, dx_rule, tol: float = 1e-12,
                 maxiter: int = 200, realcompile: bool = False, element_tau: bool = False,
                 older: ngsolve.GridFunction | None = None):
        self.phi = phi
        #: BDF2 (``older`` given: phi^{n-1}, a P1 GridFunction set by the caller): the time
        #: derivative (a0 phi^{n+1} + a1 phi^n + a2 phi^{n-1}) / dt with the coefficients
        #: passed to each call; a0, a1, a2 = 1, -1, 0 is backward Euler
        self.older = older
        self.coefficients = [ngsolve.Parameter(value) for value in (1.0, -1.0, 0.0)]
        self.tol = tol
        self.maxiter = maxiter
        self.dt = ngsolve.Parameter(1.0)
        self.iterations = 0
        space = phi.space
        trial, test = space.TnT()
        h = ngsolve.specialcf.mesh_size
        dt = self.dt
        tau = 1.0 / ngsolve.sqrt((2.0 / dt) ** 2 + (2.0 * ngsolve.Norm(velocity) / h) ** 2)
        self.element_tau = None
        if element_tau:
            self._tau_pointwise = compile_cf(tau, realcompile)
            self.element_tau = ngsolve.GridFunction(ngsolve.L2(space.mesh, order=0))
            tau = self.element_tau
        weight = test + tau * velocity * ngsolve.grad(test)
        self.matrix = ngsolve.BilinearForm(space)
        self.rhs = ngsolve.LinearForm(space)
        if older is None:
            self.matrix += compile_cf((trial / dt + velocity * ngsolve.grad(trial)) * weight, realcompile) * dx_rule
            self.rhs += compile_cf(phi / dt * weight, realcompile) * dx_rule
        else:
            a0, a1, a2 = self.coefficients
            self.matrix += compile_cf((a0 * trial / dt + velocity * ngsolve.grad(trial)) * weight,
                                      realcompile) * dx_rule
            self.rhs += compile_cf(-(a1 * phi + a2 * older) / dt * weight, realcompile) * dx_rule
        self.free = space.FreeDofs()

    def __call__(self, dt: float, coefficients: tuple[float, float, float] | None = None) -> None:
        """One step of dt (s); ``coefficients``: the BDF weights (a0, a1, a2) of a
        transport built with ``older`` (default: those of the last call)."""
        if coefficients is not None:
            if self.older is None and tuple(coefficients) != (1.0, -1.0, 0.0):
                raise ValueError("LevelSetTransport: BDF coefficients need the `older` level set")
            for parameter, value in zip(self.coefficients, coefficients):
                parameter.Set(float(value))
        self.dt.Set(dt)
        if self.element_tau is not None:
            self.element_tau.Set(self._tau_pointwise)
        self.matrix.Assemble()
        self.rhs.Assemble()
        jacobi = parallel.jacobi(self.matrix, self.phi.space)
        scaled = self.rhs.vec.CreateVector()
        scaled.data = jacobi * self.rhs.vec
        threshold = self.tol * ngsolve.Norm(scaled)
        if threshold == 0.0:
            self.phi.vec[:] = 0.0
            return
        solver = ngsolve.krylovspace.GMRESSolver(self.matrix.mat, jacobi, tol=None, atol=threshold,
                                                 maxiter=self.maxiter)
        solver.Solve(rhs=self.rhs.vec, sol=self.phi.vec, initialize=False)   # from phi^n
        self.iterations = solver.iterations
        if not solver.residuals or solver.residuals[-1] > threshold:
            self.phi.vec.data = parallel.inverse(self.matrix, self.phi.space, "umfpack") * self.rhs.vec


# --- mass correction ------------------------------------------------------------------
class NoFreeSurfaceError(FloatingPointError):
    """The level set has no element within its smoothing band: the free surface is lost
    (a numerical breakdown, so a FloatingPointError: TwoPhaseSolver.step restores its last
    good state and raises FluidDivergenceError)."""


def water_volume(phi, eps: float, mesh: ngsolve.Mesh, order: int = 6) -> float:
    """Water volume integral of 1 - H_eps(phi) (m^3 in 3D, m^2 per unit width in 2D)."""
    return ngsolve.Integrate(1 - heaviside(phi, eps), mesh, order=order)


class MassCorrection:
    """Shift a P1 level set by a global constant c so the water volume equals a target.

    Newton on V(c) = integral (1 - H(phi + c)), dV/dc = -integral H'(phi + c).  This is
    the kappa_u -> infinity limit of the thesis's mass correction III.28 (phi' a global
    constant; a constant is exactly representable in P1).  Elements whose vertices are
    all below -eps are water (integrand 1: their areas are summed), all above +eps air
    (0); only the other ones, the smoothing band, are integrated (order ``order``), so
    the result equals the whole-mesh integral up to roundoff at a few % of its cost.
    Element areas are taken at construction and again by :meth:`mesh_moved` (an ALE mesh:
    stale areas of the all-water elements make a volume error that the shift then "corrects"
    by moving the free surface).
    """

    def __init__(self, phi: ngsolve.GridFunction, eps: float, order: int = 6):
        self.phi, self.eps, self.order = phi, eps, order
        mesh = phi.space.mesh
        self.mesh = mesh
        self.element_vertices = np.array([[v.nr for v in el.vertices] for el in mesh.Elements(ngsolve.VOL)])
        self.vertex_count = mesh.nv
        self.band = ngsolve.BitArray(mesh.ne)       # the elements integrated, updated in place
        self.areas = ngsolve.Integrate(ngsolve.CF(1.0), mesh, element_wise=True).NumPy().copy()
        element = ngsolve.TRIG if mesh.dim == 2 else ngsolve.TET
        dx = ngsolve.dx(definedonelements=self.band, intrules={element: ngsolve.IntegrationRule(element, order)})
        self.volume_integrand = compile_cf(1 - heaviside(phi, eps)) * dx
        self.slope_integrand = compile_cf(heaviside_derivative(phi, eps)) * dx

    def mesh_moved(self) -> None:
        """Take the element areas of the deformed mesh (m^2 in 2D, m^3 in 3D)."""
        self.areas = ngsolve.Integrate(ngsolve.CF(1.0), self.mesh, element_wise=True).NumPy().copy()

    def volume_and_slope(self) -> tuple[float, float]:
        """(water volume, integral of H'(phi)), both in m^3 (3D) or m^2 (2D)."""
        if parallel.is_distributed(self.mesh):   # whole-mesh integrals, summed over ranks
            return (water_volume(self.phi, self.eps, self.mesh, self.order),
                    ngsolve.Integrate(heaviside_derivative(self.phi, self.eps), self.mesh, order=self.order))
        values = self.phi.vec.FV().NumPy()[: self.vertex_count][self.element_vertices]
        water = values.max(axis=1) < -self.eps
        band = ~water & (values.min(axis=1) <= self.eps)
        self.band.Clear()
        for element in np.flatnonzero(band):
            self.band.Set(int(element))
        areas = self.areas
        if not band.any():
            return float(areas[water].sum()), 0.0
        volume = float(areas[water].sum()) + ngsolve.Integrate(self.volume_integrand, self.mesh)
        return volume, ngsolve.Integrate(self.slope_integrand, self.mesh)

    def __call__(self, target_volume: float, tol: float = 1e-13, max_iterations: int = 20) -> tuple[float, float]:
        """Shift phi in place; returns (c in m, the water volume after the shift)."""
        total = 0.0
        for _ in range(max_iterations):
            volume, slope = self.volume_and_slope()
            residual = volume - target_volume
            if abs(residual) <= tol * abs(target_volume):
                return total, volume
            if slope == 0.0:
                raise NoFreeSurfaceError("correct_mass: no free surface in the mesh (dV/dc = 0): no "
                                         "element has a level-set value within the smoothing width")
            shift = residual / slope      # Newton: c = -residual / (dV/dc), dV/dc = -slope
            self.phi.vec.data += shift * _ones(self.phi)
            total += shift
        return total, self.volume_and_slope()[0]


def mass_correction(phi: ngsolve.GridFunction, target_volume: float, eps: float,
                    tol: float = 1e-13, max_iterations: int = 20) -> tuple[float, float]:
    """MassCorrection in one call: returns (shift c in m, the water volume after it)."""
    return MassCorrection(phi, eps)(target_volume, tol, max_iterations)


def correct_mass(phi: ngsolve.GridFunction, target_volume: float, eps: float,
                 tol: float = 1e-13, max_iterations: int = 20) -> float:
    """mass_correction, returning only the shift c (m)."""
    return mass_correction(phi, target_volume, eps, tol, max_iterations)[0]


def _ones(phi: ngsolve.GridFunction):
    ones = phi.vec.CreateVector()
    ones.FV().NumPy()[:] = 1.0
    return ones


# --- redistancing ------------------------------------------------------------------------
def crossing_rows(redistancer, v, el, rows, i, j):
    """The zero crossings on edge (i, j) (per-row local vertex indices) of tetrahedra
    ``rows`` (``v`` the level set at their vertices): points (len(rows), 3)."""
    vi, vj = v[rows, i], v[rows, j]
    t = vi / (vi - vj)
    pi, pj = redistancer.points[el[rows, i]], redistancer.points[el[rows, j]]
    return pi + t[:, None] * (pj - pi)


def _segment_distance(p, a, b):
    d = b - a
    t = np.clip(np.einsum("...i,...i", p - a, d) / np.maximum(np.einsum("...i,...i", d, d), 1e-300), 0.0, 1.0)
    return np.linalg.norm(p - (a + t[..., None] * d), axis=-1)


def point_triangle_distance(p, triangles):
    """Distance (m) from points ``p`` (..., 3) to triangles (..., 3, 3) (broadcast): the
    plane distance where the projection falls inside, else the nearest edge's."""
    a, b, c = triangles[..., 0, :], triangles[..., 1, :], triangles[..., 2, :]
    normal = np.cross(b - a, c - a)
    area2 = np.linalg.norm(normal, axis=-1)
    unit = normal / np.maximum(area2, 1e-300)[..., None]
    height = np.einsum("...i,...i", p - a, unit)
    projected = p - height[..., None] * unit
    # inside: the projection on the same side of every edge as the normal
    inside = np.ones(height.shape, bool)
    for u, w in ((a, b), (b, c), (c, a)):
        inside &= np.einsum("...i,...i", np.cross(w - u, projected - u), unit) >= 0
    inside &= area2 > 1e-300
    edges = np.minimum(np.minimum(_segment_distance(p, a, b), _segment_distance(p, b, c)),
                       _segment_distance(p, c, a))
    return np.where(inside, np.abs(height), edges)

class GeometricRedistancer:
    """Reset a P1 level set to the signed distance of its own zero contour.

    2D: exact distance from every vertex to the piecewise-linear zero contour (segments
    in the cut triangles).  3D: exact distance to the piecewise-linear iso-surface (one
    triangle per tetrahedron cut 1-3, two per tetrahedron cut 2-2), over the
    ``neighbours`` triangles whose centroids are nearest (default 32; 8 segments in 2D).  (Until 2026-12-18 the 3D
    distance was to the nearest edge-crossing point, sqrt(d^2 + r^2) with r up to about h
    along the surface: it moved the level set of still water by O(h) next to the surface
    at every redistancing, and the density and pressure that follow drove the air and
    the water; docs/fluid.md.)
    Vertices farther than ``band`` from the contour are set to the distance too (with
    the sign of phi); the zero contour is kept in place up to the P1 interpolation.
    """

    def __init__(self, mesh: ngsolve.Mesh, neighbours: int | None = None):
        self.mesh = mesh
        self.dim = mesh.dim
        if neighbours is None:
            # 3D: the projection of a vertex 1.5 h off a flat surface falls in a triangle
            # beyond the nearest 8 centroids for about 1 % of them (1.5e-4 m too far on a
            # 2 cm mesh); 32 finds it for all (tests/test_fluid_interface.py)
            neighbours = 8 if mesh.dim == 2 else 32
        # reshape: on a distributed mesh rank 0 holds no vertices or elements
        self.points = np.array([v.point for v in mesh.vertices]).reshape(-1, self.dim)
        self.elements = np.array([[v.nr for v in el.vertices] for el in mesh.Elements(ngsolve.VOL)],
                                 dtype=int).reshape(-1, self.dim + 1)
        self.neighbours = neighbours

    def triangles(self, values: np.ndarray) -> np.ndarray:
        """3D: the zero iso-surface's triangles (n, 3, 3): one per tetrahedron with one
        vertex on one side, two (a quadrilateral split) per tetrahedron cut two-two."""
        el = self.elements
        v = values[el]
        negative = v < 0
        count = negative.sum(axis=1)
        lonely = np.array([[k for k in range(4) if k != a] for a in range(4)])
        out = []
        for alone_count, side in ((1, negative), (3, ~negative)):   # one vertex alone: a triangle
            rows = np.flatnonzero(count == alone_count)
            if rows.size:
                alone = np.argmax(side[rows], axis=1)
                others = lonely[alone]
                out.append(np.stack([crossing_rows(self, v, el, rows, alone, others[:, m])
                                     for m in range(3)], axis=1))
        rows = np.flatnonzero(count == 2)
        if rows.size:
            order = np.argsort(~negative[rows], axis=1, kind="stable")   # the two negatives first
            a, b, c, d = (order[:, m] for m in range(4))
            # the crossings on ac, ad, bd, bc go round the quadrilateral
            q = [crossing_rows(self, v, el, rows, i, j) for i, j in ((a, c), (a, d), (b, d), (b, c))]
            out += [np.stack([q[0], q[1], q[2]], axis=1), np.stack([q[0], q[2], q[3]], axis=1)]
        return np.concatenate(out) if out else np.zeros((0, 3, 3))

    def segments(self, values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """2D: endpoints (n, 2) and (n, 2) of the zero-contour segments."""
        el = self.elements
        v = values[el]
        starts, ends = [], []
        crossings = []
        for i, j in ((0, 1), (1, 2), (2, 0)):
            vi, vj = v[:, i], v[:, j]
            cut = (vi * vj < 0)
            t = np.where(cut, vi / np.where(cut, vi - vj, 1.0), 0.0)
            pts = self.points[el[:, i]] + t[:, None] * (self.points[el[:, j]] - self.points[el[:, i]])
            crossings.append((cut, pts))
        count = sum(c.astype(int) for c, _ in crossings)
        two = count == 2
        for k in np.nonzero(two)[0]:
            pts = [p[k] for c, p in crossings if c[k]]
            starts.append(pts[0])
            ends.append(pts[1])
        return np.array(starts).reshape(-1, 2), np.array(ends).reshape(-1, 2)

    def __call__(self, phi: ngsolve.GridFunction) -> None:
        values = phi.vec.FV().NumPy()[: len(self.points)].copy()
        if self.dim == 2:
            starts, ends = self.segments(values)
            # distributed mesh: the whole contour on every rank (serial: unchanged)
            starts, ends = parallel.allgather_rows(starts, self.mesh), parallel.allgather_rows(ends, self.mesh)
            if len(starts) == 0:
                return
            mids = 0.5 * (starts + ends)
            tree = cKDTree(mids)
            k = min(self.neighbours, len(mids))
            _, idx = tree.query(self.points, k=k)
            idx = idx.reshape(len(self.points), k)
            s, e = starts[idx], ends[idx]
            d = e - s
            rel = self.points[:, None, :] - s
            t = np.clip(np.einsum("nkd,nkd->nk", rel, d) / np.maximum(np.einsum("nkd,nkd->nk", d, d), 1e-300), 0, 1)
            nearest = s + t[..., None] * d
            dist = np.sqrt(((self.points[:, None, :] - nearest) ** 2).sum(-1)).min(axis=1)
        else:
            triangles = self.triangles(values)
            # distributed mesh: the whole surface on every rank (serial: unchanged)
            triangles = parallel.allgather_rows(triangles.reshape(-1, 9), self.mesh).reshape(-1, 3, 3)
            if len(triangles) == 0:
                return
            k = min(self.neighbours, len(triangles))
            _, idx = cKDTree(triangles.mean(axis=1)).query(self.points, k=k)
            idx = idx.reshape(len(self.points), k)
            dist = point_triangle_distance(self.points[:, None, :], triangles[idx]).min(axis=1)
        phi.vec.FV().NumPy()[: len(self.points)] = np.sign(values) * dist
