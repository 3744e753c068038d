"""RF element signals to complex baseband, and delay-and-sum with phase-corrected delays.

Demodulation mixes each element's signal with e^{-i omega t}, low-pass filters it (a Kaiser-
windowed FIR whose pass band holds the pulse's band, cut-off at the decimated Nyquist rate)
and keeps every D-th sample. The complex envelope then needs far fewer samples than the RF
carrier: at 5 MHz RF and D = 10 the beams have 10x fewer samples, and the envelope is |b|,
with no Hilbert transform.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike
from scipy.signal import firwin

from sonarsim._kernels.baseband import delay_and_sum_baseband as _lagrange_kernel
from sonarsim._kernels.baseband import demodulate as _demodulate_kernel
from sonarsim._kernels.das_baseband_polyphase import GROUP as BASEBAND_GROUP
from sonarsim._kernels.das_baseband_polyphase import (
    delay_and_sum_baseband_polyphase as _polyphase_kernel,
)
from sonarsim.acoustics.array import element_layout
from sonarsim.acoustics.beamforming import (
    DEFAULT_TAPS,
    DEFAULT_UPSAMPLING,
    POLYPHASE_BLOCK,
    checked_beam_arguments,
    plane_wave_delays,
)
from sonarsim.errors import SonarsimInputError

if TYPE_CHECKING:
    from sonarsim.acoustics.acquisition import Acquisition
    from sonarsim.acoustics.array import Elements, LineArray

BASEBAND_TAPS = 4  # Lagrange points of interpolation="lagrange" for the oversampled envelope


def lowpass_taps(sample_rate, decimation, *, n_taps=None):
    """An odd, Kaiser-windowed low-pass FIR with cut-off at 0.8 x the decimated Nyquist rate
    (gain 2, so that the complex envelope of a real tone of amplitude A has modulus A)."""
    cutoff = 0.8 * 0.5 * sample_rate / decimation
    n_taps = n_taps or (8 * decimation + 1)
    return 2.0 * firwin(n_taps, cutoff, window=("kaiser", 8.0), fs=sample_rate)


def demodulate(
    signals: ArrayLike,
    *,
    sample_rate: float,
    carrier: float,
    decimation: int = 10,
    start_time: float = 0.0,
) -> np.ndarray:
    """Complex baseband of real element signals.

    Parameters
    ----------
    signals : array_like, shape (n_elements, n_samples)
        Real element signals.
    sample_rate : float
        Sample rate of ``signals``, Hz.
    carrier : float
        The mixing frequency, Hz.
    decimation : int, default 10
        D: keep every D-th sample (an integer in [1, 1000]).
    start_time : float, default 0.0
        Time of sample 0, s (the mixing phase is referred to t = 0).

    Returns
    -------
    ndarray, shape (n_elements, ceil(n_samples / D))
        The complex baseband, complex128, at sample_rate / D.
    """
    signals = np.ascontiguousarray(signals, dtype=np.float64)
    if signals.ndim != 2:
        raise SonarsimInputError(f"signals must be 2-D, got shape {signals.shape}")
    if not (isinstance(decimation, int) and 1 <= decimation <= 1000):
        raise SonarsimInputError(f"decimation = {decimation!r}: must be an integer in [1, 1000]")
    taps = lowpass_taps(sample_rate, decimation)
    out = np.empty((signals.shape[0], -(-signals.shape[1] // decimation)), dtype=np.complex128)
    mixer = carrier_mixer(signals.shape[1], sample_rate, carrier, start_time)
    _demodulate_kernel(signals, taps, decimation, mixer.real.copy(), mixer.imag.copy(), out)
    return out


MIXER_ROW = 1024  # samples per row of the mixer's outer product


def carrier_mixer(n_samples, sample_rate, carrier, start_time):
    """e^{-i omega (t0 + n / fs)}, n = 0..N-1, as the outer product of the row starts'
    phasors and one row's: N/1024 + 1024 complex exponentials instead of N (rounding only)."""
    omega = 2 * math.pi * carrier
    rows = -(-n_samples // MIXER_ROW)
    start = np.exp(-1j * omega * (start_time + np.arange(rows) * MIXER_ROW / sample_rate))
    within = np.exp(-1j * omega * np.arange(MIXER_ROW) / sample_rate)
    return (start[:, None] * within[None, :]).ravel()[:n_samples]


def delay_and_sum_iq(
    iq: ArrayLike,
    *,
    sample_rate: float,
    angles: ArrayLike,
    array: LineArray | Acquisition | Elements | None = None,
    element_x: ArrayLike | None = None,
    sound_speed: float | None = None,
    carrier: float | None = None,
    weights: ArrayLike | None = None,
    n_taps: int | None = None,
    interpolation: str = "polyphase",
    upsampling: int = DEFAULT_UPSAMPLING,
) -> np.ndarray:
    """Beams from complex-baseband element signals.

    b(t, theta) = sum_l w_l e^{i omega tau_l(theta)} q_l(t + tau_l(theta)).

    Parameters
    ----------
    iq : array_like, shape (n_elements, n_samples)
        Complex element signals, at ``sample_rate``.
    sample_rate : float
        Sample rate of ``iq``, Hz.
    angles : array_like, shape (n_angles,)
        Steering angles, rad, in [-pi/2, pi/2].
    array : LineArray, Acquisition, Elements or None
        The elements, their medium and the carrier; or, for any other layout, None and
        ``element_x``, ``sound_speed`` and ``carrier``.
    element_x : array_like, shape (n_elements,), or None
        Element positions, m, where no ``array`` is given.
    sound_speed : float or None
        Sound speed, m/s, where no ``array`` is given.
    carrier : float or None
        The frequency the signals were demodulated with, Hz (default: the array's; it may
        not differ from it).
    weights : array_like, shape (n_elements,), or None
        Element weights, dimensionless, or None (unitary).
    n_taps : int or None
        Lagrange points, an even integer, 2..16 (None, the default: 6 for "polyphase", 4
        for "lagrange").
    interpolation : {"polyphase", "lagrange"}, default "polyphase"
        "polyphase" (each element's real and imaginary parts interpolated once onto
        ``upsampling`` sub-sample phases, then 2 complex linear taps per beam: 4.4x faster
        on the suite's ping) or "lagrange" (n_taps-point complex Lagrange per beam and
        element).
    upsampling : int, default 8
        Sub-sample phases of the polyphase bank, 2..64 (DEFAULT_UPSAMPLING).

    Returns
    -------
    ndarray, shape (n_angles, n_samples)
        The beams, complex128; the envelope is their modulus.
    """
    iq = np.ascontiguousarray(iq, dtype=np.complex128)
    element_x, sound_speed, frequency = element_layout(array, element_x, sound_speed)
    if frequency is not None:
        if carrier is not None and carrier != frequency:
            raise SonarsimInputError(
                f"carrier = {carrier!r} Hz differs from the array's frequency {frequency:g} Hz"
            )
        carrier = frequency
    if carrier is None:
        raise SonarsimInputError(
            "carrier is missing: the frequency the signals were demodulated with (Hz)"
        )
    element_x = np.ascontiguousarray(element_x, dtype=np.float64)
    if iq.ndim != 2 or element_x.shape != (iq.shape[0],):
        raise SonarsimInputError(
            f"iq must have shape (n_elements, n_samples) with n_elements = {element_x.shape}"
        )
    if not np.all(np.isfinite(iq)):
        raise SonarsimInputError("iq contains NaN or infinite values")
    if n_taps is None:
        n_taps = BASEBAND_TAPS if interpolation == "lagrange" else DEFAULT_TAPS
    angles, weights = checked_beam_arguments(
        iq.shape[0],
        angles=angles,
        weights=weights,
        positive={"sample_rate": sample_rate, "sound_speed": sound_speed, "carrier": carrier},
        n_taps=n_taps,
        interpolation=interpolation,
        upsampling=upsampling,
    )
    tau = plane_wave_delays(element_x, angles, sound_speed)
    phases = np.exp(2j * math.pi * carrier * tau)
    delays = np.ascontiguousarray(tau * sample_rate)
    out = np.zeros((angles.shape[0], iq.shape[1]), dtype=np.complex128)
    if interpolation == "polyphase":
        _polyphase_kernel(
            np.ascontiguousarray(iq.real),
            np.ascontiguousarray(iq.imag),
            delays,
            np.ascontiguousarray(phases.real),
            np.ascontiguousarray(phases.imag),
            weights,
            n_taps,
            upsampling,
            POLYPHASE_BLOCK,
            BASEBAND_GROUP,
            out,
        )
    else:
        _lagrange_kernel(iq, delays, phases, weights, n_taps, out)
    return out
