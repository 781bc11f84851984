"""ALE mesh motion by linear elastostatics (thesis IV.3.2.1, METHODS 17).

The fluid mesh follows the bodies: the displacement h of the mesh nodes solves

    div sigma_E(h) = 0,   sigma_E = lambda tr(eps) I + 2 mu eps,   eps = (grad h + grad h^T)/2,
    lambda = nu E / ((1 + nu)(1 - 2 nu)),  mu = E / (2 (1 + nu)),  nu = 0.3,
    E = 1 / (element volume)                                            (IV.40-43),

so small elements are stiff and large ones take up the motion; on a body's wall h is the
rigid motion of the body (IV.44), on fixed walls h = 0, on sliding walls only the normal
component is zero (axis-aligned walls: ``sliding`` names them per axis).

Two ways to accumulate it:
- ``"updated"`` (the thesis): each step solves for the increment on the current mesh, with
  the current element volumes and the wall's rigid increment R_{n+1} R_n^T (x_n - r_n) +
  r_{n+1} - x_n; the mesh is path dependent, and long multi-DOF runs can tangle;
- ``"total"`` (beyond the thesis, METHODS 17's remedy): each step solves on the initial mesh
  for the whole displacement R (X - r_0) + r - X of the wall, so the mesh is a function of
  the bodies' present poses only: a body that comes back gives back the initial mesh.

The displacement is a vector P1 field (straight-sided elements) used as the mesh's
deformation (``mesh.SetDeformation``): every form, integral and probe then lives on the
moved mesh.  ``move`` returns the mesh velocity w = (h_{n+1} - h_n)/dt (m/s), which the
fluid's convection and level-set transport take as u - w (IV.39).

Poses are plain arrays (the fluid package never imports ``bodies``): for each moving wall a
rotation matrix R (3x3, or 2x2 in the x-z plane) and the position r of its reference point,
both relative to the wall's position when the mesh was made (R = I, r = r_0 there).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np
import ngsolve
from ngsolve import BND, CF, InnerProduct, Sym, div, dx, grad

from moorfsi.fluid import mesh_quality, parallel

MODES = ("total", "updated")


@dataclass(frozen=True)
class WallPose:
    """The pose of a moving wall: ``rotation`` (2x2 in the x-z plane, or 3x3), and the
    position ``reference_point`` (m) of its reference point; the initial pose is (I, r_0)."""

    rotation: np.ndarray
    reference_point: np.ndarray

    @staticmethod
    def planar(angle: float, reference_point) -> "WallPose":
        """A 2D pose from the pitch angle (rad, about +y: x turns towards -z) and the
        position (x, z) of the reference point."""
        c, s = np.cos(angle), np.sin(angle)
        # pitch about +y maps (x, z) to (c x + s z, -s x + c z)
        return WallPose(np.array([[c, s], [-s, c]]), np.asarray(reference_point, float))


def _rigid_map(rotation: np.ndarray, old_point, new_point, dim: int):
    """x -> R (x - old_point) + new_point - x, a vector CoefficientFunction (m)."""
    coords = [ngsolve.x, ngsolve.y, ngsolve.z][:dim]
    relative = [coords[i] - float(old_point[i]) for i in range(dim)]
    return CF(tuple(sum(float(rotation[i, j]) * relative[j] for j in range(dim))
                    + float(new_point[i]) - coords[i] for i in range(dim)))


class MeshMotion:
    """Elastostatic mesh motion for the walls ``moving_walls`` of ``mesh``.

    moving_walls: {boundary name: initial reference point (m)}; fixed: boundary names
    (``|``-separated) held at h = 0; sliding: {axis index: boundary names} whose normal is
    that axis (h_axis = 0 there, the other components free), e.g. {0: "left|right",
    1: "bottom"}; mode: "total" or "updated"; poisson_ratio: nu (0.3, the thesis).
    """

    def __init__(self, mesh: ngsolve.Mesh, moving_walls: dict[str, Sequence[float]],
                 fixed: str = "", sliding: dict[int, str] | None = None,
                 mode: str = "total", poisson_ratio: float = 0.3):
        if mode not in MODES:
            raise ValueError(f"mesh motion mode must be one of {MODES}, got {mode!r}")
        if not 0 <= poisson_ratio < 0.5:
            raise ValueError(f"poisson_ratio must be in [0, 0.5), got {poisson_ratio!r}")
        names = set(mesh.GetBoundaries())
        sliding = sliding or {}
        listed = [*moving_walls, *filter(None, fixed.split("|"))]
        for boundaries in sliding.values():
            listed += boundaries.split("|")
        for name in listed:
            if name not in names:
                raise ValueError(f"mesh motion: {name!r} is not a boundary of the mesh "
                                 f"(boundaries: {sorted(names)})")
        self.mesh, self.dim, self.mode, self.nu = mesh, mesh.dim, mode, poisson_ratio
        self.walls = {name: np.asarray(point, float) for name, point in moving_walls.items()}
        clamped = "|".join([*self.walls, *filter(None, fixed.split("|"))])
        per_axis = {f"dirichlet{'xyz'[axis]}": "|".join(filter(None, [clamped, sliding.get(axis, "")]))
                    for axis in range(self.dim)}
        self.space = ngsolve.VectorH1(mesh, order=1, **per_axis)
        self.deformation = ngsolve.GridFunction(self.space, "mesh_displacement")
        self.mesh_velocity = ngsolve.GridFunction(self.space, "mesh_velocity")
        self._poses = {name: WallPose(np.eye(self.dim), point) for name, point in self.walls.items()}
        self.steps_taken = 0
        self._total_solver = None     # total ALE: (form, factorisation) on the initial mesh

    # --- geometry -------------------------------------------------------------------
    def vertex_coordinates(self) -> np.ndarray:
        """The present vertex positions (n_vertices, dim), m."""
        return mesh_quality.mesh_vertices(self.mesh, self.deformation)[0]

    def element_vertices(self) -> tuple[np.ndarray, np.ndarray]:
        """Vertex coordinates per element, present and initial: two (n_elements, dim + 1,
        dim) arrays, for the quality metrics (moorfsi.fluid.mesh_quality, IV.62-68)."""
        return (mesh_quality.element_vertices(self.mesh, self.deformation),
                mesh_quality.element_vertices(self.mesh))

    def quality(self) -> dict[str, float]:
        """The worst element of the present mesh against the initial one: min det J/det J_0,
        the largest inverse mean ratio q_IMR (1 = undistorted), inverted elements."""
        present, initial = self.element_vertices()
        ratios = mesh_quality.jacobian_determinants(present) / mesh_quality.jacobian_determinants(initial)
        # under MPI over all ranks' elements (rank 0 holds none)
        return {"min_volume_ratio": parallel.global_min(ratios.min(initial=np.inf), self.mesh),
                "max_inverse_mean_ratio": parallel.global_max(
                    np.max(mesh_quality.inverse_mean_ratio(present, initial), initial=-np.inf), self.mesh),
                "inverted_elements": int(parallel.global_sum(mesh_quality.count_inverted(present, initial),
                                                             self.mesh))}

    # --- the solve ------------------------------------------------------------------
    def _stiffness_form(self):
        """The elastostatics form with E = 1/(element volume) on the present mesh."""
        volumes = ngsolve.GridFunction(ngsolve.L2(self.mesh, order=0))
        volumes.vec.FV().NumPy()[:] = ngsolve.Integrate(CF(1.0), self.mesh, element_wise=True).NumPy()
        young = 1.0 / volumes
        lam = self.nu * young / ((1 + self.nu) * (1 - 2 * self.nu))
        shear = young / (2 * (1 + self.nu))
        h, v = self.space.TnT()
        strain_h, strain_v = Sym(grad(h)), Sym(grad(v))
        form = ngsolve.BilinearForm(self.space, symmetric=True)
        form += (2 * shear * InnerProduct(strain_h, strain_v) + lam * div(h) * div(v)) * dx
        form.Assemble()
        return form

    def move(self, poses: dict[str, WallPose], time_step: float | None = None) -> ngsolve.GridFunction:
        """Move the mesh so each wall in ``poses`` has its new pose; returns the mesh
        velocity (m/s) over ``time_step`` (s), zero if none is given."""
        unknown = set(poses) - set(self.walls)
        if unknown:
            raise ValueError(f"mesh motion: no moving wall named {sorted(unknown)} "
                             f"(moving walls: {sorted(self.walls)})")
        previous = self.deformation.vec.CreateVector()
        previous.data = self.deformation.vec
        solution = ngsolve.GridFunction(self.space)
        if self.mode == "total":
            self.mesh.UnsetDeformation()
        else:
            self.mesh.SetDeformation(self.deformation)
        # every wall's displacement in one Set (a Set on one boundary zeroes all other
        # dofs): total, from the initial mesh to the wall's pose (walls not in ``poses``
        # stay at their last pose); updated, the increment (zero for walls not in ``poses``)
        displacements = {}
        for name in self.walls:
            if self.mode == "total":
                pose = poses.get(name, self._poses[name])
                displacements[name] = _rigid_map(pose.rotation, self.walls[name], pose.reference_point,
                                                 self.dim)
            elif name in poses:
                old, pose = self._poses[name], poses[name]
                displacements[name] = _rigid_map(pose.rotation @ old.rotation.T, old.reference_point,
                                                 pose.reference_point, self.dim)
        if displacements:
            zero = ngsolve.CF((0.0,) * self.dim)
            solution.Set(self.mesh.BoundaryCF(displacements, default=zero), BND,
                         definedon=self.mesh.Boundaries("|".join(displacements)))
        # total ALE solves on the initial mesh every step: one assembly and factorisation
        if self.mode == "updated" or self._total_solver is None:
            form = self._stiffness_form()
            # under MPI, total ALE factorises once (on rank 0) and reuses it every step
            inverse = parallel.inverse(form, self.space, serial="sparsecholesky",
                                       parallel="masterinverse" if self.mode == "total" else None)
            if self.mode == "total":
                self._total_solver = (form, inverse)
        else:
            form, inverse = self._total_solver
        residual = solution.vec.CreateVector()
        residual.data = -form.mat * solution.vec
        solution.vec.data += inverse * residual
        if self.mode == "total":
            self.deformation.vec.data = solution.vec
        else:
            self.deformation.vec.data += solution.vec
        self.mesh.SetDeformation(self.deformation)
        self._poses.update(poses)
        self.steps_taken += 1
        if time_step:
            self.mesh_velocity.vec.data = (1.0 / time_step) * (self.deformation.vec - previous)
        else:
            self.mesh_velocity.vec[:] = 0.0
        return self.mesh_velocity

    def reset(self) -> None:
        """Back to the initial mesh."""
        self.mesh.UnsetDeformation()
        self.deformation.vec[:] = 0.0
        self.mesh_velocity.vec[:] = 0.0
        self._poses = {name: WallPose(np.eye(self.dim), point) for name, point in self.walls.items()}

    # --- checkpoints ----------------------------------------------------------------
    def snapshot(self) -> dict:
        return {"deformation": self.deformation.vec.FV().NumPy().copy(),
                "mesh_velocity": self.mesh_velocity.vec.FV().NumPy().copy(),
                "rotations": {n: p.rotation.copy() for n, p in self._poses.items()},
                "points": {n: p.reference_point.copy() for n, p in self._poses.items()}}

    def restore(self, state: dict) -> None:
        self.deformation.vec.FV().NumPy()[:] = state["deformation"]
        self.mesh_velocity.vec.FV().NumPy()[:] = state["mesh_velocity"]
        self._poses = {n: WallPose(np.asarray(state["rotations"][n]), np.asarray(state["points"][n]))
                       for n in self.walls}
        self.mesh.SetDeformation(self.deformation)

