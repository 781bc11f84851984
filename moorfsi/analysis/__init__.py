"""Signal analysis for records of time series: harmonics, zero crossings, extrema and
damping, wave heights, incident/reflected wave separation, correlation.

A bottom-layer package: it imports numpy only (nothing else of moorfsi), so that the
validations, the examples and users share one implementation of each measure.

Conventions: times in s; a signal carries its own unit (m, N, rad, Pa) and the results
carry the signal's unit unless stated; a regular wave is written with complex amplitudes
as eta(x, t) = Re[(a_I e^{i k x} + a_R e^{-i k x}) e^{-i omega t}] (incident along +x), and
a first harmonic A as y(t) ~ mean + Re(A e^{-i omega t}) = mean + |A| cos(omega t - arg A).
"""

from moorfsi.analysis.comparison import correlation, correlation_error
from moorfsi.analysis.crossings import (damping_ratio, extrema, log_increment_per_swing,
                                        logarithmic_decrement, mean_period, peaks,
                                        swing_amplitudes, troughs, zero_crossing_heights,
                                        zero_crossings)
from moorfsi.analysis.harmonics import Harmonic, analysis_window, first_harmonic
from moorfsi.analysis.reflection import (least_squares_reflection, reflection_coefficient,
                                         two_gauge_reflection)

__all__ = ["Harmonic", "analysis_window", "correlation", "correlation_error", "damping_ratio",
           "extrema", "first_harmonic", "least_squares_reflection", "log_increment_per_swing",
           "logarithmic_decrement", "mean_period", "peaks", "reflection_coefficient",
           "swing_amplitudes", "troughs", "two_gauge_reflection", "zero_crossing_heights",
           "zero_crossings"]
