"""RF element signals to complex baseband, and delay-and-sum with phase-corrected delays.

Demodulation mixes each element's signal with e^{-i omega t}, low-pass filters it (a Kaiser-
windowed FIR whose pass band holds the pulse's band, cut-off at the decimated Nyquist rate)
and keeps every D-th sample. The complex envelope then needs far fewer samples than the RF
carrier: at 5 MHz RF and D = 10 the beams have 10x fewer samples, and the envelope is |b|,
with no Hilbert transform.
"""

import math

import numpy as np
from scipy.signal import firwin

from ._kernels.baseband import delay_and_sum_baseband as _das_kernel
from ._kernels.baseband import demodulate as _demodulate_kernel
from .beamforming import plane_wave_delays
from .errors import SonarsimInputError

BASEBAND_TAPS = 4  # Lagrange points for the oversampled envelope


def lowpass_taps(sample_rate, decimation, *, n_taps=None):
    """An odd, Kaiser-windowed low-pass FIR with cut-off at 0.8 x the decimated Nyquist rate
    (gain 2, so that the complex envelope of a real tone of amplitude A has modulus A)."""
    cutoff = 0.8 * 0.5 * sample_rate / decimation
    n_taps = n_taps or (8 * decimation + 1)
    return 2.0 * firwin(n_taps, cutoff, window=("kaiser", 8.0), fs=sample_rate)


def demodulate(signals, *, sample_rate, carrier, decimation=10, start_time=0.0):
    """Complex baseband of real element signals.

    Parameters
    ----------
    signals : ndarray, shape (n_elements, n_samples), real
    sample_rate : float, Hz
    carrier : float, Hz, the mixing frequency
    decimation : int, keep every D-th sample
    start_time : float, s, time of sample 0 (the mixing phase is referred to t = 0)

    Returns
    -------
    ndarray, shape (n_elements, ceil(n_samples / D)), complex128, at sample_rate / D
    """
    signals = np.ascontiguousarray(signals, dtype=np.float64)
    if signals.ndim != 2:
        raise SonarsimInputError(f"signals must be 2-D, got shape {signals.shape}")
    if not (isinstance(decimation, int) and 1 <= decimation <= 1000):
        raise SonarsimInputError(f"decimation = {decimation!r}: must be an integer in [1, 1000]")
    taps = lowpass_taps(sample_rate, decimation)
    out = np.empty((signals.shape[0], -(-signals.shape[1] // decimation)), dtype=np.complex128)
    phase = 2 * math.pi * carrier * (start_time + np.arange(signals.shape[1]) / sample_rate)
    _demodulate_kernel(signals, taps, decimation, np.cos(phase), -np.sin(phase), out)
    return out


def delay_and_sum_iq(
    iq, *, sample_rate, element_x, angles, sound_speed, carrier, weights=None, n_taps=BASEBAND_TAPS
):
    """Beams from complex-baseband element signals: b(t, theta) =
    sum_l w_l e^{i omega tau_l(theta)} q_l(t + tau_l(theta)).

    Parameters
    ----------
    iq : ndarray, shape (n_elements, n_samples), complex, at ``sample_rate`` (Hz)
    element_x : ndarray, shape (n_elements,), m; angles : ndarray, rad
    carrier : float, Hz, the frequency the signals were demodulated with

    Returns
    -------
    ndarray, shape (n_angles, n_samples), complex128; the envelope is its modulus
    """
    iq = np.ascontiguousarray(iq, dtype=np.complex128)
    element_x = np.ascontiguousarray(element_x, dtype=np.float64)
    if iq.ndim != 2 or element_x.shape != (iq.shape[0],):
        raise SonarsimInputError(
            f"iq must have shape (n_elements, n_samples) with n_elements = {element_x.shape}"
        )
    angles = np.ascontiguousarray(np.atleast_1d(angles), dtype=np.float64)
    weights = np.ones(iq.shape[0]) if weights is None else np.asarray(weights, dtype=np.float64)
    tau = plane_wave_delays(element_x, angles, sound_speed)
    phases = np.exp(2j * math.pi * carrier * tau)
    out = np.zeros((angles.shape[0], iq.shape[1]), dtype=np.complex128)
    _das_kernel(iq, np.ascontiguousarray(tau * sample_rate), phases, weights, n_taps, out)
    return out
