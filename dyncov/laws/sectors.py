"""Contiguous sectors of least makespan, and the direction each is swept in: the line's open
work cut among vehicles in the order of their positions (used by the coverage-front law,
dyncov.laws.front, and the lawnmower, dyncov.laws.lawnmower).

A vehicle at q that owns the sector [x_a, x_b] and sweeps it in direction d = +1 (from its
first open point lo to its last hi) or d = -1 (from hi to lo) finishes at

    t = |q - start_d| / speed + integral of the time density tau_d over [lo, hi] + seam costs,

where the density may differ with the direction (a sweep's cost at the line's ends does).

start_{+1} = lo, start_{-1} = hi. Two neighbours that sweep in opposite directions meet at
their common seam, both at its start (d = -1 then +1: they start back to back) or both at its
end (+1 then -1): held ``separation`` apart, they leave the positions within separation / 2 of
the seam unvisited, so each is charged the time of sweeping separation / 2 at its own open
end of the seam, separation / 2 * density(lo or hi) (the larger of the two directions').
Neighbours sweeping the same way pass the seam one after the other and are charged nothing.

The cut and the directions that minimise max t over the vehicles are found by bisection on a
trial time T: for T, a dynamic programme over the vehicles from the left, with state (the
vehicle's direction, its right neighbour's direction), gives each vehicle the longest sector it
can finish by T after its left neighbours' best reach; T is feasible when the last vehicle can
finish the rest. The programme holds four states per vehicle, so the 2^N direction
assignments are searched in O(N) greedy cuts. The longest reach is not always the best one
when the seam cost varies along the line; on random small problems the result matched an
exhaustive search over cuts and directions (tests/test_sectors.py).

The least makespan leaves the other vehicles slack, and a greedy cut hands it to the vehicles
on the left (a vehicle far away may be given ground a neighbour could finish at once). So the
cut is refined lexicographically: the vehicles whose finishing time cannot drop below the
makespan are fixed at it, the least common limit of the others is found by bisection in turn,
and so on until every vehicle is fixed (at most N rounds).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

BISECTION_STEPS = 40
TOLERANCE = 1e-3
"""s: the bisections stop when their bracket is this narrow."""
DIRECTIONS = (1, -1)


def sector_costs(
    start: int,
    position: float,
    x: np.ndarray,
    cum_time: np.ndarray,
    next_open: np.ndarray,
    prev_open: np.ndarray,
    speed: float,
    direction: int,
) -> np.ndarray:
    """Finishing time of a vehicle at ``position`` sweeping in ``direction`` (+1 or -1) for
    every sector [x[start], x[b]], b = start .. M-1 (non-decreasing in b: the time density is
    at least 1 / speed), s, seam costs not included.

    Parameters
    ----------
    start : int
        The sector's first domain index.
    position : float
        The vehicle's position, m.
    x : ndarray, shape (M,)
        The domain points, m, increasing.
    cum_time : ndarray, shape (M,)
        The time density of ``direction`` integrated from x[0] to each point, s.
    next_open : ndarray, shape (M,), int
        The first open index at or after each index (-1: none).
    prev_open : ndarray, shape (M,), int
        The last open index at or before each index (-1: none).
    speed : float
        The transit speed, m/s.
    direction : int
        +1 (sweep from the first open point lo to the last hi) or -1 (from hi to lo).

    Returns
    -------
    ndarray, shape (M - start,)
        The finishing time of each sector [x[start], x[b]], s (0 for one with no open
        point).
    """
    b = np.arange(start, x.shape[0])
    lo = next_open[start]
    if lo < 0:
        return np.zeros(b.shape[0])
    hi = prev_open[b]
    has = hi >= lo
    x_lo, x_hi = x[lo], x[np.maximum(hi, lo)]
    transit = np.abs(position - x_lo) if direction > 0 else np.abs(position - x_hi)
    work = cum_time[np.maximum(hi, lo)] - cum_time[lo]
    return np.where(has, transit / speed + work, 0.0)


def partition(
    positions: np.ndarray,
    x: np.ndarray,
    time_density: ArrayLike,
    is_open: np.ndarray,
    speed: float,
    *,
    separation: float = 0.0,
    refine: bool = True,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """Sector ends and sweep directions minimising the latest finishing time; see the module
    docstring.

    Parameters
    ----------
    positions : ndarray, shape (N,)
        The vehicles' positions, m.
    x : ndarray, shape (M,)
        The domain points, m, increasing.
    time_density : array_like, shape (M,) or (2, M)
        s per m of sweep, >= 1 / speed: one for both directions, or rows for sweeps in
        direction +1 and -1.
    is_open : ndarray of bool, shape (M,)
        The points that still need work.
    speed : float
        The transit speed, m/s.
    separation : float
        The gap neighbours are held to, m (0: no seam cost).
    refine : bool
        After the least makespan, lower the other vehicles' finishing times in turn
        (lexicographic min-max), so that no vehicle takes work a nearer one could finish
        sooner.

    Returns
    -------
    order : ndarray, shape (N,)
        Vehicle indices from left to right.
    ends : ndarray, shape (N,), int
        Sector k is points ends[k-1]+1 .. ends[k].
    directions : ndarray, shape (N,), int
        +1 or -1: the direction vehicle order[k] sweeps in.
    makespan : float
        The least latest finishing time, s.
    """
    order = np.argsort(positions, kind="stable")
    m = x.shape[0]
    n = order.shape[0]
    gaps = np.diff(x)
    densities = np.atleast_2d(time_density)
    if densities.shape[0] == 1:
        densities = np.vstack((densities, densities))
    cum_times = {
        d: np.concatenate(([0.0], np.cumsum(0.5 * (row[:-1] + row[1:]) * gaps)))
        for d, row in zip(DIRECTIONS, densities, strict=True)
    }
    seam_cost = 0.5 * separation * densities.max(axis=0)
    index = np.arange(m)
    prev_open = np.maximum.accumulate(np.where(is_open, index, -1))
    following = np.where(is_open, index, m)
    next_open = np.minimum.accumulate(following[::-1])[::-1]
    next_open = np.where(next_open == m, -1, next_open)

    def reach(start, k, direction, left_cost, right_turn, limit, costs):
        """Index of the last point vehicle order[k] can finish by ``limit`` from ``start``
        (start - 1: none; -2: the last vehicle cannot finish the rest), charged ``left_cost``
        and, if ``right_turn``, its right seam; ``costs`` caches sector_costs by
        (start, k, direction) within one cut."""
        if start >= m:  # the vehicles to the left hold every point
            return m - 1
        key = (start, k, direction)
        if key not in costs:
            costs[key] = sector_costs(
                start,
                positions[order[k]],
                x,
                cum_times[direction],
                next_open,
                prev_open,
                speed,
                direction,
            )
        cost = costs[key] + left_cost
        if right_turn:  # the seam cost varies with the seam: the last sector that fits
            fits = np.flatnonzero(cost + seam_cost[np.maximum(prev_open[start:], 0)] <= limit)
            got = start + (int(fits[-1]) if fits.size else -1)
        else:
            got = start + int(np.searchsorted(cost, limit, side="right")) - 1
        if k == n - 1:
            return m - 1 if got == m - 1 else -2
        return got

    def cut(limits):
        """(reach, ends, directions) of the best assignment in which vehicle order[k] finishes
        by limits[k], or None."""
        # best[(d, e)]: vehicles 0..k with vehicle k sweeping d and vehicle k + 1 sweeping e
        best = {(0, d): (-1, [], []) for d in DIRECTIONS}
        costs = {}
        for k in range(n):
            nexts = DIRECTIONS if k < n - 1 else (0,)
            new = {}
            for d in DIRECTIONS:
                for e in nexts:
                    for p in {key[0] for key in best}:
                        if (p, d) not in best:
                            continue
                        previous = best[(p, d)]
                        start = previous[0] + 1
                        left_cost = 0.0
                        if p not in (0, d) and start < m and next_open[start] >= 0:
                            left_cost = seam_cost[next_open[start]]
                        right_turn = e not in (0, d)
                        got = reach(start, k, d, left_cost, right_turn, limits[k], costs)
                        if got >= start - 1 and ((d, e) not in new or got > new[(d, e)][0]):
                            new[(d, e)] = (got, previous[1] + [got], previous[2] + [d])
            if not new:
                return None
            best = new
        return max(best.values(), key=lambda value: value[0])

    high = 0.0
    for k in range(n):  # one vehicle sweeping everything in direction +1 is always feasible
        cost = sector_costs(0, positions[order[k]], x, cum_times[1], next_open, prev_open, speed, 1)
        high = max(high, cost[-1])
    high += 1e-9 + 2.0 * float(np.max(seam_cost))
    vehicles = np.arange(n)
    limits = np.full(n, high)
    fixed = np.zeros(n, dtype=bool)
    found = cut(limits)
    makespan = None
    for _ in range(n if refine else 1):
        # the least common limit of the vehicles not yet fixed
        low, high = 0.0, float(np.max(limits[~fixed]))
        for _ in range(BISECTION_STEPS):
            mid = 0.5 * (low + high)
            trial = cut(np.where(fixed, limits, mid))
            if trial is not None:
                high, found = mid, trial
            else:
                low = mid
            if high - low < TOLERANCE:
                break
        limits[~fixed] = high
        makespan = high if makespan is None else makespan
        # the vehicles that cannot finish sooner are fixed at it
        free = np.flatnonzero(~fixed)
        binding = [
            k for k in free if cut(np.where(vehicles == k, high - 2 * TOLERANCE, limits)) is None
        ]
        fixed[binding or free] = True
        if fixed.all():
            break
    _, ends, directions = found
    return order, np.asarray(ends, dtype=np.int64), np.asarray(directions, dtype=np.int64), makespan
