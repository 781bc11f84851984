"""Linear potential-flow hydrodynamics (issue 17): the body loads of
``hydrodynamics = "potential"``.

- :mod:`~moorfsi.hydro.geometry`: panel meshes of columns and boxes (numpy);
- :mod:`~moorfsi.hydro.coefficients`: :class:`HydroCoefficients`; Capytaine solves cached
  on disk by a hash of the mesh and the frequencies (Capytaine: the ``potential`` extra,
  imported only when a solve is needed);
- :mod:`~moorfsi.hydro.wamit`: WAMIT .1/.3/.hst files;
- :mod:`~moorfsi.hydro.cummins`: retardation function, A(inf), the radiation memory,
  linear excitation from a ``moorfsi.waves`` wave, the body force callback;
- :mod:`~moorfsi.hydro.frequency`: RAOs and natural modes (linear eigen-analysis);
- :mod:`~moorfsi.hydro.drag`: Morison drag on members.
"""

from moorfsi.hydro.coefficients import HydroCoefficients, capytaine_coefficients  # noqa: F401
from moorfsi.hydro.cummins import (LinearExcitation, PotentialFlowLoads,  # noqa: F401
                                   RadiationMemory, infinite_frequency_added_mass,
                                   retardation_function)
from moorfsi.hydro.frequency import (complex_natural_frequency, cummins_root,  # noqa: F401
                                     natural_modes, response_amplitude_operators)
from moorfsi.hydro.wamit import read_wamit, write_wamit  # noqa: F401
