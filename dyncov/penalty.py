"""The penalty h(x) = max(0, x)^n of paper eq. 6 and its derivative (NumPy, for analysis)."""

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
