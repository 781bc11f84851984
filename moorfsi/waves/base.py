"""The interface every wave shares, and the broadcasting around it.

A wave is a field of (x, y, z, t): x, y horizontal (m), z up (m) with still water at
z = 0 and the seabed at z = -depth, t in s.  Subclasses implement ``_evaluate`` on flat
float arrays; the public methods broadcast their arguments against each other and return
arrays of the broadcast shape (velocity, acceleration: shape ``(..., 3)``; the velocity
gradient ``(..., 3, 3)`` with ``[..., i, j] = d u_i / d x_j``).
"""

from __future__ import annotations

import numpy as np

from moorfsi.constants import SEAWATER_DENSITY

#: Largest number of points evaluated at once (bounds temporary memory).
CHUNK = 200_000


class Wave:
    """Base class of all waves.  ``depth`` (m, ``math.inf`` for deep water) and
    ``gravity`` (m/s^2) are attributes of every wave."""

    depth: float
    gravity: float

    # -- to implement ------------------------------------------------------------------
    def _elevation(self, x, y, t):
        """Free-surface elevation (m) at flat arrays x, y, t."""
        raise NotImplementedError

    def _kinematics(self, x, y, z, t, need_gradient: bool):
        """Return (velocity (n,3), local acceleration (n,3), gradient (n,3,3) or None,
        dynamic pressure per unit density (n,), m^2/s^2) at flat arrays."""
        raise NotImplementedError

    def _velocity(self, x, y, z, t):
        """Velocity (n,3) only; override where that is cheaper than ``_kinematics``."""
        return self._kinematics(x, y, z, t, False)[0]

    # -- public API --------------------------------------------------------------------
    def elevation(self, x, y, t):
        """Free-surface elevation eta (m) above still water at (x, y) and time t."""
        x, y, t = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (x, y, t)))
        shape = x.shape
        flat = [a.ravel() for a in (x, y, t)]
        out = np.empty(x.size)
        for start in range(0, x.size, CHUNK):
            part = slice(start, start + CHUNK)
            out[part] = self._elevation(*(a[part] for a in flat))
        return out.reshape(shape)

    def velocity(self, x, y, z, t):
        """Fluid velocity (m/s), shape ``(..., 3)``."""
        return self._collect(x, y, z, t, "velocity")

    def acceleration(self, x, y, z, t, kind: str = "material"):
        """Fluid acceleration (m/s^2), shape ``(..., 3)``.

        ``kind="material"`` (default): the total derivative Du/Dt = du/dt + (u . grad) u,
        the acceleration of a fluid particle (what Morison's inertia term needs).
        ``kind="local"``: the local time derivative du/dt at the fixed point.
        """
        if kind not in ("material", "local"):
            raise ValueError(f"kind must be 'material' or 'local', got {kind!r}")
        return self._collect(x, y, z, t, kind)

    def velocity_gradient(self, x, y, z, t):
        """Velocity gradient d u_i / d x_j (1/s), shape ``(..., 3, 3)``."""
        return self._collect(x, y, z, t, "gradient")

    def dynamic_pressure(self, x, y, z, t, water_density: float = SEAWATER_DENSITY):
        """Dynamic pressure (Pa): the pressure minus the hydrostatic -rho g z, so that the
        total pressure is ``dynamic_pressure - water_density * gravity * z``."""
        return water_density * self._collect(x, y, z, t, "pressure")

    # -- helpers -----------------------------------------------------------------------
    def _collect(self, x, y, z, t, what: str):
        arrays = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (x, y, z, t)))
        shape = arrays[0].shape
        flat = [a.ravel() for a in arrays]
        n = arrays[0].size
        tail = {"velocity": (3,), "local": (3,), "material": (3,), "gradient": (3, 3),
                "pressure": ()}[what]
        out = np.empty((n,) + tail)
        need_gradient = what in ("material", "gradient")
        for start in range(0, n, CHUNK):
            part = slice(start, start + CHUNK)
            if what == "velocity":
                out[part] = self._velocity(*(a[part] for a in flat))
                continue
            velocity, local, gradient, pressure = self._kinematics(
                *(a[part] for a in flat), need_gradient)
            if what == "velocity":
                out[part] = velocity
            elif what == "local":
                out[part] = local
            elif what == "material":
                out[part] = local + np.einsum("nij,nj->ni", gradient, velocity)
            elif what == "gradient":
                out[part] = gradient
            else:
                out[part] = pressure
        return out.reshape(shape + tail)

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self._describe()})"

    def _describe(self) -> str:
        return f"depth={self.depth}"
