"""Effective coverage P and the per-step integrals, on top of the Numba kernel."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from dyncov._kernels.coverage_step import coverage_step as _coverage_step_kernel
from dyncov._kernels.coverage_step_footprints import footprint_coverage_step
from dyncov.errors import DyncovInputError

BLOCK_SIZE = 512
"""Domain points per block of the parallel step; fixed so results do not depend on threads."""


@dataclass(frozen=True)
class StepIntegrals:
    """What one coverage step measured, all from P before the step.

    Attributes
    ----------
    error : float
        Integral of h(C* - P) phi over D (not normalised), (units of P)^n m.
    gradient : ndarray, shape (n_vehicles,) on a line, (n_vehicles, 2) on the plane
        Integral of h'(C* - P) dS_i/dq_i phi over D, for the nominal law.
    open_in_footprint : ndarray, shape (n_vehicles,), int
        Number of uncovered points (P < C*) in each vehicle's footprint (S >= footprint_rate).
    """

    error: float
    gradient: np.ndarray
    open_in_footprint: np.ndarray


@dataclass(frozen=True)
class Footprints:
    """Coverage rates at each vehicle's own points only (a sensor whose rate vanishes
    elsewhere, e.g. sonarsim's windowed MillsCrossSensor): vehicle i's points are
    ``index[offsets[i]:offsets[i + 1]]``.

    Attributes
    ----------
    offsets : ndarray, shape (N + 1,), int64
        Where each vehicle's points begin in ``index``: non-decreasing, offsets[0] = 0 and
        offsets[N] = nnz.
    index : ndarray, shape (nnz,), int64
        Domain point indices.
    rate : ndarray, shape (nnz,), float64
        S at those points, P per s.
    gradient : ndarray, shape (d, nnz), float64
        dS/dq per coordinate (d = 1 on a line, 2 on the plane), P per s per m.
    """

    offsets: np.ndarray
    index: np.ndarray
    rate: np.ndarray
    gradient: np.ndarray

    def silence(self, vehicles: ArrayLike) -> None:
        """Zero the rates and gradients of ``vehicles`` (a boolean mask of shape (N,)).

        Parameters
        ----------
        vehicles : array_like of bool, shape (N,)
            The vehicles whose points get no dose this step (the failed ones), in place.
        """
        for i in np.flatnonzero(vehicles):
            self.rate[self.offsets[i] : self.offsets[i + 1]] = 0.0
            self.gradient[:, self.offsets[i] : self.offsets[i + 1]] = 0.0


class CoverageAccumulator:
    """Owns P on a domain and advances it by forward Euler: P += dt * sum_i S_i.

    P itself is the attribute ``coverage``, an ndarray of shape (n_points,), zero at first.

    Parameters
    ----------
    weights : array_like, shape (n_points,)
        Trapezoid weights times density, m.
    n_vehicles : int
        Number of vehicles N.
    c_star : float, > 0
        The required coverage C* (units of P).
    exponent : float, > 1
        The penalty exponent n.
    footprint_rate : float, >= 0
        Rate at and above which a point is in a vehicle's footprint, P per s.
    n_coordinates : int
        1 (vehicles on a line) or 2 (on the plane).
    """

    def __init__(
        self,
        weights: ArrayLike,
        n_vehicles: int,
        *,
        c_star: float,
        exponent: float,
        footprint_rate: float,
        n_coordinates: int = 1,
    ):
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
        if n_coordinates not in (1, 2):
            raise DyncovInputError(f"n_coordinates = {n_coordinates!r}: must be 1 or 2")
        self.n_coordinates = int(n_coordinates)
        n_points = self.weights.shape[0]
        n_blocks = -(-n_points // BLOCK_SIZE)
        self.coverage = np.zeros(n_points)
        self._coverage_next = np.zeros(n_points)
        self._error_partial = np.zeros(n_blocks)
        self._gradient_partial = np.zeros((n_blocks, self.n_vehicles, self.n_coordinates))
        self._open_partial = np.zeros((n_blocks, self.n_vehicles), dtype=np.int64)

    def step(self, rate: np.ndarray, rate_gradient: np.ndarray, dt: float) -> StepIntegrals:
        """Measure the integrals on the current P, then advance P by one Euler step of dt (s).

        The stepped P becomes current at :meth:`commit`.

        Parameters
        ----------
        rate : ndarray, shape (n_vehicles, n_points), float64
            The coverage rate S_i of every vehicle at every point, P per s.
        rate_gradient : ndarray, float64, shape (n_vehicles, n_points) or (n_vehicles, 2, n_points)
            dS_i/dq_i, P per s per m: shape (n_vehicles, n_points) on a line,
            (n_vehicles, 2, n_points) on the plane (dS/dq_x, dS/dq_y).
        dt : float
            The Euler step, s.

        Returns
        -------
        StepIntegrals
            The integrals measured on P before the step.
        """
        n, m = self.n_vehicles, self.weights.shape[0]
        gradient_shape = (n, m) if self.n_coordinates == 1 else (n, self.n_coordinates, m)
        for name, array, expected in (
            ("rate", rate, (n, m)),
            ("rate_gradient", rate_gradient, gradient_shape),
        ):
            if array.shape != expected or array.dtype != np.float64:
                raise DyncovInputError(
                    f"{name} must be float64 of shape {expected}, got {array.dtype} {array.shape}"
                )
        _coverage_step_kernel(
            np.ascontiguousarray(rate),
            np.ascontiguousarray(rate_gradient).reshape(n, self.n_coordinates, m),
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
            gradient=_squeeze(self._gradient_partial.sum(axis=0)),
            open_in_footprint=self._open_partial.sum(axis=0),
        )
        return integrals

    def step_footprints(self, footprints: Footprints, dt: float) -> StepIntegrals:
        """As :meth:`step`, with the rates given on each vehicle's footprint only (Footprints).

        Points outside every footprint get no dose.

        Parameters
        ----------
        footprints : Footprints
            The rates and gradients of every vehicle on its own points (d = n_coordinates).
        dt : float
            The Euler step, s.

        Returns
        -------
        StepIntegrals
            The integrals measured on P before the step.
        """
        n, m, d = self.n_vehicles, self.weights.shape[0], self.n_coordinates
        offsets = np.asarray(footprints.offsets)
        nnz = footprints.index.shape[0]
        if (
            offsets.shape != (n + 1,)
            or offsets[0] != 0
            or offsets[-1] != nnz
            or np.any(np.diff(offsets) < 0)
            or footprints.rate.shape != (nnz,)
            or footprints.gradient.shape != (d, nnz)
        ):
            raise DyncovInputError(
                f"footprints: offsets must run from 0 to nnz = {nnz} over {n} vehicles, "
                f"rate (nnz,) and gradient ({d}, nnz)"
            )
        if nnz and (footprints.index.min() < 0 or footprints.index.max() >= m):
            raise DyncovInputError(f"footprints: point indices must lie in [0, {m})")
        gradient = np.empty((n, d))
        n_open = np.empty(n, dtype=np.int64)
        footprint_coverage_step(
            offsets,
            footprints.index,
            footprints.rate,
            footprints.gradient,
            self.weights,
            self.coverage,
            self.c_star,
            self.exponent,
            self.footprint_rate,
            float(dt),
            BLOCK_SIZE,
            self._coverage_next,
            self._error_partial,
            gradient,
            n_open,
        )
        return StepIntegrals(
            error=float(self._error_partial.sum()),
            gradient=_squeeze(gradient),
            open_in_footprint=n_open,
        )

    def commit(self) -> None:
        """Make the stepped coverage current (call after deciding the step is taken)."""
        self.coverage, self._coverage_next = self._coverage_next, self.coverage


def _squeeze(gradient):
    """(n_vehicles, 1) -> (n_vehicles,) on a line; (n_vehicles, 2) kept on the plane."""
    return gradient[:, 0] if gradient.shape[1] == 1 else gradient
