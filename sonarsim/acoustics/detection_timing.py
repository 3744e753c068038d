"""Where in a beam the echo is: the sub-sample time t* of the "centroid" and "phase"
detectors (see detection), in samples from the beam's first."""

import numpy as np

from sonarsim._kernels.phase_zero import zero_crossings
from sonarsim.errors import SonarsimInputError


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


QUADRATIC_MIN_SAMPLES = 5
"""Samples from which the phase detector fits a parabola, not a line."""


REFINEMENTS = 2
"""The phase detector's refits of its parabola over the window centred on the zero so far."""


def zero_crossing_indices(halves, envelopes, peaks, smoothing, max_gap):
    """(index, residual RMS rad), each shape (A,): where each beam's split-aperture phase
    crosses zero, in samples, and the RMS residual of the line fitted to it.

    The phase is that of right x conj(left) averaged over ``smoothing`` samples. The span is
    the echo's main lobe: the samples around the envelope peak up to the first sample whose
    phase is outside the beam's main lobe (|phase| >= PHASE_LIMIT) while the envelope is at
    least ECHO_FLOOR of the peak, or up to the first run of more than ``max_gap`` samples
    (about one pulse) below ECHO_FLOOR: a speckle fade inside an oblique echo is bridged,
    silence is not, so isolated samples away from the echo never join the fit. Each moving
    mean is placed at its window's centre (half a sample early for an even window). Over the
    span the phase of the samples above ECHO_FLOOR is fitted by a parabola (a line below
    QUADRATIC_MIN_SAMPLES samples) weighted by envelope^2, and its zero nearest the line's is
    the first estimate; the residual reported is that fit's. Then, REFINEMENTS times, the
    parabola is refitted over the samples within the window centred on that zero that the
    span allows, weighted by the envelope, and t* is its zero: the phase across a main lobe
    is curved (the arrival angle is not linear in time), and a line over the whole lobe read
    2-7 mm deep on a flat seabed, the centred parabola 0.3 mm (benchmarks.phase_bias). The
    index is NaN (the triplet is invalid) where the peak itself is outside the main lobe,
    fewer than 3 samples are fitted, or the zero falls outside the span; the residual is NaN
    where nothing was fitted. (The residual is reported, not used to
    refuse: on flat, sloping and sine seabeds soundings with residuals of 0.3-0.8 rad are as
    good as the rest, 3-20 mm; only at the V's apex do they go with biased ones, and the
    gridding (``Profile.nodes``) handles that.)

    A Numba kernel walks out from each peak (``_kernels.phase_zero``), so the phase is computed
    over the echo, not the whole range gate; ``sonarsim.testing.zero_crossing_indices`` is its
    whole-record NumPy twin.
    """
    left, right = (np.ascontiguousarray(h, dtype=np.complex128) for h in halves)
    envelopes = np.ascontiguousarray(envelopes, dtype=np.float64)
    if not (left.shape == right.shape == envelopes.shape):
        raise SonarsimInputError(
            f"halves must be two arrays of the envelopes' shape {envelopes.shape}, got "
            f"{left.shape} and {right.shape}"
        )
    index = np.empty(envelopes.shape[0])
    residual = np.empty(envelopes.shape[0])
    zero_crossings(
        left, right, envelopes, np.ascontiguousarray(peaks, dtype=np.int64), ECHO_FLOOR,
        PHASE_LIMIT, int(smoothing), int(max_gap), QUADRATIC_MIN_SAMPLES, REFINEMENTS, index,
        residual,
    )  # fmt: skip
    return index, residual
