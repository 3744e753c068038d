"""dyncov's formulas in plain NumPy: the penalty h(x) = max(0, x)^n of paper eq. 6, its
derivative, the normalised error e, and the naive twin of the coverage-step kernel.

The kernel (dyncov._kernels) is what missions run; these are the same equations written
directly, for analysis and as the reference the tests and benchmarks compare the kernel with.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

if TYPE_CHECKING:
    from dyncov.domain import Domain


def penalty(x: ArrayLike, exponent: float) -> np.ndarray:
    """h(x) = max(0, x)^n, elementwise.

    Parameters
    ----------
    x : array_like
        The arguments x (a deficit C* - P, units of P).
    exponent : float
        The penalty exponent n.

    Returns
    -------
    ndarray
        h(x), float64, shaped as ``x``.
    """
    return np.maximum(np.asarray(x, dtype=np.float64), 0.0) ** exponent


def penalty_derivative(x: ArrayLike, exponent: float) -> np.ndarray:
    """h'(x) = n max(0, x)^(n-1), elementwise (zero for x <= 0).

    Parameters
    ----------
    x : array_like
        The arguments x (a deficit C* - P, units of P).
    exponent : float
        The penalty exponent n.

    Returns
    -------
    ndarray
        h'(x), float64, shaped as ``x``.
    """
    positive = np.maximum(np.asarray(x, dtype=np.float64), 0.0)
    return np.where(positive > 0.0, exponent * positive ** (exponent - 1.0), 0.0)


def normalised_error(coverage: ArrayLike, domain: Domain, c_star: float, exponent: float) -> float:
    """e = integral of h(C* - P) phi dq over D, divided by (C*)^n integral of phi (so e(0) = 1).

    Parameters
    ----------
    coverage : array_like, shape (n_points,)
        The coverage P (units of P).
    domain : dyncov.Domain
        The domain (its weights and weighted length).
    c_star : float
        The required coverage C* (units of P).
    exponent : float
        The penalty exponent n.

    Returns
    -------
    float
        The normalised error e.
    """
    deficit = c_star - np.asarray(coverage, dtype=np.float64)
    return float(np.sum(domain.weights * penalty(deficit, exponent))) / (
        c_star**exponent * domain.weighted_length
    )


def coverage_step(
    rate: np.ndarray,
    rate_gradient: np.ndarray,
    weights: np.ndarray,
    coverage: np.ndarray,
    c_star: float,
    exponent: float,
    footprint_rate: float,
    dt: float,
) -> tuple[np.ndarray, float, np.ndarray, np.ndarray]:
    """(P_next, error integral, gradient integrals, open points in footprints), by NumPy.

    Parameters
    ----------
    rate : ndarray, shape (N, M)
        The rates S_i at every point, P per s.
    rate_gradient : ndarray, shape (N, M) or (N, 2, M)
        dS_i/dq_i, P per s per m: on a line, or (dS/dq_x, dS/dq_y) on the plane.
    weights : ndarray, shape (M,)
        Trapezoid weights times density, m.
    coverage : ndarray, shape (M,)
        P before the step (units of P).
    c_star : float
        The required coverage C* (units of P).
    exponent : float
        The penalty exponent n.
    footprint_rate : float
        Rate at and above which a point is in a vehicle's footprint, P per s.
    dt : float
        The Euler step, s.

    Returns
    -------
    coverage_next : ndarray, shape (M,)
        P + dt sum_i S_i.
    error : float
        Integral of h(C* - P) phi over D (not normalised).
    gradient : ndarray, shape (N,) or (N, 2)
        Integral of h'(C* - P) dS_i/dq_i phi over D.
    open_count : ndarray, shape (N,), int
        Number of uncovered points in each vehicle's footprint.
    """
    deficit = c_star - coverage
    is_open = deficit > 0
    error = np.sum(weights * penalty(deficit, exponent))
    h_prime = penalty_derivative(deficit, exponent)
    gradient = (rate_gradient * (weights * h_prime)).sum(axis=-1)  # (N, M) or (N, 2, M)
    open_count = ((rate >= footprint_rate) & is_open[None, :]).sum(axis=1)
    return coverage + dt * rate.sum(axis=0), error, gradient, open_count
