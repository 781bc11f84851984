"""moorfsi: moored floating structures in waves.

Physics components are usable alone: ``moorfsi.mooring`` (catenary statics, quasi-static
systems), ``moorfsi.waves`` (wave kinematics), and later bodies, fluid and coupling.
"""

__version__ = "0.1.0"
