"""Envelope and peak of real RF beams in one pass, without a full-length FFT Hilbert transform.

The envelope of b(t) = A(t) cos(omega t + phi(t)) is |b(t)| = 2 |h * (b e^{-i omega t})|, h a
low-pass FIR of gain 1 that passes the pulse's band and stops the mixing image at 2 omega.
It is evaluated only every D-th sample (the envelope is band-limited, D samples are a small
fraction of the pulse), the coarse maximum is found, and the exact full-rate maximum is taken
within D samples of it: about (N / D + 2 D) K multiply-adds per beam instead of an FFT pair
of length N.
"""

import math

import numpy as np
from numba import njit, prange

from ._jit import JIT_OPTIONS


@njit(**JIT_OPTIONS)
def _modulus_at(mixed_re, mixed_im, taps, start):
    """|sum_k h[k] x[start + k]| of the mixed (zero-padded) beam."""
    acc_re = 0.0
    acc_im = 0.0
    for k in range(taps.shape[0]):
        acc_re += taps[k] * mixed_re[start + k]
        acc_im += taps[k] * mixed_im[start + k]
    return 2.0 * math.sqrt(acc_re * acc_re + acc_im * acc_im)


@njit(parallel=True, **JIT_OPTIONS)
def envelope_peaks(beams, taps, decimation, mixer_re, mixer_im, envelope, peak_index, peak_value):
    """beams (A, N) real; taps (K,) odd, gain 1; mixer = e^{-i omega t_n} (N,).

    envelope (A, M), M = ceil(N / D): the envelope at samples 0, D, 2D, ...;
    peak_index (A,) int64 and peak_value (A,): the full-rate sample of the envelope's maximum
    (searched within D samples of the coarse maximum) and its value."""
    n_beams, n_samples = beams.shape
    n_taps = taps.shape[0]
    centre = (n_taps - 1) // 2
    n_coarse = envelope.shape[1]
    for a in prange(n_beams):
        # the beam mixed to baseband, zero-padded by the filter's half length on both sides
        mixed_re = np.zeros(n_samples + n_taps)
        mixed_im = np.zeros(n_samples + n_taps)
        row = beams[a]
        for n in range(n_samples):
            mixed_re[n + centre] = row[n] * mixer_re[n]
            mixed_im[n + centre] = row[n] * mixer_im[n]
        best = 0
        for m in range(n_coarse):
            value = _modulus_at(mixed_re, mixed_im, taps, m * decimation)
            envelope[a, m] = value
            if value > envelope[a, best]:
                best = m
        first = max(0, best * decimation - decimation)
        last = min(n_samples, best * decimation + decimation + 1)
        peak_index[a] = first
        peak_value[a] = -1.0
        for n in range(first, last):
            value = _modulus_at(mixed_re, mixed_im, taps, n)
            if value > peak_value[a]:
                peak_value[a] = value
                peak_index[a] = n
