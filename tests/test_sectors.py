"""dyncov.laws.sectors: the least-makespan cut and its sweep directions, against brute force."""

import itertools

import numpy as np
import pytest

from dyncov.laws.sectors import partition


def finishing_times(positions, x, density, is_open, speed, separation, ends, directions):
    """Each vehicle's finishing time (vehicles from left to right), written from the module
    docstring: transit to the sweep's start, the sweep's time over the open points, and
    separation / 2 of sweep at its own open end of every seam whose two vehicles sweep
    opposite ways. ``density`` (M,) serves both directions; (2, M) has a row for sweeps in
    +1 and one for -1, and a seam is charged the larger of the two."""
    rows = np.atleast_2d(density)
    seam_density = rows.max(axis=0)
    starts = [0] + [e + 1 for e in ends[:-1]]
    times = []
    for k, (a, b) in enumerate(zip(starts, ends, strict=True)):
        own = [i for i in range(a, b + 1) if is_open[i]]
        if not own:
            times.append(0.0)
            continue
        lo, hi = own[0], own[-1]
        start = x[lo] if directions[k] > 0 else x[hi]
        own_density = rows[0 if directions[k] > 0 or rows.shape[0] == 1 else 1]
        work = np.trapezoid(own_density[lo : hi + 1], x[lo : hi + 1]) if hi > lo else 0.0
        t = abs(positions[k] - start) / speed + work
        if k > 0 and directions[k - 1] != directions[k]:
            t += 0.5 * separation * seam_density[lo]
        if k < len(ends) - 1 and directions[k + 1] != directions[k]:
            t += 0.5 * separation * seam_density[hi]
        times.append(t)
    return times


def brute_force(positions, x, density, is_open, speed, separation):
    m, n = x.shape[0], positions.shape[0]
    best = np.inf
    for cuts in itertools.combinations(range(m - 1), n - 1):
        ends = list(cuts) + [m - 1]
        for directions in itertools.product((1, -1), repeat=n):
            times = finishing_times(
                positions, x, density, is_open, speed, separation, ends, directions
            )
            best = min(best, max(times))
    return best


@pytest.mark.parametrize("per_direction", [False, True])
@pytest.mark.parametrize("seed", range(6))
def test_partition_matches_brute_force_over_cuts_and_directions(seed, per_direction):
    rng = np.random.default_rng(seed + (100 if per_direction else 0))
    m, n, speed, separation = 24, 3, 2.0, rng.uniform(0.0, 0.6)
    x = np.sort(rng.uniform(0.0, 6.0, m))
    # s/m, at least the transit's; with per_direction, sweeps in +1 and -1 cost differently
    density = rng.uniform(1.0 / speed, 3.0, (2, m) if per_direction else m)
    is_open = rng.random(m) > 0.15
    is_open[[0, -1]] = True
    positions = np.sort(rng.uniform(0.0, 6.0, n))
    expected = brute_force(positions, x, density, is_open, speed, separation)
    order, ends, directions, makespan = partition(
        positions, x, density, is_open, speed, separation=separation
    )
    assert np.array_equal(order, np.arange(n))
    assert makespan == pytest.approx(expected, abs=2e-3)
    achieved = finishing_times(
        positions, x, density, is_open, speed, separation, list(ends), list(directions)
    )
    assert max(achieved) <= makespan + 1e-9
    assert ends[-1] == m - 1 and np.all(np.diff(ends) >= 0)


def test_a_seam_cost_turns_opposite_sweeps_into_a_relay():
    """Two vehicles at the middle of a uniform line: without a seam cost they sweep outwards
    from the middle, back to back; a seam cost large enough makes them sweep the same way."""
    x = np.linspace(0.0, 10.0, 101)
    density = np.full(x.shape[0], 2.0)
    is_open = np.ones(x.shape[0], dtype=bool)
    positions = np.array([4.9, 5.1])
    _, _, free, free_time = partition(positions, x, density, is_open, 2.0)
    assert list(free) == [-1, 1]
    assert free_time == pytest.approx(0.05 + 10.0, abs=2e-3)  # 0.1 m to the middle, 5 m each
    _, _, relay, relay_time = partition(positions, x, density, is_open, 2.0, separation=20.0)
    assert relay[0] == relay[1]
    assert relay_time < free_time + 0.5 * 20.0 * 2.0


def test_refinement_gives_slack_ground_to_the_vehicle_that_finishes_it_soonest():
    """The makespan is set by a vehicle too far away for the others to help (10 s of work at
    its feet); of two vehicles near the other end, the one at the end must take the end's open
    points (the greedy cut alone hands them to its left neighbour, 0.6 m away)."""
    x = np.round(np.linspace(0.0, 50.0, 5001), 6)
    density = np.full(x.shape[0], 0.5)  # s/m: crossing at 2 m/s
    is_open = np.zeros(x.shape[0], dtype=bool)
    for low, high, dwell in ((0.0, 0.4, 25.0), (48.94, 49.23, 2.0), (49.99, 50.0, 2.0)):
        inside = (x >= low) & (x <= high)
        is_open |= inside
        density[inside] = dwell
    positions = np.array([0.0, 49.41, 50.0])
    args = (positions, x, density, is_open, 2.0)
    _, greedy_ends, _, greedy_time = partition(*args, refine=False)
    _, ends, directions, makespan = partition(*args)
    assert makespan == pytest.approx(greedy_time)
    end_points = np.flatnonzero(x >= 49.99)
    assert greedy_ends[1] >= end_points[-1]  # the greedy cut: the middle vehicle takes them
    assert ends[1] < end_points[0]  # refined: the vehicle at the end does
    times = finishing_times(positions, x, density, is_open, 2.0, 0.0, list(ends), list(directions))
    greedy = finishing_times(positions, x, density, is_open, 2.0, 0.0, list(greedy_ends), [1, 1, 1])
    assert max(times) == pytest.approx(times[0]) == pytest.approx(10.0, abs=2e-3)
    assert sorted(times, reverse=True) <= sorted(greedy, reverse=True)
    # the two near the end share its work: the later of them is done well before the greedy's
    assert max(times[1:]) < max(greedy[1:]) - 0.1
