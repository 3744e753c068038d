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
KINK_MAX_BIAS = 1.2
"""m: at a kink no median between the two sides' lines that the vertex drops is further than
this from them: footprints that hold both sides bias the medians by a bounded amount (the
V's apex, 30 m below, tuning seeds 0-2 of benchmarks.profile_line: at most 0.47-0.88 m),
while two kinks closer than the footprint (a W: apexes 1 m apart, a 1.25 m ridge between) put
medians 1.5-1.9 m above the lines of the outer walls."""
STEP_MAX_GAP_CELLS = 2
"""Cells at most between the two levels of a step (the cell that holds it, and one more)."""
STEP_MAX_SLOPE_CHANGE = 0.25
"""A step's two sides are parallel: their slopes differ by less than this."""
STEP_HALF_WIDTH = 0.005
"""m: a step's two vertices stand this far either side of its x (a vertical line has two z)."""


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
    split_x : ndarray, shape (K,), or None
        Where along x each cell's soundings change level most, m: the split of the soundings,
        in order of x, into two runs whose absolute deviations from their own medians sum
        least (midway between the two soundings either side; NaN with fewer than 4). Where a
        cell holds a step, that is where it stands. None: not known (a run file from before
        it was kept).
    """

    edges: np.ndarray
    x: np.ndarray
    z: np.ndarray
    count: np.ndarray
    spread: np.ndarray
    split_x: np.ndarray | None = None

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

        The filled cells' medians, except across a kink or a step. Where untrusted or empty
        cells lie between two trusted ones, each side's line through the medians of up to
        KINK_LINE_CELLS trusted cells beyond the one next to the gap (within KINK_REACH_CELLS
        cells; slope = median of the pairwise slopes; one stray cell is left out, two mean the
        side is no straight wall) is extended towards the other. Two hypotheses are tried
        against the medians between them, which are kept where neither holds:

        - a kink, where the slopes differ by at least KINK_MIN_SLOPE_CHANGE and the lines meet
          between the cells that made them: their meeting point is a vertex, and the medians
          in between further than KINK_FIT_TOLERANCE (or 3 of the sides' spreads) from the
          two lines are dropped, if they are explained by it (none beyond KINK_MAX_BIAS).
          This is the V's apex: beams whose footprint (1.3 m wide at 30 m) holds both sides
          of the kink give few soundings and biased ones (0.3-0.9 m off the walls), while the
          walls are sounded to a centimetre. Two kinks closer than the footprint (a W, apexes
          1 m apart) bias every median between the outer walls, whose lines meet far below
          the ridge: the medians are kept.
        - a step, where the lines are parallel (slopes within STEP_MAX_SLOPE_CHANGE) and more
          than twice the tolerance apart, the last cell on one line at most
          STEP_MAX_GAP_CELLS + 1 cells from the first on the other, and the medians between
          lie between the lines, at most one of them off both (the cell that holds the step
          mixes the levels; two or more between them are a slope, a trench's wall), and the
          levels more than twice the tolerance apart normal to them: two vertices
          STEP_HALF_WIDTH either side of where the cell that holds it changes level
          (``split_x``), one on each line.

        Last, a median that the chord between its neighbours outvotes is left out
        (``_lone_outliers``): of one or two soundings, or untrusted between two trusted cells,
        and further from that chord than the chord can be from the seabed.
        """
        xs, zs, _ = self._line
        return xs, zs

    @property
    def kinks(self) -> tuple[np.ndarray, np.ndarray]:
        """(x, z) of the vertices ``nodes`` put at kinks and steps, m (empty where none)."""
        xs, zs, at_kink = self._line
        return xs[at_kink], zs[at_kink]

    @cached_property
    def _line(self):
        """The vertices of ``nodes`` and whether each is one a hypothesis placed."""
        keep = self.count > 0
        trusted = np.flatnonzero(self.trusted)
        vertices = []
        for i in range(trusted.shape[0] - 1):
            a, b = trusted[i], trusted[i + 1]
            if b - a < 2:  # no gap
                continue
            sides = self._gap_sides(trusted, i)
            if sides is None:
                continue
            (left, slope_l, at_l), (right, slope_r, at_r), tolerance = sides
            outer_l, outer_r = left[-1], right[0]
            between = np.arange(outer_l + 1, outer_r)
            if abs(slope_l - slope_r) >= KINK_MIN_SLOPE_CHANGE:
                placed = self._vertex(between, sides, vertices, tolerance)
            else:
                placed = self._step(between, sides, vertices, tolerance)
            if placed is None:
                continue
            new_vertices, line = placed
            off_line = ~(np.abs(self.z[between] - line) <= tolerance)  # NaN (empty) is off
            keep[between[off_line]] = False
            vertices.extend(new_vertices)
        keep &= ~self._lone_outliers(keep, vertices)
        xs = np.concatenate((self.x[keep], [v[0] for v in vertices]))
        zs = np.concatenate((self.z[keep], [v[1] for v in vertices]))
        at_kink = np.arange(xs.shape[0]) >= np.count_nonzero(keep)
        order = np.argsort(xs, kind="stable")
        return xs[order], zs[order], at_kink[order]

    def _lone_outliers(self, keep, vertices):
        """bool, shape (K,): kept medians outvoted by the chord between their neighbours
        (``_outvoted``), no vertex between:

        - of fewer than MIN_TRUSTED_COUNT soundings, against the nearest kept medians of
          MIN_TRUSTED_COUNT soundings or more either side (within KINK_REACH_CELLS cells),
          tolerance KINK_FIT_TOLERANCE: one or two soundings have no spread to judge them by,
          and a lone one off its neighbours by 0.1-0.4 m (at a trench's corner) is the line's
          largest error there;
        - untrusted ones of MIN_TRUSTED_COUNT soundings or more (too few or too widely spread
          to be trusted) whose two neighbouring cells are both kept and trusted, tolerance
          KINK_FIT_TOLERANCE or 3 times the neighbours' wider spread: a trench's wall cell 1 m
          from two corners, four soundings 0.24 m apart, its median 0.35 m below the wall
          where the chord is 1 cm off. Runs of two or more untrusted cells are left to the
          kink and step hypotheses (a V's apex, a W).
        """
        counted = np.flatnonzero(keep & (self.count >= MIN_TRUSTED_COUNT))
        lone = np.zeros(keep.shape, dtype=bool)
        for k in np.flatnonzero(keep & (self.count < MIN_TRUSTED_COUNT)):
            place = np.searchsorted(counted, k)
            if place < 2 or place > counted.size - 2:
                continue
            a, b = counted[place - 1], counted[place]
            if b - a > KINK_REACH_CELLS:
                continue
            lone[k] = self._outvoted(
                k, counted[place - 2 : place + 2], vertices, KINK_FIT_TOLERANCE
            )
        trusted = np.flatnonzero(self.trusted & keep)
        for k in np.flatnonzero(keep & ~self.trusted & (self.count >= MIN_TRUSTED_COUNT)):
            place = np.searchsorted(trusted, k)
            if place < 2 or place > trusted.size - 2:
                continue
            around = trusted[place - 2 : place + 2]
            if around[1] != k - 1 or around[2] != k + 1:
                continue
            tolerance = max(KINK_FIT_TOLERANCE, 3.0 * max(self.spread[k - 1], self.spread[k + 1]))
            lone[k] = self._outvoted(k, around, vertices, tolerance)
        return lone

    def _outvoted(self, k, around, vertices, tolerance):
        """Whether the median of cell ``k`` is further from the chord between the medians of
        ``around[1]`` and ``around[2]`` (the cells either side of it; ``around[0]`` and
        ``around[3]`` the next ones out) than that chord can be from the seabed: the
        ``tolerance``, or where the seabed bends, |ds| d / 2 (ds: the change of slope from
        the two cells left of ``k`` to the two right of it, d: the chord's length; a corner on
        the chord puts it at most |ds| d / 4 off, and the slopes of sparse cells are loose).
        A median on a bump's flank or next to a trench's corner, 5-60 cm off the chord across
        the bend, is kept. (The corner's own distance, f (1 - f) |ds| d at its fraction f of
        the chord, drops more on the benchmark's trench but loses a bump's flank to noisy
        slopes: 13 of 40 draws of the bump test against 1.) Never across a vertex (the
        hypotheses' lines rule there)."""
        x, z = self.x[around], self.z[around]
        if any(x[0] < v[0] < x[3] for v in vertices):
            return False
        slope_in = (z[1] - z[0]) / (x[1] - x[0])
        slope_out = (z[3] - z[2]) / (x[3] - x[2])
        bend = 0.5 * abs(slope_out - slope_in) * (x[2] - x[1])
        chord = np.interp(self.x[k], x[1:3], z[1:3])
        return bool(abs(self.z[k] - chord) > max(tolerance, bend))

    def _gap_sides(self, trusted, i):
        """((cells, slope, intercept) of the left and the right side, tolerance) of the gap
        after ``trusted[i]``, or None where a side has too few cells or is not one straight
        line (more than one of its cells off it by more than the tolerance)."""
        a, b = trusted[i], trusted[i + 1]
        # each side's line from the trusted cells beyond the one next to the gap (that one may
        # hold only one side's biased soundings: few at a V's apex, yet trusted)
        left = trusted[max(0, i - KINK_LINE_CELLS) : i]
        right = trusted[i + 2 : i + 2 + KINK_LINE_CELLS]
        left = left[a - left <= KINK_REACH_CELLS]
        right = right[right - b <= KINK_REACH_CELLS]
        if left.shape[0] < 2 or right.shape[0] < 2:
            return None
        tolerance = max(
            KINK_FIT_TOLERANCE, 3.0 * np.median(self.spread[np.concatenate((left, right))])
        )
        sides = []
        for cells in (left, right):
            slope, at = _median_line(self.x[cells], self.z[cells])
            off = np.abs(self.z[cells] - (slope * self.x[cells] + at)) > tolerance
            if np.count_nonzero(off) > 1 or np.count_nonzero(~off) < 2:
                return None  # not one straight wall (another corner lies in it)
            if np.any(off):  # one stray cell: the line through the others
                cells = cells[~off]
                slope, at = _median_line(self.x[cells], self.z[cells])
            sides.append((cells, slope, at))
        return sides[0], sides[1], tolerance

    def _vertex(self, between, sides, vertices, tolerance):
        """([vertex], line over ``between``) where the two sides meet at a kink that explains
        the medians between them it would drop, else None.

        The lines meet between the cells that made them; and the medians off both lines are
        explained by footprints that hold both sides: none is further than KINK_MAX_BIAS
        from them (a W's ridge, whose medians lie up to 1.9 m above the lines of its outer
        walls, is no kink of theirs)."""
        (left, slope_l, at_l), (right, slope_r, at_r), _ = sides
        x_meet = (at_r - at_l) / (slope_l - slope_r)  # z = slope x + at on both lines
        if not (self.x[left[-1]] < x_meet < self.x[right[0]]):
            return None
        if any(abs(x_meet - v[0]) < self._cell_width for v in vertices):
            return None  # the same kink, seen from the next gap
        line = np.where(
            self.x[between] < x_meet,
            slope_l * self.x[between] + at_l,
            slope_r * self.x[between] + at_r,
        )
        residual = self.z[between] - line
        dropped = residual[np.abs(residual) > tolerance]  # NaN (empty) is neither
        if dropped.size and np.max(np.abs(dropped)) > KINK_MAX_BIAS:
            return None
        return [(x_meet, slope_l * x_meet + at_l)], line

    def _step(self, between, sides, vertices, tolerance):
        """(the step's two vertices, line over ``between``) where the two sides are parallel
        lines (slopes within STEP_MAX_SLOPE_CHANGE) more than twice the tolerance apart, else
        None. The step stands where the widest cell from the last cell on the left line to the
        first on the right one, those included, changes level (``split_x``; where unknown,
        midway between those two medians). Those two (cells of MIN_TRUSTED_COUNT soundings at
        least: a lone sounding at a trench's corner lies on the other level too) are at most
        STEP_MAX_GAP_CELLS cells apart, and every median between the sides lies between the
        lines (a cell that holds the step may have its median on either level; a bump is no
        step). The widest cell's median, a mixture of the levels, is dropped."""
        (left, slope_l, at_l), (right, slope_r, at_r), _ = sides
        if abs(slope_l - slope_r) >= STEP_MAX_SLOPE_CHANGE:
            return None
        span = np.arange(left[-1], right[0] + 1)
        counted = self.count[span] >= MIN_TRUSTED_COUNT
        on_left = counted & (np.abs(self.z[span] - (slope_l * self.x[span] + at_l)) <= tolerance)
        on_right = counted & (np.abs(self.z[span] - (slope_r * self.x[span] + at_r)) <= tolerance)
        last_left = span[np.flatnonzero(on_left)[-1]]
        first_right = span[np.flatnonzero(on_right)[0]]
        if not (0 < first_right - last_left <= STEP_MAX_GAP_CELLS + 1):
            return None
        x_step = 0.5 * (self.x[last_left] + self.x[first_right])
        around = np.arange(last_left, first_right + 1)
        around = around[self.count[around] > 0]
        widest = around[np.argmax(self.spread[around])]  # holds both levels, even if on a line
        if self.split_x is not None and np.isfinite(self.split_x[widest]):
            x_step = float(self.split_x[widest])
        low, high = slope_l * x_step + at_l, slope_r * x_step + at_r
        # the levels' distance normal to them: two parallel lines on a wall of slope 2.5,
        # 0.13 m apart in z, are 5 cm apart across it (a misregistration, no step)
        if abs(high - low) / np.hypot(1.0, 0.5 * (slope_l + slope_r)) <= 2.0 * tolerance:
            return None
        if any(abs(x_step - v[0]) < self._cell_width for v in vertices):
            return None  # the same step, seen from the next gap
        # every median between the sides lies between the two lines (a bump between parallel
        # sides that one flank's median happens to meet is no step, and is kept)
        filled = between[self.count[between] > 0]
        on_l, on_r = slope_l * self.x[filled] + at_l, slope_r * self.x[filled] + at_r
        z = self.z[filled]
        if np.any(
            (z < np.minimum(on_l, on_r) - tolerance) | (z > np.maximum(on_l, on_r) + tolerance)
        ):
            return None
        # a step explains one median off both levels (the cell that holds it mixes them); two
        # or more in between are a slope: a trench's wall 1 m wide, sounded at 4.5 and 4.7 m
        # between flats at 4 and 5 m, is no step
        between_levels = (np.abs(z - on_l) > tolerance) & (np.abs(z - on_r) > tolerance)
        if np.count_nonzero(between_levels) > 1:
            return None
        line = np.where(
            self.x[between] < x_step,
            slope_l * self.x[between] + at_l,
            slope_r * self.x[between] + at_r,
        )
        line[between == widest] = np.nan  # its median mixes the levels: dropped
        half = STEP_HALF_WIDTH
        return [(x_step - half, slope_l * (x_step - half) + at_l),
                (x_step + half, slope_r * (x_step + half) + at_r)], line  # fmt: skip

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
    is interpolated across it) and the jump between their medians (a step may lie anywhere in
    the gap, so the truth there may be at either side's level); a point outside the cells, the
    bound of the nearest end cell.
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
    # across an unsounded gap the truth may hold either side's level up to the other side
    # (a step inside the gap): the line interpolated there is off by up to the jump
    jump = np.abs(profile.z[right] - profile.z[left])
    bound = np.where(filled, bound, np.maximum(neighbours, jump))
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
    split_x = np.full(n_cells, np.nan)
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
        split_x[k] = _level_split(cx, cz)
    return Profile(edges=edges, x=out_x, z=out_z, count=count, spread=spread, split_x=split_x)


def _level_split(x, z):
    """x where soundings (x, z) change level: the soundings are split into two levels by z
    (the threshold with the least within-level sum of squares), and the split along x is the
    one that the fewest soundings contradict (a low one on the high side or the reverse;
    midway between the soundings either side, the middle of a tie). NaN with fewer than 4."""
    n = x.shape[0]
    if n < 4:
        return np.nan
    by_z = np.sort(z)
    total, squares = np.cumsum(by_z), np.cumsum(by_z**2)
    k = np.arange(1, n)  # the k lowest against the n - k highest
    low_ss = squares[k - 1] - total[k - 1] ** 2 / k
    high_ss = (squares[-1] - squares[k - 1]) - (total[-1] - total[k - 1]) ** 2 / (n - k)
    k_best = k[np.argmin(low_ss + high_ss)]
    threshold = 0.5 * (by_z[k_best - 1] + by_z[k_best])
    order = np.argsort(x, kind="stable")
    x, high = x[order], z[order] > threshold
    # contradictions of a split before sounding j (j = 0..n): high ones before, low ones after
    high_before = np.concatenate(([0], np.cumsum(high)))
    low_after = (n - high.sum()) - np.concatenate(([0], np.cumsum(~high)))
    rising = high_before + low_after
    falling = (np.arange(n + 1) - high_before) + (high.sum() - high_before)
    contradictions = np.minimum(rising, falling)[1:n]  # a split between two soundings
    best = np.flatnonzero(contradictions == contradictions.min())
    j = 1 + best[best.size // 2]
    return float(0.5 * (x[j - 1] + x[j]))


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
    return np.where(x == edges[-1], edges.shape[0] - 2, cell)  # a scalar x too
