"""Effective coverage P and the per-step integrals, on top of the Numba kernel."""

from dataclasses import dataclass

import numpy as np

from ._kernels.coverage_step import coverage_step as _coverage_step_kernel
from .errors import DyncovInputError

BLOCK_SIZE = 512
"""Domain points per block of the parallel step; fixed so results do not depend on threads."""


@dataclass(frozen=True)
class StepIntegrals:
    """What one coverage step measured, all from P before the step.

    Attributes
    ----------
    error : float
        Integral of h(C* - P) phi over D (not normalised), (units of P)^n m.
    gradient : ndarray, shape (n_vehicles,)
        Integral of h'(C* - P) dS_i/dq_i phi over D, for the nominal law.
    open_in_footprint : ndarray, shape (n_vehicles,), int
        Number of uncovered points (P < C*) in each vehicle's footprint (S >= footprint_rate).
    """

    error: float
    gradient: np.ndarray
    open_in_footprint: np.ndarray


class CoverageAccumulator:
    """Owns P on a domain and advances it by forward Euler: P += dt * sum_i S_i.

    Parameters
    ----------
    weights : ndarray, shape (n_points,), trapezoid weights times density, m
    n_vehicles : int
    c_star : float, > 0, the required coverage C*
    exponent : float, > 1, the penalty exponent n
    footprint_rate : float, >= 0, rate at and above which a point is in a vehicle's footprint
    """

    def __init__(self, weights, n_vehicles, *, c_star, exponent, footprint_rate):
        self.weights = np.ascontiguousarray(weights, dtype=np.float64)
        if self.weights.ndim != 1:
            raise DyncovInputError(f"weights must be 1-D, got shape {self.weights.shape}")
        if not (np.isfinite(c_star) and c_star > 0):
            raise DyncovInputError(f"c_star must be finite and > 0, got {c_star}")
        if not (np.isfinite(exponent) and exponent > 1):
            raise DyncovInputError(f"penalty exponent must be > 1, got {exponent}")
        self.n_vehicles = int(n_vehicles)
        self.c_star = float(c_star)
        self.exponent = float(exponent)
        self.footprint_rate = float(footprint_rate)
        n_points = self.weights.shape[0]
        n_blocks = -(-n_points // BLOCK_SIZE)
        self.coverage = np.zeros(n_points)
        self._coverage_next = np.zeros(n_points)
        self._error_partial = np.zeros(n_blocks)
        self._gradient_partial = np.zeros((n_blocks, self.n_vehicles))
        self._open_partial = np.zeros((n_blocks, self.n_vehicles), dtype=np.int64)

    def step(self, rate, rate_gradient, dt):
        """Measure the integrals on the current P, then advance P by one Euler step of dt (s).

        Parameters
        ----------
        rate, rate_gradient : ndarray, shape (n_vehicles, n_points), float64, C-contiguous

        Returns
        -------
        StepIntegrals
        """
        expected = (self.n_vehicles, self.weights.shape[0])
        for name, array in (("rate", rate), ("rate_gradient", rate_gradient)):
            if array.shape != expected or array.dtype != np.float64:
                raise DyncovInputError(
                    f"{name} must be float64 of shape {expected}, got {array.dtype} {array.shape}"
                )
        _coverage_step_kernel(
            np.ascontiguousarray(rate),
            np.ascontiguousarray(rate_gradient),
            self.weights,
            self.coverage,
            self.c_star,
            self.exponent,
            self.footprint_rate,
            float(dt),
            BLOCK_SIZE,
            self._coverage_next,
            self._error_partial,
            self._gradient_partial,
            self._open_partial,
        )
        integrals = StepIntegrals(
            error=float(self._error_partial.sum()),
            gradient=self._gradient_partial.sum(axis=0),
            open_in_footprint=self._open_partial.sum(axis=0),
        )
        return integrals

    def commit(self):
        """Make the stepped coverage current (call after deciding the step is taken)."""
        self.coverage, self._coverage_next = self._coverage_next, self.coverage
