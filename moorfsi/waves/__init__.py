"""Wave theories and wave kinematics (thesis III.2; METHODS.md sections 6 and 7).

Every wave has vectorised ``elevation(x, y, t)``, ``velocity(x, y, z, t)``,
``acceleration(x, y, z, t, kind="material"|"local")``, ``velocity_gradient`` and
``dynamic_pressure(x, y, z, t, water_density=SEAWATER_DENSITY)`` (1025 kg/m^3, from
``moorfsi.constants``); z = 0 at still water, the seabed at z = -depth (``math.inf`` for
deep water); SI units.
"""

from moorfsi.waves.base import Wave  # noqa: F401
from moorfsi.waves.dispersion import (  # noqa: F401
    angular_frequency,
    fenton_breaking_height,
    linear_wavelength,
    miche_breaking_height,
    wavenumber,
)
from moorfsi.waves.linear import Airy, LinearWaveSum  # noqa: F401
from moorfsi.waves.fenton import Fenton, FentonConvergenceError  # noqa: F401
from moorfsi.waves.irregular import (  # noqa: F401
    Focused,
    Irregular,
    TimeSeriesWave,
    component_frequencies,
)
from moorfsi.waves.ramp import Ramp, ramp_factor  # noqa: F401
from moorfsi.waves.relaxation import (  # noqa: F401
    RelaxationZone,
    blending_function,
    default_relaxation_strength,
    relaxation_acceleration,
    tank_zones,
    zone_length,
)
from moorfsi.waves.spectra import JONSWAP, PiersonMoskowitz, Spectrum, goda_beta  # noqa: F401
