"""sonarsim.testing: naive NumPy twins of every kernel (as ``numpy.testing``).

The tests compare each kernel with its twin on fresh random inputs; the benchmarks time the
twins beside the kernels. The twins are written from the equations, not from the kernels.
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach(
    __name__,
    submod_attrs={
        "beamforming": [
            "delay_and_sum",
            "delay_and_sum_focused",
            "delay_and_sum_iq",
            "delay_and_sum_iq_polyphase",
            "delay_and_sum_polyphase",
            "demodulate",
            "envelope_peaks",
            "lagrange_weights",
        ],
        "twins": [
            "analytic_echoes",
            "array_factor",
            "beam_coverage_rate",
            "beam_coverage_rate_closed_form",
            "beam_pattern",
            "eq2_beams",
            "synthesize",
            "synthesize_baseband",
            "synthesize_windowed",
            "zero_crossing_index",
            "zero_crossing_indices",
        ],
    },
)
