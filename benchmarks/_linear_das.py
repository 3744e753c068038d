"""The real-time yardstick of the ping benchmark: a plain Numba delay-and-sum with linear
interpolation (no polyphase bank, no blocking), parallel over beams."""

import math

from numba import njit, prange


@njit(parallel=True, cache=True)
def linear_das(signals, delays, out):
    """out[a, n] = sum_l signals[l, n + d] linearly interpolated at d = delays[a, l] samples
    (zero outside the record)."""
    n_elements, n_samples = signals.shape
    for a in prange(out.shape[0]):
        for l in range(n_elements):
            d = delays[a, l]
            shift = math.floor(d)
            frac = d - shift
            low = max(0, -shift)
            high = min(n_samples, n_samples - shift - 1)
            for n in range(low, high):
                i = n + shift
                out[a, n] += signals[l, i] + frac * (signals[l, i + 1] - signals[l, i])
