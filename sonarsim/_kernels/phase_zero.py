"""The split-aperture ("phase") detector's zero crossing, walked out from each beam's peak.

The span, the fit and the refusals are those of ``sonarsim.testing.zero_crossing_index`` (its
docstring states them); the smoothed phase arg(mean over ``smoothing`` samples of
right x conj(left)) is evaluated only at the samples the span reaches from the peak, not over
the whole record, so a beam costs its echo's length, not the range gate's.
"""

import math

import numpy as np
from numba import njit, prange

from sonarsim._kernels._jit import JIT_OPTIONS


@njit(**JIT_OPTIONS)
def smoothed_phase(left, right, i, smoothing):
    """arg of the moving mean of right x conj(left) over [i - smoothing // 2, ... +
    smoothing - 1], the record reflected at its ends (scipy.ndimage's mode "reflect")."""
    n = left.shape[0]
    first = i - smoothing // 2
    total_re = 0.0
    total_im = 0.0
    for k in range(first, first + smoothing):
        j = k
        if j < 0:
            j = -j - 1
        elif j >= n:
            j = 2 * n - j - 1
        j = min(max(j, 0), n - 1)
        a = left[j]
        b = right[j]
        total_re += b.real * a.real + b.imag * a.imag
        total_im += b.imag * a.real - b.real * a.imag
    return math.atan2(total_im / smoothing, total_re / smoothing)


@njit(**JIT_OPTIONS)
def _span(left, right, row, peak, floor, limit, smoothing, max_gap):
    """(low, high) of the samples around ``peak`` up to the first break on each side: a
    sample at or above ``floor`` whose |phase| >= limit, or a run of more than max_gap
    samples below ``floor`` (low: one past the break; high: the break)."""
    n = row.shape[0]
    high = n
    run = 0
    for j in range(peak + 1, n):
        if row[j] < floor:
            run += 1
            if run > max_gap:
                high = j - run + 1
                break
        else:
            run = 0
            if abs(smoothed_phase(left, right, j, smoothing)) >= limit:
                high = j
                break
    low = 0
    run = 0
    for j in range(peak - 1, -1, -1):
        if row[j] < floor:
            run += 1
            if run > max_gap:
                low = j + run
                break
        else:
            run = 0
            if abs(smoothed_phase(left, right, j, smoothing)) >= limit:
                low = j + 1
                break
    return low, high


@njit(**JIT_OPTIONS)
def zero_crossing(left, right, row, peak, echo_floor, limit, smoothing, max_gap):
    """(index, residual RMS rad) of one beam; NaN where it is refused (see module)."""
    floor = echo_floor * row[peak]
    if abs(smoothed_phase(left, right, peak, smoothing)) >= limit:  # the peak is never faint
        return np.nan, np.nan
    low, high = _span(left, right, row, peak, floor, limit, smoothing, max_gap)
    count = 0
    total = 0.0
    n_sum = 0.0
    phase_sum = 0.0
    for j in range(low, high):
        if row[j] >= floor:
            w = row[j] * row[j]
            count += 1
            total += w
            n_sum += w * j
            phase_sum += w * smoothed_phase(left, right, j, smoothing)
    if count < 3:
        return np.nan, np.nan
    n_mean = n_sum / total
    phase_mean = phase_sum / total
    spread = 0.0
    covariance = 0.0
    for j in range(low, high):
        if row[j] >= floor:
            w = row[j] * row[j]
            d = j - n_mean
            spread += w * d * d
            covariance += w * d * (smoothed_phase(left, right, j, smoothing) - phase_mean)
    if spread <= 0.0:
        return np.nan, np.nan
    slope = covariance / spread
    squares = 0.0
    for j in range(low, high):
        if row[j] >= floor:
            w = row[j] * row[j]
            r = smoothed_phase(left, right, j, smoothing) - phase_mean - slope * (j - n_mean)
            squares += w * r * r
    residual = math.sqrt(squares / total)
    if slope == 0.0:
        return np.nan, residual
    zero = n_mean - phase_mean / slope
    if not (low <= zero <= high - 1):
        return np.nan, residual
    return zero, residual


@njit(parallel=True, **JIT_OPTIONS)
def zero_crossings(left, right, envelopes, peaks, echo_floor, limit, smoothing, max_gap,
                   index, residual):  # fmt: skip
    """``zero_crossing`` of every beam (rows of the complex half beams ``left``, ``right`` and
    of ``envelopes``) into ``index`` and ``residual``; a beam whose peak is 0 gets NaN."""
    for a in prange(envelopes.shape[0]):
        if envelopes[a, peaks[a]] <= 0.0:
            index[a] = np.nan
            residual[a] = np.nan
            continue
        index[a], residual[a] = zero_crossing(
            left[a], right[a], envelopes[a], peaks[a], echo_floor, limit, smoothing, max_gap
        )
