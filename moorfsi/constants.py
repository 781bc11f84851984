"""Physical constants and the package's default material values (SI units).

One place for every default a model falls back on; modules import these names instead of
writing the numbers.  Which default a model uses is a choice of that model (sea water for
the mooring and case defaults, the thesis's tank water for the two-phase solver); the
choice is made by naming the constant, so it is visible and greppable.
"""

from __future__ import annotations

#: m/s^2, gravitational acceleration used throughout the thesis and the package.
GRAVITY = 9.81
#: m/s^2, standard gravity (ISO 80000-3, CGPM 1901); MoorDyn's default ``g``, used when
#: a MoorDyn input file does not set it.
STANDARD_GRAVITY = 9.80665

#: kg/m^3, sea water (OC4-DeepCwind definition, MoorDyn's default ``WtrDnsty``).
SEAWATER_DENSITY = 1025.0
#: kg/m^3, fresh water at 20 C: the thesis's tank water (Table V.2).
FRESH_WATER_DENSITY = 998.2
#: kg/m^3, the round value of the thesis's single-phase body benchmarks (V.3.2 added
#: mass, V.4 boxes and cylinders) and of the mooring-damping experiment (V.5.3); the
#: default of the body hydrostatics models.
ROUND_WATER_DENSITY = 1000.0
#: kg/m^3, air at 20 C (thesis Table V.2).
AIR_DENSITY = 1.205

#: m^2/s, kinematic viscosity of fresh water at 20 C (thesis Table V.2).
WATER_KINEMATIC_VISCOSITY = 1.004e-6
#: m^2/s, kinematic viscosity of air at 20 C (thesis Table V.2).
AIR_KINEMATIC_VISCOSITY = 1.5e-5
