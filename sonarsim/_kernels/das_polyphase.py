"""Plane-wave delay-and-sum near the machine's floor: a polyphase bank and linear taps.

The 6-point Lagrange kernel (das.py) spends 6 multiply-adds on every (beam, element, sample)
term. Here each element signal is first interpolated once onto U sub-sample phases,
bank[p, j] = p_l(j + p / U), p = 0..U (6-point Lagrange, phase U is the next sample), and each
term is then a linear interpolation between two adjacent phases: 2 multiply-adds, the count the
floor assumes. At 10 samples per carrier period and U = 8 the linear step adds at most
(2 pi / 80)^2 / 8 = 8e-4 relative error (0.007 dB) to the Lagrange interpolant.

Loop order, for the caches: the record is cut into blocks of ``block`` output samples, one
block per thread task (no two tasks write the same output). Inside a block, per group of
GROUP elements (8 or 4): the group's bank, only over the input span that block's delays
reach (L2), then all beams accumulate the group's elements into the block's outputs
(A x block): one streaming loop of 2 GROUP multiply-adds (2 GROUP loads) per output sample,
which runs at the rate of the suite's streaming floor (benchmarks/floor.py). Multiply-adds
may be fused (_jit.STREAMING_JIT_OPTIONS).
"""

import math

import numpy as np
from numba import njit, prange

from sonarsim._kernels._jit import STREAMING_JIT_OPTIONS as _OPTIONS
from sonarsim._kernels._jit import WIDE_VECTOR_REGISTERS
from sonarsim._kernels.das import lagrange_coefficients

# elements accumulated per pass over a block's outputs: 8 where numba targets AVX-512 (32
# vector registers; the layout tuned on such a machine); with AVX2's 16 registers the 16
# weights of 8 elements no longer stay in registers, and 4 is 15 % faster than 8 (2 is 10 %
# slower than 4) on the suite's DAS problem (AMD EPYC, Zen 1)
GROUP = 8 if WIDE_VECTOR_REGISTERS else 4


@njit(**_OPTIONS)
def _fill_bank(signal, first, width, n_taps, coefficients, padded, bank):
    """bank[p, j] = interpolated signal at sample first + j + p / U (zero outside the record).

    coefficients (U + 1, n_taps): Lagrange weights of each phase's fraction p / U on the nodes
    -n_taps/2 + 1 ... n_taps/2 (phase 0 and phase U are plain samples). padded: scratch of at
    least width + n_taps samples."""
    n_samples = signal.shape[0]
    n_phases = bank.shape[0]
    offset = n_taps // 2 - 1
    # the span the taps reach, zero outside the record: no bounds tests in the loops below
    origin = first - offset
    for j in range(width + n_taps):
        index = origin + j
        padded[j] = signal[index] if 0 <= index < n_samples else 0.0
    bank[0, :width] = padded[offset : offset + width]
    bank[n_phases - 1, :width] = padded[offset + 1 : offset + 1 + width]
    for p in range(1, n_phases - 1):
        row = bank[p, :width]
        if n_taps == 6:  # the default: one pass, six loads from L1 per output
            w0, w1, w2 = coefficients[p, 0], coefficients[p, 1], coefficients[p, 2]
            w3, w4, w5 = coefficients[p, 3], coefficients[p, 4], coefficients[p, 5]
            s0 = padded[0:width]
            s1 = padded[1 : width + 1]
            s2 = padded[2 : width + 2]
            s3 = padded[3 : width + 3]
            s4 = padded[4 : width + 4]
            s5 = padded[5 : width + 5]
            for j in range(width):
                row[j] = w0 * s0[j] + w1 * s1[j] + w2 * s2[j] + w3 * s3[j] + w4 * s4[j] + w5 * s5[j]
        else:
            row[:] = 0.0
            for k in range(n_taps):
                weight = coefficients[p, k]
                source = padded[k : k + width]
                for j in range(width):
                    row[j] += weight * source[j]


@njit(**_OPTIONS)
def phase_coefficients(upsampling, n_taps):
    """(U + 1, n_taps): the Lagrange weights of each bank phase's fraction p / U."""
    coefficients = np.empty((upsampling + 1, n_taps))
    for p in range(upsampling + 1):
        lagrange_coefficients(p / upsampling, n_taps, coefficients[p])
    return coefficients


@njit(**_OPTIONS)
def _tables(delays, weights, upsampling, slots, dtype):
    """Per (beam, element slot): bank offset, phase and the two linear weights; per element:
    the lowest whole-sample shift over the beams and the span of shifts. ``slots`` >= the
    number of elements; slots past the last element (a short last group) get zero weights and
    read a zeroed bank."""
    n_beams, n_elements = delays.shape
    low_shift = np.zeros(slots, dtype=np.int64)
    high_shift = np.zeros(slots, dtype=np.int64)
    for l in range(n_elements):
        low_shift[l] = math.floor(delays[0, l])
        high_shift[l] = low_shift[l]
        for a in range(n_beams):
            shift = math.floor(delays[a, l])
            low_shift[l] = min(low_shift[l], shift)
            high_shift[l] = max(high_shift[l], shift)
    offset = np.zeros((n_beams, slots), dtype=np.int64)
    phase = np.zeros((n_beams, slots), dtype=np.int64)
    c0 = np.zeros((n_beams, slots), dtype=dtype)
    c1 = np.zeros((n_beams, slots), dtype=dtype)
    for a in range(n_beams):
        for l in range(n_elements):
            whole = math.floor(delays[a, l])
            fine = (delays[a, l] - whole) * upsampling
            p = min(int(math.floor(fine)), upsampling - 1)
            beta = fine - p
            offset[a, l] = whole - low_shift[l]
            phase[a, l] = p
            c0[a, l] = weights[l] * (1.0 - beta)
            c1[a, l] = weights[l] * beta
    return low_shift, high_shift - low_shift, offset, phase, c0, c1


@njit(**_OPTIONS)
def _accumulate8(banks, o, p, u, v, target):
    """target[n] += sum over 8 slots i of u_i bank_i[p_i, n + o_i] + v_i bank_i[p_i + 1, n + o_i]:
    16 streams, 16 multiply-adds per output sample."""
    width = target.shape[0]
    x0 = banks[0, p[0], o[0] : o[0] + width]
    y0 = banks[0, p[0] + 1, o[0] : o[0] + width]
    x1 = banks[1, p[1], o[1] : o[1] + width]
    y1 = banks[1, p[1] + 1, o[1] : o[1] + width]
    x2 = banks[2, p[2], o[2] : o[2] + width]
    y2 = banks[2, p[2] + 1, o[2] : o[2] + width]
    x3 = banks[3, p[3], o[3] : o[3] + width]
    y3 = banks[3, p[3] + 1, o[3] : o[3] + width]
    x4 = banks[4, p[4], o[4] : o[4] + width]
    y4 = banks[4, p[4] + 1, o[4] : o[4] + width]
    x5 = banks[5, p[5], o[5] : o[5] + width]
    y5 = banks[5, p[5] + 1, o[5] : o[5] + width]
    x6 = banks[6, p[6], o[6] : o[6] + width]
    y6 = banks[6, p[6] + 1, o[6] : o[6] + width]
    x7 = banks[7, p[7], o[7] : o[7] + width]
    y7 = banks[7, p[7] + 1, o[7] : o[7] + width]
    u0, u1, u2, u3, u4, u5, u6, u7 = u[0], u[1], u[2], u[3], u[4], u[5], u[6], u[7]
    v0, v1, v2, v3, v4, v5, v6, v7 = v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]
    for n in range(width):
        target[n] += (
            (u0 * x0[n] + v0 * y0[n] + u1 * x1[n] + v1 * y1[n])
            + (u2 * x2[n] + v2 * y2[n] + u3 * x3[n] + v3 * y3[n])
        ) + (
            (u4 * x4[n] + v4 * y4[n] + u5 * x5[n] + v5 * y5[n])
            + (u6 * x6[n] + v6 * y6[n] + u7 * x7[n] + v7 * y7[n])
        )


@njit(**_OPTIONS)
def _accumulate4(banks, o, p, u, v, target):
    """The same over 4 slots: 8 streams, 8 multiply-adds per output sample."""
    width = target.shape[0]
    x0 = banks[0, p[0], o[0] : o[0] + width]
    y0 = banks[0, p[0] + 1, o[0] : o[0] + width]
    x1 = banks[1, p[1], o[1] : o[1] + width]
    y1 = banks[1, p[1] + 1, o[1] : o[1] + width]
    x2 = banks[2, p[2], o[2] : o[2] + width]
    y2 = banks[2, p[2] + 1, o[2] : o[2] + width]
    x3 = banks[3, p[3], o[3] : o[3] + width]
    y3 = banks[3, p[3] + 1, o[3] : o[3] + width]
    u0, u1, u2, u3 = u[0], u[1], u[2], u[3]
    v0, v1, v2, v3 = v[0], v[1], v[2], v[3]
    for n in range(width):
        target[n] += (u0 * x0[n] + v0 * y0[n] + u1 * x1[n] + v1 * y1[n]) + (
            u2 * x2[n] + v2 * y2[n] + u3 * x3[n] + v3 * y3[n]
        )


@njit(parallel=True, **_OPTIONS)
def delay_and_sum_polyphase(signals, delays, weights, n_taps, upsampling, block, group, out):
    """signals (L, N), delays (A, L) in samples, weights (L,), out (A, N) zeroed by the caller;
    group: elements per pass over the outputs, 8 or 4 (GROUP is the host's best).

    out[a, n] = sum_l w_l [(1 - beta) bank_l[p, n + m] + beta bank_l[p + 1, n + m]] with
    delays[a, l] = m + (p + beta) / U."""
    n_beams, n_samples = out.shape
    n_elements = signals.shape[0]
    dtype = signals.dtype
    coefficients = phase_coefficients(upsampling, n_taps)
    n_groups = (n_elements + group - 1) // group
    low_shift, shift_span, offset, phase, c0, c1 = _tables(
        delays, weights, upsampling, n_groups * group, dtype
    )
    max_span = shift_span.max()
    n_blocks = (n_samples + block - 1) // block
    for b in prange(n_blocks):
        n0 = b * block
        width = min(block, n_samples - n0)
        span = width + max_span
        banks = np.zeros((group, upsampling + 1, span), dtype=dtype)
        padded = np.empty(span + n_taps, dtype=dtype)
        for g in range(n_groups):
            g0 = g * group
            for i in range(min(group, n_elements - g0)):
                l = g0 + i
                _fill_bank(
                    signals[l],
                    n0 + low_shift[l],
                    width + shift_span[l],
                    n_taps,
                    coefficients,
                    padded,
                    banks[i],
                )
            for i in range(n_elements - g0, group):  # a short last group: zeroed banks
                banks[i, 0:2, 0:width] = 0.0
            for a in range(n_beams):
                o = offset[a, g0 : g0 + group]
                p = phase[a, g0 : g0 + group]
                u = c0[a, g0 : g0 + group]
                v = c1[a, g0 : g0 + group]
                target = out[a, n0 : n0 + width]
                if group == 8:
                    _accumulate8(banks, o, p, u, v, target)
                else:
                    _accumulate4(banks, o, p, u, v, target)
