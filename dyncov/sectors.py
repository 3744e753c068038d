"""Contiguous sectors of least makespan: the line's open work cut among vehicles in the order
of their positions (used by the coverage-front law, dyncov.front, and the lawnmower,
dyncov.baselines).

A vehicle at q that owns the sector [x_a, x_b] finishes at
t = (distance from q to the nearer end of the sector's open points) / speed
+ integral of the time density over those points. The cut that minimises max t over the
vehicles is found by bisection on a trial time T: the vehicles, from the left, each take the
longest sector they can finish by T (greedy), and T is feasible when the last one can finish
the rest.
"""

import numpy as np

BISECTION_STEPS = 40


def sector_costs(start, position, x, cum_time, next_open, prev_open, speed):
    """Finishing time of a vehicle at ``position`` for every sector [x[start], x[b]],
    b = start .. M-1 (non-decreasing in b), s."""
    b = np.arange(start, x.shape[0])
    lo = next_open[start]
    if lo < 0:
        return np.zeros(b.shape[0])
    hi = prev_open[b]
    has = hi >= lo
    x_lo, x_hi = x[lo], x[np.maximum(hi, lo)]
    transit = np.where(
        position <= x_lo,
        x_lo - position,
        np.where(position >= x_hi, position - x_hi, np.minimum(position - x_lo, x_hi - position)),
    )
    work = cum_time[np.maximum(hi, lo)] - cum_time[lo]
    return np.where(has, transit / speed + work, 0.0)


def partition(positions, x, time_density, is_open, speed):
    """Sector ends (index of each vehicle's last point, vehicles in the order of ``positions``
    sorted) minimising the latest finishing time; see the module docstring, step 2.

    Returns
    -------
    order : ndarray, shape (N,), vehicle indices from left to right
    ends : ndarray, shape (N,), int: sector k is points ends[k-1]+1 .. ends[k]
    makespan : float, s
    """
    order = np.argsort(positions, kind="stable")
    m = x.shape[0]
    gaps = np.diff(x)
    cum_time = np.concatenate(
        ([0.0], np.cumsum(0.5 * (time_density[:-1] + time_density[1:]) * gaps))
    )
    index = np.arange(m)
    prev_open = np.maximum.accumulate(np.where(is_open, index, -1))
    following = np.where(is_open, index, m)
    next_open = np.minimum.accumulate(following[::-1])[::-1]
    next_open = np.where(next_open == m, -1, next_open)

    def cut(limit):
        ends = np.empty(order.shape[0], dtype=np.int64)
        start = 0
        for k, vehicle in enumerate(order):
            if start >= m:  # the vehicles to the left hold every point
                ends[k:] = m - 1
                return ends, True
            cost = sector_costs(start, positions[vehicle], x, cum_time, next_open, prev_open, speed)
            if k == order.shape[0] - 1:
                ends[k] = m - 1
                return ends, cost[-1] <= limit
            # reach = start - 1: this vehicle takes no point
            ends[k] = start + int(np.searchsorted(cost, limit, side="right")) - 1
            start = ends[k] + 1
        return ends, True

    low, high = 0.0, 0.0
    for vehicle in order:  # one vehicle doing everything is always feasible
        high = max(
            high, sector_costs(0, positions[vehicle], x, cum_time, next_open, prev_open, speed)[-1]
        )
    high = high + 1e-9
    best, _ = cut(high)
    for _ in range(BISECTION_STEPS):
        mid = 0.5 * (low + high)
        ends, feasible = cut(mid)
        if feasible:
            high, best = mid, ends
        else:
            low = mid
        if high - low < 1e-3:
            break
    return order, best, high
