"""Complex baseband: demodulation with decimation, and phase-corrected delay-and-sum.

Demodulation of element l: q[l, m] = sum_k h[k] x[l, m D + k - c] e^{-i omega t_(m D + k - c)},
c = (K - 1) / 2 for an odd low-pass FIR h of K taps: mixing to baseband, filtering and keeping
every D-th sample in one pass (only the kept outputs are computed).

Delay-and-sum at baseband: b[a, n] = sum_l w_l e^{i omega tau_l} q_l(n + D[a, l]), the
fractional index by Lagrange interpolation of the (slowly varying) complex envelope; the
carrier phase the delay removed is put back by e^{i omega tau_l}.
"""

import math

import numpy as np
from numba import njit, prange

from ._jit import JIT_OPTIONS
from .das import lagrange_coefficients


@njit(parallel=True, **JIT_OPTIONS)
def demodulate(signals, taps, decimation, mixer_re, mixer_im, out):
    """signals (L, N) real, mixer = e^{-i omega t_n} (N,) -> out (L, M) complex128,
    M = ceil(N / decimation)."""
    n_elements, n_samples = signals.shape
    n_taps = taps.shape[0]
    centre = (n_taps - 1) // 2
    for l in prange(n_elements):
        for m in range(out.shape[1]):
            acc_re = 0.0
            acc_im = 0.0
            first = m * decimation - centre
            if 0 <= first and first + n_taps <= n_samples:  # inside: no bounds tests
                window = signals[l, first : first + n_taps]
                cosine = mixer_re[first : first + n_taps]
                sine = mixer_im[first : first + n_taps]
                for k in range(n_taps):
                    value = taps[k] * window[k]
                    acc_re += value * cosine[k]
                    acc_im += value * sine[k]
            else:
                for k in range(n_taps):
                    n = first + k
                    if 0 <= n < n_samples:
                        value = taps[k] * signals[l, n]
                        acc_re += value * mixer_re[n]
                        acc_im += value * mixer_im[n]
            out[l, m] = complex(acc_re, acc_im)


@njit(parallel=True, **JIT_OPTIONS)
def delay_and_sum_baseband(signals, delays, phases, weights, n_taps, out):
    """signals (L, N) complex, delays (A, L) samples, phases (A, L) complex, out (A, N).

    Per (beam, element): the complex taps scale x Lagrange weights, then one streaming pass
    over the outputs whose taps all fall inside the record (the 4 default taps fused; no
    bounds tests), and the few edge outputs tap by tap."""
    n_beams = delays.shape[0]
    n_elements, n_samples = signals.shape
    offset = n_taps // 2 - 1
    for a in prange(n_beams):
        coefficients = np.empty(n_taps)
        taps = np.empty(n_taps, dtype=np.complex128)
        row = out[a]
        for l in range(n_elements):
            shift = math.floor(delays[a, l])
            lagrange_coefficients(delays[a, l] - shift, n_taps, coefficients)
            scale = weights[l] * phases[a, l]
            for k in range(n_taps):
                taps[k] = scale * coefficients[k]
            base = shift - offset
            n_low = min(n_samples, max(0, -base))
            n_high = max(n_low, min(n_samples, n_samples - base - n_taps + 1))
            target = row[n_low:n_high]
            if n_taps == 4:  # the default: one pass, the four taps fused
                t0, t1, t2, t3 = taps[0], taps[1], taps[2], taps[3]
                s0 = signals[l, base + n_low : base + n_high]
                s1 = signals[l, base + 1 + n_low : base + 1 + n_high]
                s2 = signals[l, base + 2 + n_low : base + 2 + n_high]
                s3 = signals[l, base + 3 + n_low : base + 3 + n_high]
                for n in range(n_high - n_low):
                    target[n] += (t0 * s0[n] + t1 * s1[n]) + (t2 * s2[n] + t3 * s3[n])
            else:
                for k in range(n_taps):
                    tap = taps[k]
                    source = signals[l, base + k + n_low : base + k + n_high]
                    for n in range(n_high - n_low):
                        target[n] += tap * source[n]
            for n in range(n_samples):
                if n_low <= n < n_high:
                    continue
                acc = 0j
                for k in range(n_taps):
                    index = base + n + k
                    if 0 <= index < n_samples:
                        acc += taps[k] * signals[l, index]
                row[n] += acc
