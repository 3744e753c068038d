"""Yardsticks for a coverage mission: a lower bound on its duration, and a lawnmower survey.

Lower bound. d/dt of the integral of P phi over D is sum_i R(q_i), where
R(q) = integral of S(q, q~) phi(q~) dq~ is the delivery rate of one vehicle at q. Full coverage
needs that integral to reach at least C* times the integral of phi, and sum_i R(q_i) <= N max R,
so no controller finishes before

    T_lb = C* * integral(phi) / (N * max_q R(q)).

The bound ignores transit and overshoot (P > C*), so it is not attainable in general.

Lawnmower (depth-matched, planned at t = 0). The line is cut into contiguous sectors by the
same least-makespan partition as the coverage-front law (dyncov.front: equal work, transit
from the initial positions included, sweep directions chosen with the cut); each vehicle
transits at full speed to its sweep's start and sweeps the sector once to the other end at
the planned speed v(q), the speed profile at which a single pass over the whole line gives
every point at least C*: starting from
v = D(q) / C* (D the dose of one pass per unit inverse speed, dyncov.dose), v(q) is corrected
by P(q) / C* a few times and finally scaled so that min P = C* (by quadrature on the grid).
"""

import numpy as np
from scipy.optimize import minimize_scalar

from .dose import one_pass_speed, rate_chunks
from .errors import DyncovInputError
from .fleet import run_fleet
from .motion import check_line_positions
from .sectors import partition
from .supervisor import NO_TARGET, Mode

DEFAULT_TRANSIT_SPEED = 2.0
"""m/s, used for transit when the configuration is unsaturated."""
PROFILE_ITERATIONS = 50
"""Iterations of dyncov.dose.one_pass_speed for the lawnmower's plan: 8 left the profile 8 %
above C* everywhere (it is scaled to the worst point); 50 measured 1.04 / 1.05 / 1.04 / 1.09x
the LP limit for N = 1 / 2 / 4 / 8 (seeds 0-4, median); 100-200 gave outliers (1.28-1.42x)."""


def delivery_rate(sensor, domain, positions):
    """R(q) = integral over D of S(q, q~) phi dq~ for each vehicle position q.

    Parameters
    ----------
    positions : ndarray, shape (n,), m

    Returns
    -------
    ndarray, shape (n,), units of P times m per s
    """
    positions = np.atleast_1d(np.asarray(positions, dtype=np.float64))
    out = np.empty(positions.shape[0])
    for part, rate in rate_chunks(sensor, domain.x, domain.z, positions):
        out[part] = rate @ domain.weights
    return out


def coverage_time_lower_bound(domain, sensor, config, n_vehicles, *, grid_spacing=0.01):
    """T_lb = C* integral(phi) / (N max_q R(q)), s; see the module docstring.

    Returns
    -------
    (float, float, float): T_lb in s, the best position q in m, and max R.
    """
    if n_vehicles < 1:
        raise DyncovInputError(f"n_vehicles = {n_vehicles!r}: must be >= 1")
    n_grid = max(3, int(np.ceil((config.line_end - config.line_start) / grid_spacing)) + 1)
    grid = np.linspace(config.line_start, config.line_end, n_grid)
    rates = delivery_rate(sensor, domain, grid)
    best = int(np.argmax(rates))
    low = grid[max(best - 1, 0)]
    high = grid[min(best + 1, n_grid - 1)]
    refined = minimize_scalar(
        lambda q: -delivery_rate(sensor, domain, [q])[0],
        bounds=(low, high),
        method="bounded",
        options={"xatol": 1e-6},
    )
    q_best, r_max = grid[best], rates[best]
    if -refined.fun > r_max:
        q_best, r_max = float(refined.x), float(-refined.fun)
    t_lb = config.c_star * domain.weighted_length / (n_vehicles * r_max)
    return t_lb, float(q_best), float(r_max)


class LawnmowerController:
    """Transit to the sector start at full speed, then sweep at the planned speed v(q).

    Parameters
    ----------
    starts, ends : ndarray, shape (n_vehicles,), m, each vehicle's sweep from start to end
    profile_x, profile_speed : ndarray, shape (J,), m and m/s: v(q) on a grid
    transit_speed : float, m/s
    dt : float, s
    """

    def __init__(self, starts, ends, profile_x, profile_speed, transit_speed, dt):
        self.starts = starts
        self.ends = ends
        self.profile_x = profile_x
        self.profile_speed = profile_speed
        self.transit_speed = transit_speed
        self.dt = dt
        n = starts.shape[0]
        self.modes = np.full(n, Mode.LAWNMOWER, dtype=np.int8)
        self.targets = np.full(n, NO_TARGET, dtype=np.int64)
        self.sweeping = np.zeros(n, dtype=bool)
        self.active = np.ones(n, dtype=bool)

    def fail(self, vehicle):
        self.active[vehicle] = False

    def command(self, positions, integrals, coverage):
        gap = self.starts - positions
        self.sweeping |= np.abs(gap) < 1e-9
        transit = np.clip(gap / self.dt, -self.transit_speed, self.transit_speed)
        remaining = self.ends - positions
        # 1 / v interpolated linearly: a cell is crossed in the time the plan gives it
        speed = 1.0 / np.interp(positions, self.profile_x, 1.0 / self.profile_speed)
        sweep = np.where(
            np.abs(remaining) <= speed * self.dt, remaining / self.dt, np.sign(remaining) * speed
        )
        return np.where(self.active, np.where(self.sweeping, sweep, transit), 0.0)

    def stop(self):
        self.modes[:] = Mode.STOPPED


def plan_lawnmower(domain, sensor, config, initial_positions):
    """Sectors and sweep directions of the depth-matched lawnmower, and its speed profile.

    Returns
    -------
    starts, ends : ndarray, shape (n_vehicles,), m (in the order of ``initial_positions``)
    profile_x, profile_speed : ndarray, shape (J,), m and m/s
    """
    positions = check_line_positions(initial_positions, config)
    profile_x, profile_speed = one_pass_speed(domain, sensor, config, iterations=PROFILE_ITERATIONS)
    transit = config.max_speed if config.max_speed is not None else DEFAULT_TRANSIT_SPEED
    density = 1.0 / np.interp(domain.x, profile_x, profile_speed)  # s per m of sweep
    is_open = domain.weights > 0
    order, ends_index, directions, _ = partition(positions, domain.x, density, is_open, transit)
    starts_index = np.concatenate(([0], ends_index[:-1] + 1))
    starts = np.empty(positions.shape[0])
    ends = np.empty(positions.shape[0])
    for k, vehicle in enumerate(order):
        if ends_index[k] < starts_index[k]:  # no sector: stay put
            starts[vehicle] = ends[vehicle] = positions[vehicle]
            continue
        a, b = domain.x[starts_index[k]], domain.x[ends_index[k]]
        starts[vehicle], ends[vehicle] = (a, b) if directions[k] > 0 else (b, a)
    return starts, ends, profile_x, profile_speed


def simulate_lawnmower(
    domain, sensor, config, initial_positions, *, snapshot_interval=5.0, progress=None
):
    """Run the depth-matched lawnmower survey through the same coverage loop as the controllers.

    Returns
    -------
    CoverageHistory, with modes LAWNMOWER (then STOPPED once e = 0).
    """
    starts, ends, profile_x, profile_speed = plan_lawnmower(
        domain, sensor, config, initial_positions
    )
    transit = config.max_speed if config.max_speed is not None else DEFAULT_TRANSIT_SPEED
    controller = LawnmowerController(
        starts, ends, profile_x, profile_speed, transit, config.time_step
    )
    return run_fleet(
        domain,
        sensor,
        config,
        initial_positions,
        controller,
        snapshot_interval=snapshot_interval,
        progress=progress,
    )
