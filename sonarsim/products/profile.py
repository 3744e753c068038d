"""The seabed profile from soundings: gridding (x*, z*) into cells along x, and the profile
line through them that keeps a kink sharp."""

from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike

from sonarsim.errors import SonarsimInputError

TRUSTED_COUNT_FRACTION = 0.25
"""A cell is trusted when it holds at least this fraction of the median filled cell's
soundings (and at least MIN_TRUSTED_COUNT) ..."""
MIN_TRUSTED_COUNT = 3
TRUSTED_SPREAD_FACTOR = 5.0
"""... and its spread is at most this many times the median filled cell's spread ..."""
TRUSTED_SPREAD_FLOOR = 0.01
"""... or at most this, m (noise-free soundings have no spread to scale by)."""
KINK_LINE_CELLS = 4
"""Trusted cells on each side of a gap whose medians give that side's line."""
KINK_REACH_CELLS = 8
"""Those cells lie within this many cells of the gap."""
KINK_FIT_TOLERANCE = 0.05
"""m: at a kink, a cell's median further than this (or 3 times the spread of the cells that
gave the sides' lines) from the two lines is replaced by the kink's vertex."""
DEPTH_MARGIN = 0.02
"""m: the least depth uncertainty of a sounded point (``depth_uncertainty``'s default floor):
the scale of a cell median's error at the paper's noise, a few soundings per cell."""
KINK_MIN_SLOPE_CHANGE = 1.0
"""The two sides' slopes (dz/dx) differ by at least this at a kink (the V's: 5); tangents of a
smooth seabed across a short gap differ by less."""


@dataclass(frozen=True)
class Profile:
    """A gridded seabed profile.

    The profile line (``nodes``) runs through the filled cells' medians, except across a kink:
    see ``nodes``.

    Attributes
    ----------
    edges : ndarray, shape (K + 1,)
        Cell edges along x, m.
    x : ndarray, shape (K,)
        Median x* of the soundings in each cell, m (NaN where a cell has none).
    z : ndarray, shape (K,)
        Median z* of the soundings in each cell, m (NaN where a cell has none). Medians of
        both x and z keep (x, z) on a straight seabed inside the cell, so a steep slope does
        not bias z by the slope times the cell offset.
    count : ndarray of int, shape (K,)
        Soundings per cell.
    spread : ndarray, shape (K,)
        Median absolute deviation of z* about the cell's line through the medians, m (its
        slope from the medians of the two halves of the cell, so that outliers do not tilt
        it; NaN where empty).
    """

    edges: np.ndarray
    x: np.ndarray
    z: np.ndarray
    count: np.ndarray
    spread: np.ndarray

    @cached_property
    def trusted(self) -> np.ndarray:
        """bool, shape (K,): filled cells with enough soundings and a small enough spread.

        Enough: TRUSTED_COUNT_FRACTION of the median filled cell's count, at least
        MIN_TRUSTED_COUNT; small enough: at most TRUSTED_SPREAD_FACTOR times the median filled
        cell's spread (or TRUSTED_SPREAD_FLOOR, m).
        """
        filled = self.count > 0
        if not np.any(filled):
            return filled
        least = max(MIN_TRUSTED_COUNT, TRUSTED_COUNT_FRACTION * np.median(self.count[filled]))
        widest = max(TRUSTED_SPREAD_FLOOR, TRUSTED_SPREAD_FACTOR * np.median(self.spread[filled]))
        return filled & (self.count >= least) & (self.spread <= widest)

    @property
    def nodes(self) -> tuple[np.ndarray, np.ndarray]:
        """(x, z) of the profile line's vertices, m, increasing x.

        The filled cells' medians, except across a kink. Where untrusted or empty cells lie
        between two trusted ones, each side's line through the medians of up to
        KINK_LINE_CELLS trusted cells beyond the one next to the gap (within KINK_REACH_CELLS
        cells; slope = median of the pairwise slopes) is extended towards the other; if their
        slopes differ by at least KINK_MIN_SLOPE_CHANGE, each side's medians lie on its line
        (within the tolerance below: a side that holds another corner is no straight wall), and
        they meet between the cells that made them, their meeting point is a vertex, and the
        medians in between that are further than KINK_FIT_TOLERANCE (or 3 of the sides'
        spreads) from the two lines are dropped. This is the V's apex: beams whose footprint
        (1.3 m wide at 30 m) holds both sides of the kink give few soundings and biased ones
        (0.3-0.7 m above a valley's floor), while the sides either side are sounded to a
        centimetre.
        """
        xs, zs, _ = self._line
        return xs, zs

    @property
    def kinks(self) -> tuple[np.ndarray, np.ndarray]:
        """(x, z) of the vertices ``nodes`` put at kinks, m (empty where there are none)."""
        xs, zs, at_kink = self._line
        return xs[at_kink], zs[at_kink]

    @cached_property
    def _line(self):
        """The vertices of ``nodes`` and whether each is a kink's."""
        keep = self.count > 0
        trusted = np.flatnonzero(self.trusted)
        vertices = []
        for i in range(trusted.shape[0] - 1):
            a, b = trusted[i], trusted[i + 1]
            if b - a < 2:  # no gap
                continue
            # each side's line from the trusted cells beyond the one next to the gap (that one
            # may hold only one side's biased soundings: few at a V's apex, yet trusted)
            left = trusted[max(0, i - KINK_LINE_CELLS) : i]
            right = trusted[i + 2 : i + 2 + KINK_LINE_CELLS]
            left = left[a - left <= KINK_REACH_CELLS]
            right = right[right - b <= KINK_REACH_CELLS]
            if left.shape[0] < 2 or right.shape[0] < 2:
                continue
            slope_l, at_l = _median_line(self.x[left], self.z[left])
            slope_r, at_r = _median_line(self.x[right], self.z[right])
            if abs(slope_l - slope_r) < KINK_MIN_SLOPE_CHANGE:
                continue
            sides_spread = np.median(self.spread[np.concatenate((left, right))])
            tolerance = max(KINK_FIT_TOLERANCE, 3.0 * sides_spread)
            bent = [
                np.max(np.abs(self.z[side] - (slope * self.x[side] + at))) > tolerance
                for side, slope, at in ((left, slope_l, at_l), (right, slope_r, at_r))
            ]
            if any(bent):  # a side is not one straight wall (another corner lies in it)
                continue
            x_meet = (at_r - at_l) / (slope_l - slope_r)  # z = slope x + at on both lines
            outer_l, outer_r = left[-1], right[0]
            if not (self.x[outer_l] < x_meet < self.x[outer_r]):
                continue
            if any(abs(x_meet - v[0]) < self._cell_width for v in vertices):
                continue  # the same kink, seen from the next gap
            z_meet = slope_l * x_meet + at_l
            between = np.arange(outer_l + 1, outer_r)
            line = np.where(
                self.x[between] < x_meet,
                slope_l * self.x[between] + at_l,
                slope_r * self.x[between] + at_r,
            )
            off_line = ~(np.abs(self.z[between] - line) <= tolerance)  # NaN (empty) is off
            keep[between[off_line]] = False
            vertices.append((x_meet, z_meet))
        xs = np.concatenate((self.x[keep], [v[0] for v in vertices]))
        zs = np.concatenate((self.z[keep], [v[1] for v in vertices]))
        at_kink = np.arange(xs.shape[0]) >= np.count_nonzero(keep)
        order = np.argsort(xs, kind="stable")
        return xs[order], zs[order], at_kink[order]

    @property
    def _cell_width(self):
        return float(np.min(np.diff(self.edges)))

    def rmse(self, true_elevation: Callable[[np.ndarray], np.ndarray]) -> float:
        """Vertical RMSE of the profile line against the true seabed z_b(x), m.

        Scored at the centre of every cell from the first to the last vertex (cells with no
        sounding included: a gap bridged by the line is scored like any other cell).

        Parameters
        ----------
        true_elevation : callable
            The true seabed z_b(x): x (m) -> z (m).

        Returns
        -------
        float
            The RMSE, m (NaN when the profile has no vertex).
        """
        xs, _ = self.nodes
        if xs.shape[0] == 0:
            return float("nan")
        centres = 0.5 * (self.edges[1:] + self.edges[:-1])
        scored = centres[(centres >= xs[0]) & (centres <= xs[-1])]
        if scored.shape[0] == 0:  # one cell's worth of soundings: score at its median
            scored = xs
        error = self.elevation_at(scored, np.nan) - true_elevation(scored)
        return float(np.sqrt(np.mean(error**2)))

    def cell_medians_rmse(self, true_elevation: Callable[[np.ndarray], np.ndarray]) -> float:
        """Vertical RMSE of the filled cells' medians against z_b at their median x, m.

        The plain gridding, without the profile line's kinks.

        Parameters
        ----------
        true_elevation : callable
            The true seabed z_b(x): x (m) -> z (m).

        Returns
        -------
        float
            The RMSE, m.
        """
        filled = self.count > 0
        error = self.z[filled] - true_elevation(self.x[filled])
        return float(np.sqrt(np.mean(error**2)))

    def elevation_at(self, x: ArrayLike, fallback: float) -> np.ndarray:
        """z at ``x``: linear interpolation between the profile line's vertices (``nodes``).

        Beyond the first or last vertex, as long as ``x`` still lies in a filled cell, the
        line through the two end vertices (the end vertex itself when there is one, or when
        the two are less than half a cell apart); ``fallback`` in empty cells outside the
        filled span and outside the cells.

        (Not the fallback between an end cell's median and its outer edge: the fallback there
        put the prior's depth under the last 5-15 cm of a sounded line end, and coverage
        credited on it was short on the true seabed.)

        Parameters
        ----------
        x : array_like
            Where to evaluate, m.
        fallback : float
            z where the profile says nothing, m.

        Returns
        -------
        ndarray
            z at ``x``, m, the shape of ``x``.
        """
        x = np.asarray(x, dtype=np.float64)
        filled = self.count > 0
        if not np.any(filled):
            return np.full_like(x, fallback)
        xs, zs = self.nodes
        z = np.interp(x, xs, zs)
        cell_width = self._cell_width
        if xs.shape[0] >= 2 and xs[1] - xs[0] >= 0.5 * cell_width:
            # before the first median: along the line through the first two (not when they are
            # so close that their slope is noise)
            z = np.where(x < xs[0], zs[0] + (zs[1] - zs[0]) / (xs[1] - xs[0]) * (x - xs[0]), z)
        if xs.shape[0] >= 2 and xs[-1] - xs[-2] >= 0.5 * cell_width:
            z = np.where(
                x > xs[-1], zs[-1] + (zs[-1] - zs[-2]) / (xs[-1] - xs[-2]) * (x - xs[-1]), z
            )
        cell = _cell_index(self.edges, x)
        cell_filled = np.zeros(x.shape, dtype=bool)
        inside = (cell >= 0) & (cell < self.count.shape[0])
        cell_filled[inside] = filled[cell[inside]]
        beyond = (x < xs[0]) | (x > xs[-1])
        return np.where(beyond & ~cell_filled, fallback, z)


def depth_uncertainty(profile: Profile, x: ArrayLike, *, floor: float = DEPTH_MARGIN) -> np.ndarray:
    """A plausible bound on ``abs(estimated - true)`` seabed elevation at ``x``, m.

    Per filled cell: the largest of ``floor``, the cell's spread and the distance of its median
    from the profile line (non-zero where a kink's vertex replaced biased medians). An empty
    cell takes the larger of its nearest filled neighbours' bounds plus half a cell (the line
    is interpolated across it); a point outside the cells, the bound of the nearest end cell.
    With no sounding at all, ``floor``.

    Parameters
    ----------
    profile : Profile
        The gridded profile the estimate comes from.
    x : array_like
        Where to bound the estimate, m.
    floor : float
        The least bound, m (default DEPTH_MARGIN, 0.02 m).

    Returns
    -------
    ndarray
        The bound at ``x``, m, the shape of ``x``.
    """
    x = np.asarray(x, dtype=np.float64)
    filled = profile.count > 0
    if not np.any(filled):
        return np.full(x.shape, float(floor))
    xs, zs = profile.nodes
    bound = np.full(profile.count.shape, np.nan)
    off_line = np.abs(profile.z[filled] - np.interp(profile.x[filled], xs, zs))
    bound[filled] = np.maximum(np.maximum(floor, profile.spread[filled]), off_line)
    index = np.arange(bound.shape[0])
    known = np.flatnonzero(filled)
    left = known[np.clip(np.searchsorted(known, index, side="right") - 1, 0, known.size - 1)]
    right = known[np.clip(np.searchsorted(known, index, side="left"), 0, known.size - 1)]
    neighbours = np.maximum(bound[left], bound[right]) + 0.5 * profile._cell_width
    bound = np.where(filled, bound, neighbours)
    cell = np.clip(_cell_index(profile.edges, x), 0, bound.shape[0] - 1)
    return bound[cell]


def grid_profile(x: ArrayLike, z: ArrayLike, *, edges: ArrayLike) -> Profile:
    """Median-per-cell profile of soundings (x, z) on cells with the given edges.

    Parameters
    ----------
    x : array_like, shape (S,)
        x* of the soundings, m (non-finite soundings are skipped).
    z : array_like, shape (S,)
        z* of the soundings, m (non-finite soundings are skipped).
    edges : array_like, shape (K + 1,)
        Cell edges, m, strictly increasing.

    Returns
    -------
    Profile
        The gridded profile.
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
    cell = _cell_index(edges, x)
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


def _median_line(x, z):
    """(slope, intercept) of a line through points (x, z): the median of the pairwise slopes
    (Theil-Sen, so that one biased point does not tilt it) and the median intercept."""
    i, j = np.triu_indices(x.shape[0], k=1)
    run = x[j] - x[i]
    usable = run > 0
    slope = float(np.median((z[j] - z[i])[usable] / run[usable])) if np.any(usable) else 0.0
    return slope, float(np.median(z - slope * x))


def _cell_index(edges, x):
    """Index of the cell holding each ``x`` (the last edge closes the last cell: the domain's
    last point lies on it); -1 before the first edge, K after the last."""
    cell = np.searchsorted(edges, x, side="right") - 1
    cell[x == edges[-1]] = edges.shape[0] - 2
    return cell
