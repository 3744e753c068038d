"""Envelope and peak of real RF beams in one pass, without a full-length FFT Hilbert transform.

The envelope of b(t) = A(t) cos(omega t + phi(t)) is |b(t)| = 2 |h * (b e^{-i omega t})|, h a
low-pass FIR of gain 1 that passes the pulse's band and stops the mixing image at 2 omega.
It is evaluated only every D-th sample (the envelope is band-limited, D samples are a small
fraction of the pulse) by the polyphase demodulator's pieces (``baseband._split_phases``,
``filtered_chunk``: the mixed beam cut once into its D phases, every tap a multiply-add over
contiguous outputs), the coarse maximum is found, and the exact full-rate maximum is taken
within D samples of it: about (N / D + 2 D) K multiply-adds per beam instead of an FFT pair
of length N.
"""

import math

import numpy as np
from numba import njit, prange

from sonarsim._kernels._jit import STREAMING_JIT_OPTIONS
from sonarsim._kernels.baseband import DEMODULATION_CHUNK, _split_phases, filtered_chunk


@njit(**STREAMING_JIT_OPTIONS)
def _modulus_at(phase_re, phase_im, taps, start, decimation):
    """2 |sum_k h[k] y[start + k - c]| of the mixed beam y cut into phases,
    y[s D + r - c] = phase[r, s]."""
    acc_re = 0.0
    acc_im = 0.0
    for k in range(taps.shape[0]):
        s, r = divmod(start + k, decimation)
        acc_re += taps[k] * phase_re[r, s]
        acc_im += taps[k] * phase_im[r, s]
    return 2.0 * math.sqrt(acc_re * acc_re + acc_im * acc_im)


@njit(parallel=True, **STREAMING_JIT_OPTIONS)
def envelope_peaks(beams, taps, decimation, mixer_re, mixer_im, envelope, peak_index, peak_value):
    """beams (A, N) real; taps (K,) odd, gain 1; mixer = e^{-i omega t_n} (N,).

    envelope (A, M), M = ceil(N / D): the envelope at samples 0, D, 2D, ...;
    peak_index (A,) int64 and peak_value (A,): the full-rate sample of the envelope's maximum
    (searched within D samples of the coarse maximum) and its value."""
    n_beams, n_samples = beams.shape
    n_taps = taps.shape[0]
    centre = (n_taps - 1) // 2
    n_coarse = envelope.shape[1]
    # samples per phase: the coarse outputs, the taps' reach and the fine search's
    length = n_coarse + (n_taps + decimation - 1) // decimation + 2
    for a in prange(n_beams):
        phase_re = np.empty((decimation, length))
        phase_im = np.empty((decimation, length))
        _split_phases(beams[a], mixer_re, mixer_im, decimation, centre, phase_re, phase_im)
        acc_re = np.empty(DEMODULATION_CHUNK)
        acc_im = np.empty(DEMODULATION_CHUNK)
        best = 0
        for m0 in range(0, n_coarse, DEMODULATION_CHUNK):
            width = min(DEMODULATION_CHUNK, n_coarse - m0)
            target_re, target_im = filtered_chunk(
                taps, decimation, phase_re, phase_im, m0, width, acc_re, acc_im
            )
            for m in range(width):
                value = 2.0 * math.sqrt(target_re[m] * target_re[m] + target_im[m] * target_im[m])
                envelope[a, m0 + m] = value
                if value > envelope[a, best]:
                    best = m0 + m
        first = max(0, best * decimation - decimation)
        last = min(n_samples, best * decimation + decimation + 1)
        peak_index[a] = first
        peak_value[a] = -1.0
        for n in range(first, last):
            value = _modulus_at(phase_re, phase_im, taps, n, decimation)
            if value > peak_value[a]:
                peak_value[a] = value
                peak_index[a] = n
