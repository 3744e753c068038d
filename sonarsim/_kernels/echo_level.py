"""The mean echo power of each element's signal over the span its echoes occupy."""

from numba import njit, prange

from sonarsim._kernels._jit import JIT_OPTIONS


@njit(parallel=True, **JIT_OPTIONS)
def present_power(signals, power, present):
    """For each row of ``signals`` (real or complex, (L, N)): power[l] = the mean of |x|^2
    from its first to its last non-zero sample and present[l] = whether it has one (else
    power[l] = 0). Each row is scanned from both ends to its extent, then summed over it."""
    n_rows, n_samples = signals.shape
    for l in prange(n_rows):
        row = signals[l]
        first = 0
        while first < n_samples and row[first] == 0:
            first += 1
        last = n_samples - 1
        while last > first and row[last] == 0:
            last -= 1
        present[l] = first < n_samples
        total = 0.0
        for n in range(first, last + 1):
            value = row[n]
            total += value.real * value.real + value.imag * value.imag
        power[l] = total / (last - first + 1) if present[l] else 0.0
