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

BLOCK = 512
"""Decimated outputs per pass of the polyphase filter (its accumulators stay in L1)."""


@njit(**JIT_OPTIONS)
def _modulus_at(mixed_re, mixed_im, taps, start):
    """|sum_k h[k] x[start + k]| of the mixed (zero-padded) beam."""
    acc_re = 0.0
    acc_im = 0.0
    for k in range(taps.shape[0]):
        acc_re += taps[k] * mixed_re[start + k]
        acc_im += taps[k] * mixed_im[start + k]
    return 2.0 * math.sqrt(acc_re * acc_re + acc_im * acc_im)


@njit(**JIT_OPTIONS)
def _mixed_by_phases(row, mixer_re, mixer_im, n_taps, decimation, n_blocks):
    """The beam mixed to baseband, x[n + centre] = b[n] mixer[n], zero-padded by the filter's
    half length on both sides: flat (mixed_re, mixed_im) and by phases (phases_re, phases_im),
    phases[r, j] = x[j D + r]."""
    centre = (n_taps - 1) // 2
    mixed_re = np.zeros(n_blocks * decimation)
    mixed_im = np.zeros(n_blocks * decimation)
    for n in range(row.shape[0]):
        mixed_re[n + centre] = row[n] * mixer_re[n]
        mixed_im[n + centre] = row[n] * mixer_im[n]
    phases_re = mixed_re.reshape((n_blocks, decimation)).T.copy()
    phases_im = mixed_im.reshape((n_blocks, decimation)).T.copy()
    return mixed_re, mixed_im, phases_re, phases_im


@njit(**JIT_OPTIONS)
def _filtered_block(phases_re, phases_im, taps, decimation, block, size, acc_re, acc_im):
    """acc[i] = sum_k h[k] x[(block + i) D + k] for i < size, in polyphase form:
    sum_{p, r} h[p D + r] phases[r, block + i + p], one contiguous multiply-add per tap."""
    acc_re[:size] = 0.0
    acc_im[:size] = 0.0
    for k in range(taps.shape[0]):
        p, r = divmod(k, decimation)
        h = taps[k]
        source_re = phases_re[r, block + p : block + p + size]
        source_im = phases_im[r, block + p : block + p + size]
        for i in range(size):
            acc_re[i] += h * source_re[i]
            acc_im[i] += h * source_im[i]


def n_phase_blocks(n_coarse, n_taps, decimation):
    """Samples per phase of the padded mixed beam (x[j D + r], j < this)."""
    return n_coarse + (n_taps + decimation - 1) // decimation + 1


n_phase_blocks = njit(**JIT_OPTIONS)(n_phase_blocks)


@njit(parallel=True, **JIT_OPTIONS)
def demodulate(beams, taps, decimation, mixer_re, mixer_im, out):
    """beams (A, N) real; taps (K,) odd, gain 1; mixer = e^{-i omega t_n} (N,); out (A, M)
    complex, M = ceil(N / D): the complex baseband 2 (h * (b e^{-i omega t})) at samples
    0, D, 2D, ... (its modulus is the envelope of envelope_peaks)."""
    n_beams = beams.shape[0]
    n_coarse = out.shape[1]
    n_blocks = n_phase_blocks(n_coarse, taps.shape[0], decimation)
    for a in prange(n_beams):
        _, _, phases_re, phases_im = _mixed_by_phases(
            beams[a], mixer_re, mixer_im, taps.shape[0], decimation, n_blocks
        )
        acc_re = np.empty(BLOCK)
        acc_im = np.empty(BLOCK)
        for block in range(0, n_coarse, BLOCK):
            size = min(BLOCK, n_coarse - block)
            _filtered_block(phases_re, phases_im, taps, decimation, block, size, acc_re, acc_im)
            for i in range(size):
                out[a, block + i] = complex(2.0 * acc_re[i], 2.0 * acc_im[i])


@njit(parallel=True, **JIT_OPTIONS)
def envelope_peaks(beams, taps, decimation, mixer_re, mixer_im, envelope, peak_index, peak_value):
    """beams (A, N) real; taps (K,) odd, gain 1; mixer = e^{-i omega t_n} (N,).

    envelope (A, M), M = ceil(N / D): the envelope at samples 0, D, 2D, ...;
    peak_index (A,) int64 and peak_value (A,): the full-rate sample of the envelope's maximum
    (searched within D samples of the coarse maximum) and its value.

    The decimated filter is computed in polyphase form (_filtered_block): with the mixed beam
    stored by phases, X[r, j] = x[j D + r], y[m] = sum_k h[k] x[m D + k] =
    sum_{p, r} h[p D + r] X[r, m + p], one contiguous multiply-add over m per tap, BLOCK
    outputs at a time (a loop that vectorises; the direct form is a reduction per output,
    which does not). Each output's terms are added in the order of the direct form: the
    values are the same to the bit."""
    n_beams, n_samples = beams.shape
    n_coarse = envelope.shape[1]
    n_blocks = n_phase_blocks(n_coarse, taps.shape[0], decimation)
    for a in prange(n_beams):
        mixed_re, mixed_im, phases_re, phases_im = _mixed_by_phases(
            beams[a], mixer_re, mixer_im, taps.shape[0], decimation, n_blocks
        )
        acc_re = np.empty(BLOCK)
        acc_im = np.empty(BLOCK)
        best = 0
        for block in range(0, n_coarse, BLOCK):
            size = min(BLOCK, n_coarse - block)
            _filtered_block(phases_re, phases_im, taps, decimation, block, size, acc_re, acc_im)
            for i in range(size):
                value = 2.0 * math.sqrt(acc_re[i] * acc_re[i] + acc_im[i] * acc_im[i])
                envelope[a, block + i] = value
                if value > envelope[a, best]:
                    best = block + i
        first = max(0, best * decimation - decimation)
        last = min(n_samples, best * decimation + decimation + 1)
        peak_index[a] = first
        peak_value[a] = -1.0
        for n in range(first, last):
            value = _modulus_at(mixed_re, mixed_im, taps, n)
            if value > peak_value[a]:
                peak_value[a] = value
                peak_index[a] = n
