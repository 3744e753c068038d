"""Where in a beam the echo is: the sub-sample time t* of the "centroid" and "phase"
detectors (see detection), in samples from the beam's first."""

import numpy as np


def _region(row, peak):
    """First and last index of the contiguous samples around ``peak`` above half of it."""
    half = 0.5 * row[peak]
    above = row >= half
    low = peak
    while low > 0 and above[low - 1]:
        low -= 1
    high = peak
    while high < row.shape[0] - 1 and above[high + 1]:
        high += 1
    return low, high


def centroid_index(row, peak):
    """The energy centroid of row^2 over the contiguous samples around ``peak`` above half of
    it (the "centroid" detector's t*, in samples)."""
    low, high = _region(row, peak)
    energy = row[low : high + 1] ** 2
    return float(np.sum(np.arange(low, high + 1) * energy) / np.sum(energy))


PHASE_LIMIT = 1.5
"""rad: |phase| below this is inside the main lobe (the wrap at the first null is pi)."""


ECHO_FLOOR = 0.05
"""The phase detector's span ends where the envelope falls below this fraction of its peak."""


def zero_crossing_index(phase, row, peak, max_gap=1):
    """(index where the split-aperture phase crosses zero, RMS residual of the fit, rad).

    The span is the echo's main lobe: the samples around the envelope peak up to the first
    sample whose phase is outside the beam's main lobe (|phase| >= PHASE_LIMIT) while the
    envelope is at least ECHO_FLOOR of the peak, or up to the first run of more than
    ``max_gap`` samples (about one pulse) below ECHO_FLOOR: a speckle fade inside an oblique
    echo is bridged, silence is not, so isolated samples away from the echo never join the fit.
    Over the span the phase of the samples above ECHO_FLOOR is fitted by a line, weighted by
    envelope^2, and t* is its zero. The index is NaN (the triplet is invalid) where the peak
    itself is outside the main lobe, fewer than 3 samples are fitted, the zero falls outside
    the span; the residual is NaN where no line was fitted. (The residual is reported, not
    used to refuse: on flat, sloping and sine seabeds soundings with residuals of 0.3-0.8 rad
    are as good as the rest, 3-20 mm; only at the V's apex do they go with biased ones, and
    the gridding (``Profile.nodes``) handles that.)
    """
    faint = row < ECHO_FLOOR * row[peak]
    wild = ~faint & (np.abs(phase) >= PHASE_LIMIT)
    if wild[peak] or faint[peak]:
        return np.nan, np.nan
    ends = wild.copy()
    edges = np.flatnonzero(np.diff(np.concatenate(([0], faint.astype(np.int8), [0]))))
    for start, stop in zip(edges[0::2], edges[1::2], strict=True):  # runs of faint samples
        if stop - start > max_gap:
            ends[start:stop] = True
    breaks = np.flatnonzero(ends)
    position = np.searchsorted(breaks, peak)
    low = breaks[position - 1] + 1 if position > 0 else 0
    high = breaks[position] if position < breaks.size else row.shape[0]
    use = ~faint[low:high]
    if np.count_nonzero(use) < 3:
        return np.nan, np.nan
    n = np.arange(low, high, dtype=np.float64)[use]
    fitted = phase[low:high][use]
    weight = row[low:high][use] ** 2
    total = np.sum(weight)
    n_mean = np.sum(weight * n) / total
    phase_mean = np.sum(weight * fitted) / total
    spread = np.sum(weight * (n - n_mean) ** 2)
    if spread <= 0:
        return np.nan, np.nan
    slope = np.sum(weight * (n - n_mean) * (fitted - phase_mean)) / spread
    residual = fitted - phase_mean - slope * (n - n_mean)
    residual_rms = float(np.sqrt(np.sum(weight * residual**2) / total))
    if slope == 0:
        return np.nan, residual_rms
    zero = n_mean - phase_mean / slope
    if not (low <= zero <= high - 1):
        return np.nan, residual_rms
    return float(zero), residual_rms
