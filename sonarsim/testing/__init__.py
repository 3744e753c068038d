"""sonarsim.testing: naive NumPy twins of every kernel (as ``numpy.testing``).

The tests compare each kernel with its twin on fresh random inputs; the benchmarks time the
twins beside the kernels. The twins are written from the equations, not from the kernels.
"""

from sonarsim.testing.beamforming import (
    delay_and_sum,
    delay_and_sum_focused,
    delay_and_sum_iq,
    delay_and_sum_iq_polyphase,
    delay_and_sum_polyphase,
    demodulate,
    envelope_peaks,
    lagrange_weights,
)
from sonarsim.testing.twins import (
    analytic_echoes,
    array_factor,
    beam_coverage_rate,
    beam_coverage_rate_closed_form,
    beam_pattern,
    eq2_beams,
    synthesize,
    synthesize_baseband,
    synthesize_windowed,
    zero_crossing_index,
    zero_crossing_indices,
)

__all__ = [
    "analytic_echoes",
    "array_factor",
    "beam_coverage_rate",
    "beam_coverage_rate_closed_form",
    "beam_pattern",
    "delay_and_sum",
    "delay_and_sum_focused",
    "delay_and_sum_iq",
    "delay_and_sum_iq_polyphase",
    "delay_and_sum_polyphase",
    "demodulate",
    "envelope_peaks",
    "eq2_beams",
    "lagrange_weights",
    "synthesize",
    "synthesize_baseband",
    "synthesize_windowed",
    "zero_crossing_index",
    "zero_crossing_indices",
]
