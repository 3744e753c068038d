"""Phase-corrected delay-and-sum of complex-baseband element signals, by a polyphase bank.

b[a, n] = sum_l w_l e^{i omega tau_l(a)} q_l(n + D[a, l]): the complex envelope q_l is
interpolated at the fractional delay, and the carrier phase that the delay removed is put back.
As in das_polyphase.py, each element's real and imaginary parts are interpolated once onto U
sub-sample phases (n_taps-point Lagrange), and each (beam, element, sample) term is then a
linear step between two adjacent phases times a complex weight

    c0 = w_l e^{i omega tau} (1 - beta),   c1 = w_l e^{i omega tau} beta,

8 real multiply-adds per term on real, contiguous streams (a complex128 multiply-add loop
does not vectorise), instead of the 4-tap complex Lagrange's 16.

Accuracy: at the default 500 kHz complex rate the pulse's envelope (100 kHz bandwidth) has
5 or more samples per period of its highest significant frequency; there the 6-point bank is
closer to the band-limited interpolant than the 4-point Lagrange, and the linear step adds at
most (2 pi f / (U fs))^2 / 8 = 8e-4 at f / fs = 0.1, U = 8.

Loop order: blocks of ``block`` output samples as thread tasks; per group of GROUP elements
the 2 GROUP banks (real and imaginary parts) over the span the block's delays reach, then for
every beam one streaming loop of 4 GROUP loads and 8 GROUP multiply-adds per output sample
into the block's real and imaginary accumulators, which are interleaved into the complex
output at the block's end.
"""

import numpy as np
from numba import njit, prange

from sonarsim._kernels._jit import STREAMING_JIT_OPTIONS as _OPTIONS
from sonarsim._kernels._jit import WIDE_VECTOR_REGISTERS
from sonarsim._kernels.das_polyphase import _fill_bank, _tables, phase_coefficients

# elements per pass over a block's outputs: 4 (16 weights) where numba targets AVX-512's 32
# vector registers; with AVX2's 16, 2 is 1.45x faster than 4 on the suite's ping (AMD EPYC, Zen 1)
GROUP = 4 if WIDE_VECTOR_REGISTERS else 2


@njit(**_OPTIONS)
def _accumulate4(banks, o, p, wr, wi, target_re, target_im):
    """target += sum over 4 slots i of (c0_i x_i + c1_i y_i), complex: x_i, y_i the phases p_i
    and p_i + 1 of slot i's bank at offset o_i (real part banks[i], imaginary banks[4 + i]);
    wr, wi (8,): real and imaginary parts of c0_0..c0_3, c1_0..c1_3."""
    width = target_re.shape[0]
    xr0 = banks[0, p[0], o[0] : o[0] + width]
    yr0 = banks[0, p[0] + 1, o[0] : o[0] + width]
    xi0 = banks[4, p[0], o[0] : o[0] + width]
    yi0 = banks[4, p[0] + 1, o[0] : o[0] + width]
    xr1 = banks[1, p[1], o[1] : o[1] + width]
    yr1 = banks[1, p[1] + 1, o[1] : o[1] + width]
    xi1 = banks[5, p[1], o[1] : o[1] + width]
    yi1 = banks[5, p[1] + 1, o[1] : o[1] + width]
    xr2 = banks[2, p[2], o[2] : o[2] + width]
    yr2 = banks[2, p[2] + 1, o[2] : o[2] + width]
    xi2 = banks[6, p[2], o[2] : o[2] + width]
    yi2 = banks[6, p[2] + 1, o[2] : o[2] + width]
    xr3 = banks[3, p[3], o[3] : o[3] + width]
    yr3 = banks[3, p[3] + 1, o[3] : o[3] + width]
    xi3 = banks[7, p[3], o[3] : o[3] + width]
    yi3 = banks[7, p[3] + 1, o[3] : o[3] + width]
    ur0, ur1, ur2, ur3, vr0, vr1, vr2, vr3 = wr[0], wr[1], wr[2], wr[3], wr[4], wr[5], wr[6], wr[7]
    ui0, ui1, ui2, ui3, vi0, vi1, vi2, vi3 = wi[0], wi[1], wi[2], wi[3], wi[4], wi[5], wi[6], wi[7]
    for n in range(width):
        target_re[n] += (
            (ur0 * xr0[n] - ui0 * xi0[n] + vr0 * yr0[n] - vi0 * yi0[n])
            + (ur1 * xr1[n] - ui1 * xi1[n] + vr1 * yr1[n] - vi1 * yi1[n])
        ) + (
            (ur2 * xr2[n] - ui2 * xi2[n] + vr2 * yr2[n] - vi2 * yi2[n])
            + (ur3 * xr3[n] - ui3 * xi3[n] + vr3 * yr3[n] - vi3 * yi3[n])
        )
        target_im[n] += (
            (ur0 * xi0[n] + ui0 * xr0[n] + vr0 * yi0[n] + vi0 * yr0[n])
            + (ur1 * xi1[n] + ui1 * xr1[n] + vr1 * yi1[n] + vi1 * yr1[n])
        ) + (
            (ur2 * xi2[n] + ui2 * xr2[n] + vr2 * yi2[n] + vi2 * yr2[n])
            + (ur3 * xi3[n] + ui3 * xr3[n] + vr3 * yi3[n] + vi3 * yr3[n])
        )


@njit(**_OPTIONS)
def _accumulate2(banks, o, p, wr, wi, target_re, target_im):
    """The same over 2 slots (imaginary parts in banks[2 + i]); wr, wi (4,): c0_0, c0_1, c1_0,
    c1_1."""
    width = target_re.shape[0]
    xr0 = banks[0, p[0], o[0] : o[0] + width]
    yr0 = banks[0, p[0] + 1, o[0] : o[0] + width]
    xi0 = banks[2, p[0], o[0] : o[0] + width]
    yi0 = banks[2, p[0] + 1, o[0] : o[0] + width]
    xr1 = banks[1, p[1], o[1] : o[1] + width]
    yr1 = banks[1, p[1] + 1, o[1] : o[1] + width]
    xi1 = banks[3, p[1], o[1] : o[1] + width]
    yi1 = banks[3, p[1] + 1, o[1] : o[1] + width]
    ur0, ur1, vr0, vr1 = wr[0], wr[1], wr[2], wr[3]
    ui0, ui1, vi0, vi1 = wi[0], wi[1], wi[2], wi[3]
    for n in range(width):
        target_re[n] += (ur0 * xr0[n] - ui0 * xi0[n] + vr0 * yr0[n] - vi0 * yi0[n]) + (
            ur1 * xr1[n] - ui1 * xi1[n] + vr1 * yr1[n] - vi1 * yi1[n]
        )
        target_im[n] += (ur0 * xi0[n] + ui0 * xr0[n] + vr0 * yi0[n] + vi0 * yr0[n]) + (
            ur1 * xi1[n] + ui1 * xr1[n] + vr1 * yi1[n] + vi1 * yr1[n]
        )


@njit(parallel=True, **_OPTIONS)
def delay_and_sum_baseband_polyphase(
    real, imag, delays, phase_re, phase_im, weights, n_taps, upsampling, block, group, out
):
    """real, imag (L, N) float64: the element signals' parts; delays (A, L) in samples;
    phase_re, phase_im (A, L): e^{i omega tau}; weights (L,); group: elements per pass, 4 or 2
    (GROUP is the host's best); out (A, N) complex128, zeroed by the caller."""
    n_beams, n_samples = out.shape
    n_elements = real.shape[0]
    coefficients = phase_coefficients(upsampling, n_taps)
    n_groups = (n_elements + group - 1) // group
    slots = n_groups * group
    low_shift, shift_span, offset, phase, c0, c1 = _tables(
        delays, weights, upsampling, slots, np.float64
    )
    # per (beam, group): the complex weights of the two linear taps, c0 of the group's slots
    # then c1, real parts in wr and imaginary parts in wi
    wr = np.zeros((n_beams, n_groups, 2 * group))
    wi = np.zeros((n_beams, n_groups, 2 * group))
    for a in range(n_beams):
        for l in range(n_elements):
            g, i = l // group, l % group
            wr[a, g, i] = c0[a, l] * phase_re[a, l]
            wi[a, g, i] = c0[a, l] * phase_im[a, l]
            wr[a, g, group + i] = c1[a, l] * phase_re[a, l]
            wi[a, g, group + i] = c1[a, l] * phase_im[a, l]
    max_span = shift_span.max()
    n_blocks = (n_samples + block - 1) // block
    for b in prange(n_blocks):
        n0 = b * block
        width = min(block, n_samples - n0)
        span = width + max_span
        # banks[i] the real part of slot i, banks[group + i] its imaginary part
        banks = np.zeros((2 * group, upsampling + 1, span))
        padded = np.empty(span + n_taps)
        acc_re = np.zeros((n_beams, width))
        acc_im = np.zeros((n_beams, width))
        for g in range(n_groups):
            g0 = g * group
            for i in range(min(group, n_elements - g0)):
                l = g0 + i
                first, reach = n0 + low_shift[l], width + shift_span[l]
                _fill_bank(real[l], first, reach, n_taps, coefficients, padded, banks[i])
                _fill_bank(imag[l], first, reach, n_taps, coefficients, padded, banks[group + i])
            for i in range(n_elements - g0, group):  # a short last group: zeroed banks
                banks[i, :, 0:width] = 0.0
                banks[group + i, :, 0:width] = 0.0
            for a in range(n_beams):
                o = offset[a, g0 : g0 + group]
                p = phase[a, g0 : g0 + group]
                if group == 4:
                    _accumulate4(banks, o, p, wr[a, g], wi[a, g], acc_re[a], acc_im[a])
                else:
                    _accumulate2(banks, o, p, wr[a, g], wi[a, g], acc_re[a], acc_im[a])
        for a in range(n_beams):
            row = out[a, n0 : n0 + width]
            for n in range(width):
                row[n] = complex(acc_re[a, n], acc_im[a, n])
