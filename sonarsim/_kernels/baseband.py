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

from sonarsim._kernels._jit import JIT_OPTIONS, STREAMING_JIT_OPTIONS
from sonarsim._kernels.das import lagrange_coefficients

DEMODULATION_CHUNK = 1024  # output samples accumulated in L1 per pass over the taps


@njit(**STREAMING_JIT_OPTIONS)
def _split_phases(signal, mixer_re, mixer_im, decimation, centre, phase_re, phase_im):
    """phase[r, s] = signal[n] mixer[n] at n = s D + r - centre (zero outside the record):
    the mixed signal cut into its D decimation phases, each contiguous."""
    n_samples = signal.shape[0]
    for s in range(phase_re.shape[1]):
        base = s * decimation - centre
        if base >= 0 and base + decimation <= n_samples:  # inside: no bounds tests
            for r in range(decimation):
                value = signal[base + r]
                phase_re[r, s] = value * mixer_re[base + r]
                phase_im[r, s] = value * mixer_im[base + r]
        else:
            for r in range(decimation):
                n = base + r
                inside = 0 <= n < n_samples
                value = signal[n] if inside else 0.0
                phase_re[r, s] = value * mixer_re[n] if inside else 0.0
                phase_im[r, s] = value * mixer_im[n] if inside else 0.0


@njit(**STREAMING_JIT_OPTIONS)
def _phase_taps(taps, decimation, r, j, source, m0, width, target):
    """target[m] += sum over the taps k = (j + i) D + r, i = 0..3, of h[k] source[r, m0 + j + i + m]
    (4 taps fused where there are 4 left, else one)."""
    n_taps = taps.shape[0]
    if (j + 3) * decimation + r < n_taps:
        w0, w1 = taps[j * decimation + r], taps[(j + 1) * decimation + r]
        w2, w3 = taps[(j + 2) * decimation + r], taps[(j + 3) * decimation + r]
        s0 = source[r, m0 + j : m0 + j + width]
        s1 = source[r, m0 + j + 1 : m0 + j + 1 + width]
        s2 = source[r, m0 + j + 2 : m0 + j + 2 + width]
        s3 = source[r, m0 + j + 3 : m0 + j + 3 + width]
        for m in range(width):
            target[m] += (w0 * s0[m] + w1 * s1[m]) + (w2 * s2[m] + w3 * s3[m])
        return 4
    weight = taps[j * decimation + r]
    s0 = source[r, m0 + j : m0 + j + width]
    for m in range(width):
        target[m] += weight * s0[m]
    return 1


@njit(**STREAMING_JIT_OPTIONS)
def filtered_chunk(taps, decimation, phase_re, phase_im, m0, width, acc_re, acc_im):
    """The decimated outputs m0 .. m0 + width - 1 of the filter over the mixed signal cut into
    phases (``_split_phases``), in acc[:width] (re, im; returned as those views)."""
    n_taps = taps.shape[0]
    target_re = acc_re[:width]
    target_im = acc_im[:width]
    target_re[:] = 0.0
    target_im[:] = 0.0
    for r in range(decimation):
        j = 0
        while j * decimation + r < n_taps:
            _phase_taps(taps, decimation, r, j, phase_re, m0, width, target_re)
            j += _phase_taps(taps, decimation, r, j, phase_im, m0, width, target_im)
    return target_re, target_im


@njit(parallel=True, **STREAMING_JIT_OPTIONS)
def demodulate(signals, taps, decimation, mixer_re, mixer_im, out):
    """signals (L, N) real, mixer = e^{-i omega t_n} (N,) -> out (L, M) complex128,
    M = ceil(N / decimation).

    Polyphase form of the decimating filter: with k = j D + r and y = x e^{-i omega t},
    q[m] = sum_r sum_j h[j D + r] y_r[m + j], y_r[s] = y[s D + r - c], so the mixed signal
    is cut once into its D phases and every tap is then a multiply-add streaming over
    contiguous outputs, 4 taps per pass (a per-output sum over the taps would be a serial
    reduction, which does not vectorise)."""
    n_elements = signals.shape[0]
    n_taps = taps.shape[0]
    centre = (n_taps - 1) // 2
    n_out = out.shape[1]
    length = n_out + (n_taps + decimation - 1) // decimation  # samples per phase stream
    for l in prange(n_elements):
        phase_re = np.empty((decimation, length))
        phase_im = np.empty((decimation, length))
        _split_phases(signals[l], mixer_re, mixer_im, decimation, centre, phase_re, phase_im)
        acc_re = np.empty(DEMODULATION_CHUNK)
        acc_im = np.empty(DEMODULATION_CHUNK)
        for m0 in range(0, n_out, DEMODULATION_CHUNK):
            width = min(DEMODULATION_CHUNK, n_out - m0)
            target_re, target_im = filtered_chunk(
                taps, decimation, phase_re, phase_im, m0, width, acc_re, acc_im
            )
            row = out[l, m0 : m0 + width]
            for m in range(width):
                row[m] = complex(target_re[m], target_im[m])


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
