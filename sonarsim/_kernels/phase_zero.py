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
def window_offset(smoothing):
    """Samples by which the moving mean labelled i is centred before i: its window
    [i - smoothing // 2, i - smoothing // 2 + smoothing - 1] is centred at i - 1/2 when
    ``smoothing`` is even (at i when odd)."""
    return smoothing // 2 - 0.5 * (smoothing - 1)


@njit(**JIT_OPTIONS)
def nearest_quadratic_root(a, b, c, guess):
    """The root of a + b u + c u^2 nearest ``guess`` (NaN where it has none)."""
    if c == 0.0:
        return -a / b if b != 0.0 else np.nan
    discriminant = b * b - 4.0 * a * c
    if discriminant < 0.0:
        return np.nan
    q = -0.5 * (b + math.copysign(math.sqrt(discriminant), b))
    first = q / c
    if q == 0.0:
        return first
    second = a / q
    return first if abs(first - guess) <= abs(second - guess) else second


@njit(**JIT_OPTIONS)
def parabola_zero(times, phases, weights, centre, half_width, guess, min_quadratic):
    """(zero, residual RMS, samples) of the weighted least-squares parabola (a line below
    ``min_quadratic`` samples) through the (times, phases) with |time - centre| <=
    half_width: its zero nearest ``guess`` (NaN: nearest the line's zero), NaN where the fit
    is degenerate or has no zero."""
    total = 0.0
    time_sum = 0.0
    count = 0
    for k in range(times.shape[0]):
        if abs(times[k] - centre) <= half_width:
            count += 1
            total += weights[k]
            time_sum += weights[k] * times[k]
    if count < 3 or total <= 0.0:
        return np.nan, np.nan, count
    mean = time_sum / total
    # weighted moments of u = time - mean (the first is 0) and of the phase against them
    s2 = s3 = s4 = t0 = t1 = t2 = 0.0
    for k in range(times.shape[0]):
        if abs(times[k] - centre) <= half_width:
            w = weights[k]
            u = times[k] - mean
            s2 += w * u * u
            s3 += w * u * u * u
            s4 += w * u * u * u * u
            t0 += w * phases[k]
            t1 += w * u * phases[k]
            t2 += w * u * u * phases[k]
    if s2 <= 0.0:
        return np.nan, np.nan, count
    a = t0 / total  # the line a + b u
    b = t1 / s2
    c = 0.0
    if np.isnan(guess):
        if b == 0.0:
            return np.nan, np.nan, count
        guess = mean - a / b
    determinant = total * (s2 * s4 - s3 * s3) - s2 * s2 * s2
    if count >= min_quadratic and determinant > 0.0:  # the normal equations, Cramer
        a = (t0 * (s2 * s4 - s3 * s3) + s2 * (t1 * s3 - s2 * t2)) / determinant
        b = (total * (t1 * s4 - s3 * t2) + s2 * (s3 * t0 - s2 * t1)) / determinant
        c = (total * (s2 * t2 - s3 * t1) - s2 * s2 * t0) / determinant
    squares = 0.0
    for k in range(times.shape[0]):
        if abs(times[k] - centre) <= half_width:
            u = times[k] - mean
            r = phases[k] - a - b * u - c * u * u
            squares += weights[k] * r * r
    residual = math.sqrt(squares / total)
    return mean + nearest_quadratic_root(a, b, c, guess - mean), residual, count


@njit(**JIT_OPTIONS)
def zero_crossing(left, right, row, peak, echo_floor, limit, smoothing, max_gap, min_quadratic,
                  refinements):  # fmt: skip
    """(index, residual RMS rad) of one beam; NaN where it is refused (see module)."""
    floor = echo_floor * row[peak]
    if abs(smoothed_phase(left, right, peak, smoothing)) >= limit:  # the peak is never faint
        return np.nan, np.nan
    low, high = _span(left, right, row, peak, floor, limit, smoothing, max_gap)
    count = 0
    for j in range(low, high):
        if row[j] >= floor:
            count += 1
    if count < 3:
        return np.nan, np.nan
    times = np.empty(count)  # samples, where each moving mean is centred
    phases = np.empty(count)
    power = np.empty(count)
    amplitude = np.empty(count)
    k = 0
    offset = window_offset(smoothing)
    for j in range(low, high):
        if row[j] >= floor:
            times[k] = j - offset
            phases[k] = smoothed_phase(left, right, j, smoothing)
            power[k] = row[j] * row[j]
            amplitude[k] = row[j]
            k += 1
    # the span's parabola under envelope^2 (its zero nearest the line's) gives the zero's first
    # estimate and the residual reported; then parabolas over windows centred on the zero
    zero, residual, _ = parabola_zero(times, phases, power, times[0], np.inf, np.nan, min_quadratic)
    for _ in range(refinements):
        if not np.isfinite(zero):
            break
        half_width = min(zero - times[0], times[count - 1] - zero)
        refined, _, used = parabola_zero(
            times, phases, amplitude, zero, half_width, zero, min_quadratic
        )
        if used < min_quadratic or not np.isfinite(refined):
            break
        zero = refined
    if not (low - offset <= zero <= high - 1 - offset):
        return np.nan, residual
    return zero, residual


@njit(parallel=True, **JIT_OPTIONS)
def zero_crossings(left, right, envelopes, peaks, echo_floor, limit, smoothing, max_gap,
                   min_quadratic, refinements, index, residual):  # fmt: skip
    """``zero_crossing`` of every beam (rows of the complex half beams ``left``, ``right`` and
    of ``envelopes``) into ``index`` and ``residual``; a beam whose peak is 0 gets NaN."""
    for a in prange(envelopes.shape[0]):
        if envelopes[a, peaks[a]] <= 0.0:
            index[a] = np.nan
            residual[a] = np.nan
            continue
        index[a], residual[a] = zero_crossing(
            left[a], right[a], envelopes[a], peaks[a], echo_floor, limit, smoothing, max_gap,
            min_quadratic, refinements,
        )  # fmt: skip
