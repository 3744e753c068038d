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
        """z at ``x``: linear interpolation between the filled cells' medians; beyond the first
        or last median, as long as ``x`` still lies in a filled cell, the line through the two
        end medians (the end median itself when there is one filled cell, or when the two are
        less than half a cell apart); ``fallback`` in empty cells outside the filled span and
        outside the cells.

        (Not the fallback between an end cell's median and its outer edge: the fallback there
        put the prior's depth under the last 5-15 cm of a sounded line end, and coverage
        credited on it was short on the true seabed.)"""
        x = np.asarray(x, dtype=np.float64)
        filled = self.count > 0
        if not np.any(filled):
            return np.full_like(x, fallback)
        xs, zs = self.x[filled], self.z[filled]
        z = np.interp(x, xs, zs)
        cell_width = float(np.min(np.diff(self.edges)))
        if xs.shape[0] >= 2 and xs[1] - xs[0] >= 0.5 * cell_width:
            # before the first median: along the line through the first two (not when they are
            # so close that their slope is noise)
            z = np.where(x < xs[0], zs[0] + (zs[1] - zs[0]) / (xs[1] - xs[0]) * (x - xs[0]), z)
        if xs.shape[0] >= 2 and xs[-1] - xs[-2] >= 0.5 * cell_width:
            z = np.where(
                x > xs[-1], zs[-1] + (zs[-1] - zs[-2]) / (xs[-1] - xs[-2]) * (x - xs[-1]), z
            )
        cell = np.searchsorted(self.edges, x, side="right") - 1
        cell_filled = np.zeros(x.shape, dtype=bool)
        inside = (cell >= 0) & (cell < self.count.shape[0])
        cell_filled[inside] = filled[cell[inside]]
        beyond = (x < xs[0]) | (x > xs[-1])
        return np.where(beyond & ~cell_filled, fallback, z)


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
