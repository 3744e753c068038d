"""One forward-Euler step of effective coverage, with the integrals the control laws need.

For every domain point j (weights w_j: trapezoid rule, or area weights, times density phi) and
vehicle i, with the coverage rate S_ij and its derivatives dS_ij/dq_ic with respect to each
coordinate c of the vehicle's position (one on a line, two on the plane) from a sensor model:

    deficit_j       = C* - P_j
    error           = sum_j w_j h(deficit_j),          h(x) = max(0, x)^n
    gradient_ic     = sum_j w_j h'(deficit_j) dS_ij/dq_ic
    open_i          = #{j : deficit_j > 0 and S_ij >= footprint_rate}
    P_next_j        = P_j + dt * sum_i S_ij

The domain is cut into fixed blocks; each block writes its own partial sums (independent
outputs, so the parallel loop never shares an accumulator) and the caller adds the partials in
block order. Results therefore do not depend on the thread count.
"""

import numpy as np
from numba import njit, prange

from dyncov._kernels._jit import JIT_OPTIONS


@njit(parallel=True, **JIT_OPTIONS)
def coverage_step(
    rate,
    rate_gradient,
    weights,
    coverage,
    c_star,
    exponent,
    footprint_rate,
    dt,
    block_size,
    out_coverage_next,
    out_error_partial,
    out_gradient_partial,
    out_open_partial,
):
    n_vehicles, n_points = rate.shape
    n_coordinates = rate_gradient.shape[1]  # rate_gradient: (n_vehicles, n_coordinates, n_points)
    n_blocks = out_error_partial.shape[0]
    for b in prange(n_blocks):
        start = b * block_size
        stop = min(n_points, start + block_size)
        width = stop - start
        slope = np.zeros(width)  # w_j h'(deficit_j), zero where covered
        is_open = np.zeros(width, dtype=np.bool_)  # deficit_j > 0
        increment = np.zeros(width)
        error = 0.0
        for jj in range(width):
            deficit = c_star - coverage[start + jj]
            if deficit > 0.0:
                # pow(x, 1) = x exactly: the fast path for n = 2 changes no result
                power = deficit if exponent == 2.0 else deficit ** (exponent - 1.0)
                slope[jj] = weights[start + jj] * exponent * power
                error += weights[start + jj] * power * deficit
                is_open[jj] = True
        out_error_partial[b] = error
        for i in range(n_vehicles):
            n_open = 0
            jj = 0
            while jj + 4 <= width:
                for u in range(4):
                    r = rate[i, start + jj + u]
                    increment[jj + u] += r
                    n_open += is_open[jj + u] & (r >= footprint_rate)
                jj += 4
            while jj < width:
                r = rate[i, start + jj]
                increment[jj] += r
                n_open += is_open[jj] & (r >= footprint_rate)
                jj += 1
            out_open_partial[b, i] = n_open
            for c in range(n_coordinates):
                # branch-free, with four interleaved partial sums (a fixed order, so results
                # stay deterministic without fastmath) so that the loop can use SIMD lanes
                g0 = 0.0
                g1 = 0.0
                g2 = 0.0
                g3 = 0.0
                jj = 0
                while jj + 4 <= width:
                    j = start + jj
                    g0 += slope[jj] * rate_gradient[i, c, j]
                    g1 += slope[jj + 1] * rate_gradient[i, c, j + 1]
                    g2 += slope[jj + 2] * rate_gradient[i, c, j + 2]
                    g3 += slope[jj + 3] * rate_gradient[i, c, j + 3]
                    jj += 4
                while jj < width:
                    g0 += slope[jj] * rate_gradient[i, c, start + jj]
                    jj += 1
                out_gradient_partial[b, i, c] = (g0 + g1) + (g2 + g3)
        for jj in range(width):
            out_coverage_next[start + jj] = coverage[start + jj] + dt * increment[jj]
