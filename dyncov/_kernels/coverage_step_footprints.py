"""One forward-Euler step of effective coverage on footprints: the rates of each vehicle at
its own points only (compressed rows: offsets, index, rate, gradient), the same integrals as
coverage_step.py:

    error       = sum_j w_j h(C* - P_j)                     (every point, in fixed blocks)
    gradient_ic = sum over i's points j of w_j h'(C* - P_j) dS_ij/dq_ic
    open_i      = #{i's points j : C* - P_j > 0 and S_ij >= footprint_rate}
    P_next      = P + dt sum_i S_i                          (added vehicle by vehicle)

The error's blocks and the vehicles are parallel (independent outputs); P_next is added in
one fixed order, so results do not depend on the thread count. A point outside every
footprint keeps its P exactly.
"""

from numba import njit, prange

from dyncov._kernels._jit import JIT_OPTIONS


@njit(parallel=True, **JIT_OPTIONS)
def footprint_coverage_step(
    offsets,
    index,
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
    out_gradient,
    out_open,
):
    n_points = coverage.shape[0]
    for b in prange(out_error_partial.shape[0]):
        error = 0.0
        for j in range(b * block_size, min(n_points, (b + 1) * block_size)):
            deficit = c_star - coverage[j]
            if deficit > 0.0:
                # as coverage_step.py (pow(x, 1) = x exactly: the fast path changes nothing)
                power = deficit if exponent == 2.0 else deficit ** (exponent - 1.0)
                error += weights[j] * power * deficit
            out_coverage_next[j] = coverage[j]
        out_error_partial[b] = error
    n_coordinates = rate_gradient.shape[0]  # rate_gradient: (n_coordinates, nnz)
    for i in prange(offsets.shape[0] - 1):
        n_open = 0
        for c in range(n_coordinates):
            out_gradient[i, c] = 0.0
        for k in range(offsets[i], offsets[i + 1]):
            deficit = c_star - coverage[index[k]]
            if deficit > 0.0:
                power = deficit if exponent == 2.0 else deficit ** (exponent - 1.0)
                slope = weights[index[k]] * exponent * power
                for c in range(n_coordinates):
                    out_gradient[i, c] += slope * rate_gradient[c, k]
                n_open += rate[k] >= footprint_rate
        out_open[i] = n_open
    for k in range(index.shape[0]):
        out_coverage_next[index[k]] += dt * rate[k]
