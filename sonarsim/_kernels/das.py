"""Delay-and-sum beamforming with Lagrange-interpolated fractional delays.

b[a, n] = sum_l w_l p_l(n + D[a, l]), D in samples (plane wave: D = tau_l(theta) fs, constant
in time). p_l at a fractional index is the K-point Lagrange interpolant through the samples
floor(D) - K/2 + 1 ... floor(D) + K/2 (K even); samples outside the record count as zero.
K = 6 keeps the beam pattern within 0.01 dB of eq. 3 at 10 samples per carrier period, where
linear interpolation (K = 2) is off by dB near the nulls.
"""

import math

import numpy as np
from numba import njit, prange

from sonarsim._kernels._jit import JIT_OPTIONS


@njit(**JIT_OPTIONS)
def lagrange_coefficients(fraction, n_taps, out):
    """Weights of the n_taps-point Lagrange interpolant at ``fraction`` in [0, 1) from the
    nodes -n_taps/2 + 1 ... n_taps/2."""
    offset = n_taps // 2 - 1
    for k in range(n_taps):
        xk = k - offset
        weight = 1.0
        for j in range(n_taps):
            if j != k:
                xj = j - offset
                weight *= (fraction - xj) / (xk - xj)
        out[k] = weight


@njit(**JIT_OPTIONS)
def _edge_indices(n_low, n_high, n_samples):
    """Output indices outside [n_low, n_high), in order."""
    if n_high <= n_low:
        return np.arange(n_samples)
    return np.concatenate((np.arange(0, n_low), np.arange(n_high, n_samples)))


@njit(parallel=True, **JIT_OPTIONS)
def delay_and_sum_plane(signals, delays, weights, n_taps, out):
    """signals (L, N), delays (A, L) in samples, weights (L,), out (A, N) zeroed by the caller."""
    n_beams = delays.shape[0]
    n_elements, n_samples = signals.shape
    offset = n_taps // 2 - 1
    for a in prange(n_beams):
        coefficients = np.empty(n_taps)
        taps = np.empty(n_taps, dtype=signals.dtype)
        for l in range(n_elements):
            shift = math.floor(delays[a, l])
            lagrange_coefficients(delays[a, l] - shift, n_taps, coefficients)
            for k in range(n_taps):
                taps[k] = coefficients[k] * weights[l]
            base = shift - offset  # sample index of tap 0 for output n = 0
            # outputs whose taps all fall inside the record
            n_low = max(0, -base)
            n_high = min(n_samples, n_samples - base - n_taps + 1)
            # one streaming multiply-add per tap (vectorises; no reduction to reorder)
            row = out[a]
            for k in range(n_taps):
                tap = taps[k]
                source = signals[l, base + k + n_low : base + k + n_high]
                target = row[n_low:n_high]
                for n in range(n_high - n_low):
                    target[n] += tap * source[n]
            # the edges, tap by tap
            for n in _edge_indices(n_low, n_high, n_samples):
                acc = 0.0
                for k in range(n_taps):
                    index = base + n + k
                    if 0 <= index < n_samples:
                        acc += taps[k] * signals[l, index]
                out[a, n] += acc


@njit(parallel=True, **JIT_OPTIONS)
def delay_and_sum_focused(
    signals, element_x, angles, weights, n_taps, sample_rate, sound_speed, start_time, out
):
    """Near-field focusing: output sample n of beam a focuses at range R = c t_n / 2 along
    angle a from the array centre; element l is read at t_n + (|P - x_l| - R) / c."""
    n_beams = angles.shape[0]
    n_elements, n_samples = signals.shape
    offset = n_taps // 2 - 1
    for a in prange(n_beams):
        coefficients = np.empty(n_taps)
        s = math.sin(angles[a])
        c = math.cos(angles[a])
        for n in range(n_samples):
            t = start_time + n / sample_rate
            r = 0.5 * sound_speed * t
            px = r * s
            pz = -r * c
            acc = 0.0
            for l in range(n_elements):
                dx = px - element_x[l]
                distance = math.sqrt(dx * dx + pz * pz)
                position = n + (distance - r) / sound_speed * sample_rate
                shift = math.floor(position)
                lagrange_coefficients(position - shift, n_taps, coefficients)
                base = shift - offset
                for k in range(n_taps):
                    index = base + k
                    if 0 <= index < n_samples:
                        acc += weights[l] * coefficients[k] * signals[l, index]
            out[a, n] = acc
