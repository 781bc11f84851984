"""Fluid-structure coupling: the coupled time step (CSS) that joins the two-phase fluid,
the ALE mesh motion, the added-mass PDE and the multibody system (thesis IV)."""

from moorfsi.coupling.css import CoupledState, FluidStructureCoupling, rigid_velocity_field, wall_pose

__all__ = ["CoupledState", "FluidStructureCoupling", "rigid_velocity_field", "wall_pose"]
