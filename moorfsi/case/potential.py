"""The ``[potential]`` table: the body loads of ``hydrodynamics = "potential"`` (issue 17).

The coefficients come from Capytaine on a panel mesh of ``[[potential.shapes]]``, or from
WAMIT files (``wamit = "path/prefix"`` for prefix.1, prefix.3, prefix.hst).  Shapes are in
the body frame relative to the body's reference point (like the fairleads of
``[[mooring.lines]]``), at the body's ``pose``:

- ``type = "column"``: a vertical axisymmetric column at ``centre = [x, y]`` (m), a stack of
  ``sections = [[radius, z_top, z_bottom], ...]`` (m) from the top down;
- ``type = "box"``: ``length`` (x) x ``width`` (y) x ``height`` (z) m at ``centre`` (m).

Frequencies (rad/s): ``n_frequencies`` evenly spaced from ``omega_min`` to ``omega_max``;
``panel_size`` (m) must resolve the shortest wave (about a sixth of its length or less:
checked).  ``memory`` (s): the length of the radiation memory; ``restoring``: the
hydrostatic stiffness of the case's ``[body.hydrostatics]`` ("case", default, so the
moorings and the statics are those of the CFD runs) or of the mesh ("mesh");
``[[potential.drag_members]]``: Morison drag on slender members (global axes at the pose).

With ``[[bodies]]`` (several bodies solved together, each one's motion radiating onto the
others) every shape and drag member names its body (``body = "name"``) and is in global
axes at the bodies' given poses; the bodies' own ``hydrostatics`` tables are their
restoring ("case") or the mesh's ("mesh").
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import Field, model_validator

from moorfsi.case.types import (Count, FiniteFloat, Flag, NonNegativeFloat, PositiveFloat,
                                Strict, Vector3, column_sections_error)


class ShapeSpec(Strict):
    """One ``[[potential.shapes]]`` entry: ``type = "column"`` (``sections``, ``centre =
    [x, y]``) or ``type = "box"`` (``length``, ``width``, ``height``, ``centre = [x, y, z]``).
    (One model rather than a tagged union, so an error names the key as written.)"""

    type: Literal["column", "box"]
    #: the [[bodies]] entry the shape belongs to (with [[bodies]] only)
    body: Annotated[str, Field(min_length=1)] | None = None
    sections: Annotated[list[Annotated[list[FiniteFloat], Field(min_length=3, max_length=3)]],
                        Field(min_length=1, max_length=20)] | None = None
    centre: Annotated[list[FiniteFloat], Field(min_length=2, max_length=3)] | None = None
    length: PositiveFloat | None = None
    width: PositiveFloat | None = None
    height: PositiveFloat | None = None

    @model_validator(mode="after")
    def _shape(self):
        box_keys = [k for k in ("length", "width", "height") if getattr(self, k) is not None]
        if self.type == "column":
            if self.sections is None:
                raise ValueError("a column needs sections = [[radius, z_top, z_bottom], ...] (m)")
            if box_keys:
                raise ValueError(f"a column has no {', '.join(box_keys)}; remove them")
            if self.centre is None:
                self.centre = [0.0, 0.0]
            if len(self.centre) != 2:
                raise ValueError(f"centre = {self.centre}: a column's centre is [x, y] (m)")
            problem = column_sections_error(self.sections)
            if problem:
                raise ValueError(problem)
            if self.sections[-1][2] >= 0:
                raise ValueError("the column does not reach below the still water (z = 0)")
            return self
        if self.sections is not None:
            raise ValueError("a box has no sections; remove them or use type = 'column'")
        missing = [k for k in ("length", "width", "height") if getattr(self, k) is None]
        if missing:
            raise ValueError(f"a box needs {', '.join(missing)} (m)")
        if self.centre is None:
            self.centre = [0.0, 0.0, 0.0]
        if len(self.centre) != 3:
            raise ValueError(f"centre = {self.centre}: a box's centre is [x, y, z] (m)")
        if self.centre[2] - self.height / 2 >= 0:
            raise ValueError(f"box at {self.centre}: entirely above the still water")
        return self


class DragMember(Strict):
    #: the [[bodies]] entry the member belongs to (with [[bodies]] only)
    body: Annotated[str, Field(min_length=1)] | None = None
    end_a: Vector3
    end_b: Vector3
    diameter: PositiveFloat
    cd: NonNegativeFloat = 1.0


class Potential(Strict):
    shapes: Annotated[list[ShapeSpec], Field(min_length=1)] | None = None
    wamit: Annotated[str, Field(min_length=1)] | None = None
    wamit_length: PositiveFloat = 1.0
    panel_size: PositiveFloat | None = None
    omega_min: PositiveFloat = 0.1
    omega_max: PositiveFloat = 10.0
    n_frequencies: Count(4, 2000) = 40
    memory: PositiveFloat = 20.0
    restoring: Literal["case", "mesh"] = "case"
    lid: Flag = True
    cache: Annotated[str, Field(min_length=1)] | None = None
    drag_members: list[DragMember] = Field(default_factory=list)
    drag_strip_length: PositiveFloat = 0.05
    #: which drag strips are wetted: below z = 0 ("still-water") or below the incident
    #: wave's elevation ("wave-surface": the splash zone's drag, the viscous drift force)
    drag_wetting: Literal["still-water", "wave-surface"] = "still-water"
    #: the mean (second-order) wave drift force: "far-field" (Maruo's momentum balance of
    #: the Kochin functions, moorfsi.hydro.drift), "none"; default: far-field with
    #: Capytaine, none with WAMIT files (which give no far-field data here)
    mean_drift: Literal["far-field", "none"] | None = None
    #: the slowly varying drift of waves of several components (irregular, focused):
    #: "newman", the difference-frequency force of Newman's approximation, its QTF
    #: T(w_j, w_k) = (D(w_j) + D(w_k)) / 2 from the mean drift coefficients D (its time
    #: average is the mean drift); "none" (default), the mean drift alone
    slow_drift: Literal["newman", "none"] = "none"

    @model_validator(mode="after")
    def _source(self):
        if (self.shapes is None) == (self.wamit is None):
            raise ValueError("give [[potential.shapes]] (Capytaine) or wamit = 'prefix' "
                             "(WAMIT .1/.3/.hst files), exactly one")
        if self.shapes is not None and self.panel_size is None:
            raise ValueError("[[potential.shapes]] need panel_size (m)")
        if self.wamit is not None and self.mean_drift == "far-field":
            raise ValueError("mean_drift = 'far-field' needs the Kochin functions of a "
                             "Capytaine solve ([[potential.shapes]]); with wamit = ... allowed: "
                             "mean_drift = 'none'")
        if self.slow_drift == "newman" and (self.mean_drift == "none" or self.wamit is not None):
            raise ValueError("slow_drift = 'newman' is built on the mean drift coefficients: it needs "
                             "mean_drift = 'far-field' (Capytaine, [[potential.shapes]])")
        if self.omega_max <= self.omega_min:
            raise ValueError(f"omega_max = {self.omega_max} must exceed omega_min = "
                             f"{self.omega_min} (rad/s)")
        return self

    def frequency_problems(self, gravity: float) -> list[str]:
        """The panel size against the shortest (deep-water) wavelength of the band."""
        if self.panel_size is None:
            return []
        wavelength = 2 * math.pi * gravity / self.omega_max ** 2
        if self.panel_size > wavelength / 5:
            return [f"potential.panel_size = {self.panel_size} m: too coarse for omega_max = "
                    f"{self.omega_max} rad/s (wavelength {wavelength:.4g} m); allowed: at most "
                    f"{wavelength / 5:.4g} m (5 panels per wavelength), or lower omega_max"]
        return []
