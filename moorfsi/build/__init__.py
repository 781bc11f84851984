"""One place that turns a validated case (``moorfsi.case``) into physics objects.

``moorfsi.case`` is pure schema; everything a run, a validation or a user needs from a
case file is built here and only here:

- :func:`build_wave` (``[waves]``), :func:`build_fluid_solver` (``[fluid]``: mesh, zones,
  wave maker, TwoPhaseSolver with its initial state), :func:`build_coupling` (``[fluid]``
  with ``[[fluid.bodies]]``: the ALE mesh, the bodies and the CSS coupling);
- :func:`system_from_case` (quasi-static mooring system and linear hydrostatics),
  :func:`build_cable` (the ANCF cable of one line), :func:`body_pose_function` (prescribed
  body motion of ``[dynamics]``);
- :func:`build_moored_body` (the free ``[body]`` and its lines as one multibody system),
  :func:`build_multibody` (the ``[[bodies]]`` with joints, springs, dampers and lines).
"""

from moorfsi.build.bodies import MultibodyModel, build_moored_body, build_multibody  # noqa: F401
from moorfsi.build.fluid import build_coupling  # noqa: F401
from moorfsi.build.fluid import build_solver as build_fluid_solver  # noqa: F401
from moorfsi.build.mooring import (body_pose_function, build_cable,  # noqa: F401
                                   seabed_contact_period, system_from_case)
from moorfsi.build.waves import WaveInputError, build_wave  # noqa: F401
