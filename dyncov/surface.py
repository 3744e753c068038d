"""The planar domain: a seabed surface z_b(x, y) on a grid, with area weights and density.

A surface is z on the grid of two increasing axes, x (nx) and y (ny), its points in row-major
order (y, then x), weighted by the trapezoid rule in both axes times the density phi, so that
sum_j w_j f_j is the integral of f phi dA over the rectangle. A strip (ny = 1) is the 1-D
domain under a track along x: its weights are the 1-D trapezoid weights (per metre of strip),
so its coverage error is the 1-D one. Integrals are over the projected area dx dy, as the 1-D
domain's are over the projected length dx.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from dyncov.domain import trapezoid_weights
from dyncov.errors import DyncovInputError


def _axis(name, values):
    axis = np.ascontiguousarray(values, dtype=np.float64)
    if axis.ndim != 1 or axis.shape[0] < 1:
        raise DyncovInputError(f"{name} must be a 1-D array of at least one value (m)")
    if not np.all(np.isfinite(axis)):
        raise DyncovInputError(f"{name} contains NaN or infinite values")
    if np.any(np.diff(axis) <= 0):
        raise DyncovInputError(f"{name} must be strictly increasing")
    return axis


def _weights(axis):
    """Trapezoid weights of an axis; a single value (a strip's y) weighs 1 (per metre)."""
    return np.ones(1) if axis.shape[0] == 1 else trapezoid_weights(axis)


@dataclass(frozen=True)
class SurfaceDomain:
    """z_b on a grid; see the module docstring. Arrays are read-only once built.

    Once built, ``weights`` (shape (M,), M = nx * ny) holds the area weights times the
    density, m^2 (m for a strip), and ``points`` (shape (M, 3), m) the (x, y, z) of every
    grid point, both in row-major order (y, then x).

    Parameters
    ----------
    x : ndarray, shape (nx,)
        The grid's x axis, m, strictly increasing (at least 2 values).
    y : ndarray, shape (ny,)
        The grid's y axis, m, strictly increasing (one value: a strip).
    z : ndarray, shape (ny, nx)
        Elevation of the seabed at each grid point, m (z up).
    density : ndarray, shape (ny, nx), or None
        The weighting phi, >= 0 and positive somewhere; None (the default) weighs every
        point 1.
    """

    x: np.ndarray
    y: np.ndarray
    z: np.ndarray
    density: np.ndarray | None = None
    weights: np.ndarray = field(init=False, repr=False)
    points: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        x, y = _axis("x", self.x), _axis("y", self.y)
        if x.shape[0] < 2:
            raise DyncovInputError("x must have at least 2 values")
        shape = (y.shape[0], x.shape[0])
        z = np.array(self.z, dtype=np.float64)
        if z.shape != shape:
            raise DyncovInputError(f"z must have shape {shape} (ny, nx), got {z.shape}")
        if not np.all(np.isfinite(z)):
            raise DyncovInputError("z contains NaN or infinite values")
        density = np.ones(shape) if self.density is None else self.density
        density = np.array(density, dtype=np.float64)
        if density.shape != shape or not np.all(np.isfinite(density)) or np.any(density < 0):
            raise DyncovInputError(f"density must be finite, >= 0, of shape {shape}")
        if not np.any(density > 0):
            raise DyncovInputError("density is zero everywhere: nothing to cover")
        weights = (np.outer(_weights(y), _weights(x)) * density).ravel()
        grid_x, grid_y = np.meshgrid(x, y)
        points = np.column_stack((grid_x.ravel(), grid_y.ravel(), z.ravel()))
        values = {"x": x, "y": y, "z": z, "density": density, "weights": weights}
        values["points"] = points
        for name, value in values.items():
            value.setflags(write=False)
            object.__setattr__(self, name, value)

    @property
    def size(self) -> int:
        """Number of grid points M = nx * ny."""
        return self.weights.shape[0]

    @property
    def shape(self) -> tuple[int, int]:
        """(ny, nx): the grid's shape, for reshaping per-point arrays."""
        return self.z.shape

    @property
    def is_strip(self) -> bool:
        """Whether this is a strip (one row: the 1-D seabed under a track along x)."""
        return self.y.shape[0] == 1

    @property
    def xy(self) -> np.ndarray:
        """(M, 2) m: the horizontal position of every grid point."""
        return self.points[:, :2]

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(x_min, x_max, y_min, y_max), m: the grid's rectangle."""
        return (float(self.x[0]), float(self.x[-1]), float(self.y[0]), float(self.y[-1]))

    @property
    def weighted_length(self) -> float:
        """Integral of the density over the surface, m^2 (m for a strip): the error's scale."""
        return float(self.weights.sum())

    def error(self, coverage: ArrayLike, c_star: float, exponent: float = 2.0) -> float:
        """e = sum w h(C* - P) / (C*^n sum w), h(d) = max(0, d)^n (1 at P = 0).

        Parameters
        ----------
        coverage : array_like, shape (M,) or (ny, nx)
            The coverage P at every grid point (units of P), raveled in row-major order.
        c_star : float
            The required coverage C*, > 0 (units of P).
        exponent : float
            The penalty exponent n (default 2).

        Returns
        -------
        float
            The normalised coverage error e: 1 at P = 0, 0 once every point of positive
            density has at least C*.
        """
        coverage = np.asarray(coverage, dtype=np.float64).ravel()
        if coverage.shape != self.weights.shape:
            raise DyncovInputError(
                f"coverage has {coverage.shape[0]} values for {self.weights.shape[0]} points"
            )
        deficit = np.maximum(0.0, c_star - coverage) ** exponent
        return float(self.weights @ deficit / (c_star**exponent * self.weighted_length))
