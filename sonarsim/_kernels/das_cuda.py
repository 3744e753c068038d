"""Plane-wave delay-and-sum on a CUDA GPU (numba.cuda): one thread per (beam, output sample).

out[a, n] = sum_l sum_k coefficients[a, l, k] signals[l, base[a, l] + n + k], zero outside
the record: the same K-point Lagrange interpolation as das.delay_and_sum_plane, with the
coefficients (weights included) and tap-0 offsets computed once on the host. Consecutive
threads read consecutive samples (coalesced). Imported only when a GPU path is asked for;
runs under the CUDA simulator (NUMBA_ENABLE_CUDASIM=1) for the tests, which have no GPU.
"""

from numba import cuda


@cuda.jit
def delay_and_sum_plane_cuda(signals, base, coefficients, out):
    n, a = cuda.grid(2)
    n_beams, n_samples = out.shape
    if n >= n_samples or a >= n_beams:
        return
    n_elements = signals.shape[0]
    n_taps = coefficients.shape[2]
    acc = 0.0
    for l in range(n_elements):
        first = base[a, l] + n
        for k in range(n_taps):
            index = first + k
            if 0 <= index < n_samples:
                acc += coefficients[a, l, k] * signals[l, index]
    out[a, n] = acc
