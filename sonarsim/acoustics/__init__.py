"""The physics and signal processing of one acquisition: the 40-element line array and its
beam pattern (eq. 3), the tone burst, absorption and noise, the array in its medium
(``Acquisition``), echo synthesis at RF and in complex baseband, delay-and-sum (RF, IQ,
CUDA), envelopes and the detectors that turn beams into triplets (theta, R*, s*)."""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach(
    __name__,
    submod_attrs={
        "absorption": ["francois_garrison"],
        "acquisition": ["Acquisition"],
        "array": ["Elements", "LineArray", "beam_pattern", "beam_pattern_derivative"],
        "baseband": ["delay_and_sum_iq", "demodulate"],
        "beamforming": ["delay_and_sum", "plane_wave_delays"],
        "detection": [
            "DETECTORS",
            "DETECTOR_TABLE",
            "Triplets",
            "analytic_signal",
            "detect",
            "envelope",
            "envelope_peaks",
        ],
        "echoes": ["sample_times", "synthesize_echoes", "synthesize_echoes_baseband"],
        "gpu": ["gpu_status"],
        "noise": ["add_gaussian_noise"],
        "pulse": ["ToneBurst"],
    },
)
