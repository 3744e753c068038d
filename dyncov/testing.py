"""dyncov's formulas in plain NumPy: the penalty h(x) = max(0, x)^n of paper eq. 6, its
derivative, the normalised error e, and the naive twin of the coverage-step kernel.

The kernel (dyncov._kernels) is what missions run; these are the same equations written
directly, for analysis and as the reference the tests and benchmarks compare the kernel with.
"""

import numpy as np


def penalty(x, exponent):
    """h(x) = max(0, x)^n, elementwise."""
    return np.maximum(np.asarray(x, dtype=np.float64), 0.0) ** exponent


def penalty_derivative(x, exponent):
    """h'(x) = n max(0, x)^(n-1), elementwise (zero for x <= 0)."""
    positive = np.maximum(np.asarray(x, dtype=np.float64), 0.0)
    return np.where(positive > 0.0, exponent * positive ** (exponent - 1.0), 0.0)


def normalised_error(coverage, domain, c_star, exponent):
    """e = integral of h(C* - P) phi dq over D, divided by (C*)^n integral of phi (so e(0) = 1)."""
    deficit = c_star - np.asarray(coverage, dtype=np.float64)
    return float(np.sum(domain.weights * penalty(deficit, exponent))) / (
        c_star**exponent * domain.weighted_length
    )


def coverage_step(rate, rate_gradient, weights, coverage, c_star, exponent, footprint_rate, dt):
    """(P_next, error integral, gradient integrals, open points in footprints), by NumPy."""
    deficit = c_star - coverage
    is_open = deficit > 0
    error = np.sum(weights * penalty(deficit, exponent))
    h_prime = penalty_derivative(deficit, exponent)
    gradient = (rate_gradient * (weights * h_prime)).sum(axis=-1)  # (N, M) or (N, 2, M)
    open_count = ((rate >= footprint_rate) & is_open[None, :]).sum(axis=1)
    return coverage + dt * rate.sum(axis=0), error, gradient, open_count
