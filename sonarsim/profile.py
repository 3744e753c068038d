"""The seabed profile from soundings: gridding (x*, z*) into cells along x."""

from dataclasses import dataclass

import numpy as np

from .errors import SonarsimInputError


@dataclass(frozen=True)
class Profile:
    """A gridded seabed profile.

    Attributes
    ----------
    edges : ndarray, shape (K + 1,), m, cell edges along x
    x, z : ndarray, shape (K,), m: median x* and median z* of the soundings in each cell
        (NaN where a cell has none). Medians of both keep (x, z) on a straight seabed inside
        the cell, so a steep slope does not bias z by the slope times the cell offset.
    count : ndarray, shape (K,), int, soundings per cell
    spread : ndarray, shape (K,), m, median absolute deviation of z* about the cell's line
        through the medians (its slope from the medians of the two halves of the cell, so
        that outliers do not tilt it; NaN where empty)
    """

    edges: np.ndarray
    x: np.ndarray
    z: np.ndarray
    count: np.ndarray
    spread: np.ndarray

    def rmse(self, true_elevation):
        """Vertical RMSE against the true seabed z_b(x) at the cells' x, m (filled cells)."""
        filled = self.count > 0
        error = self.z[filled] - true_elevation(self.x[filled])
        return float(np.sqrt(np.mean(error**2)))

    def elevation_at(self, x, fallback):
        """z at ``x`` by linear interpolation between filled cells; ``fallback`` outside."""
        filled = self.count > 0
        if not np.any(filled):
            return np.full_like(np.asarray(x, dtype=np.float64), fallback)
        return np.interp(x, self.x[filled], self.z[filled], left=fallback, right=fallback)


def grid_profile(x, z, *, edges):
    """Median-per-cell profile of soundings (x, z) on cells with the given edges.

    Parameters
    ----------
    x, z : ndarray, shape (S,), m
    edges : ndarray, shape (K + 1,), m, increasing

    Returns
    -------
    Profile
    """
    x = np.asarray(x, dtype=np.float64).ravel()
    z = np.asarray(z, dtype=np.float64).ravel()
    edges = np.asarray(edges, dtype=np.float64)
    if x.shape != z.shape:
        raise SonarsimInputError(f"x and z must have one shape, got {x.shape} and {z.shape}")
    if edges.ndim != 1 or edges.shape[0] < 2 or np.any(np.diff(edges) <= 0):
        raise SonarsimInputError("edges must be a strictly increasing 1-D array of >= 2 values")
    keep = np.isfinite(x) & np.isfinite(z)
    x, z = x[keep], z[keep]
    cell = np.searchsorted(edges, x, side="right") - 1
    inside = (cell >= 0) & (cell < edges.shape[0] - 1)
    x, z, cell = x[inside], z[inside], cell[inside]
    n_cells = edges.shape[0] - 1
    out_x = np.full(n_cells, np.nan)
    out_z = np.full(n_cells, np.nan)
    spread = np.full(n_cells, np.nan)
    count = np.bincount(cell, minlength=n_cells)
    order = np.argsort(cell, kind="stable")
    bounds = np.concatenate(([0], np.cumsum(count)))
    for k in np.flatnonzero(count):
        members = order[bounds[k] : bounds[k + 1]]
        cx, cz = x[members], z[members]
        out_x[k] = np.median(cx)
        out_z[k] = np.median(cz)
        residual = cz - out_z[k] - _robust_slope(cx, cz, out_x[k]) * (cx - out_x[k])
        spread[k] = np.median(np.abs(residual - np.median(residual)))
    return Profile(edges=edges, x=out_x, z=out_z, count=count, spread=spread)


def _robust_slope(x, z, x_median):
    """Slope between the medians of the soundings left and right of the cell's median x."""
    left, right = x < x_median, x > x_median
    if not (np.any(left) and np.any(right)):
        return 0.0
    run = np.median(x[right]) - np.median(x[left])
    return float((np.median(z[right]) - np.median(z[left])) / run) if run > 0 else 0.0
