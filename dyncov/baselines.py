"""Yardsticks for a coverage mission: a lower bound on its duration, and a lawnmower survey.

Lower bound. d/dt of the integral of P phi over D is sum_i R(q_i), where
R(q) = integral of S(q, q~) phi(q~) dq~ is the delivery rate of one vehicle at q. Full coverage
needs that integral to reach at least C* times the integral of phi, and sum_i R(q_i) <= N max R,
so no controller finishes before

    T_lb = C* * integral(phi) / (N * max_q R(q)).

The bound ignores transit and overshoot (P > C*), so it is not attainable in general.

Lawnmower. The line is cut into N equal sectors, the k-th vehicle from the left takes the k-th
sector, transits to its nearer end at full speed, and, once all have arrived, every vehicle
sweeps its sector at one common constant speed, the fastest at which the sweeps alone deliver
C* to every point (computed from the sensor model by quadrature).
"""

import numpy as np
from scipy.optimize import minimize_scalar

from .errors import DyncovInputError
from .fleet import _check_positions, run_fleet
from .supervisor import NO_TARGET, Mode

CHUNK = 256
"""Vehicle positions evaluated per sensor call in the quadratures (bounds memory)."""

DEFAULT_TRANSIT_SPEED = 2.0
"""m/s, used for transit when the configuration is unsaturated."""


def _rates(sensor, domain, positions):
    """Yield (slice, S) for chunks of positions; S has shape (chunk, n_points)."""
    positions = np.ascontiguousarray(positions, dtype=np.float64)
    for start in range(0, positions.shape[0], CHUNK):
        chunk = positions[start : start + CHUNK]
        rate = np.empty((chunk.shape[0], domain.size))
        gradient = np.empty_like(rate)
        sensor.evaluate(chunk, domain.x, domain.z, out_rate=rate, out_rate_gradient=gradient)
        yield slice(start, start + chunk.shape[0]), rate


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
    for part, rate in _rates(sensor, domain, positions):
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
    """Transit to the sector start at full speed, wait for the fleet, sweep at ``sweep_speed``.

    Parameters
    ----------
    starts, ends : ndarray, shape (n_vehicles,), m, each vehicle's sweep from start to end
    sweep_speed : float, m/s
    transit_speed : float, m/s
    dt : float, s
    """

    def __init__(self, starts, ends, sweep_speed, transit_speed, dt):
        self.starts = starts
        self.ends = ends
        self.sweep_speed = sweep_speed
        self.transit_speed = transit_speed
        self.dt = dt
        n = starts.shape[0]
        self.modes = np.full(n, Mode.LAWNMOWER, dtype=np.int8)
        self.targets = np.full(n, NO_TARGET, dtype=np.int64)
        self.sweeping = False

    def command(self, positions, integrals, coverage):
        if not self.sweeping:
            gap = self.starts - positions
            if np.all(np.abs(gap) < 1e-9):
                self.sweeping = True
            else:
                return np.clip(gap / self.dt, -self.transit_speed, self.transit_speed)
        remaining = self.ends - positions
        step = np.sign(remaining) * self.sweep_speed
        return np.where(np.abs(remaining) <= self.sweep_speed * self.dt, remaining / self.dt, step)

    def stop(self):
        self.modes[:] = Mode.STOPPED


def plan_lawnmower(domain, sensor, config, initial_positions, *, quadrature_spacing=0.002):
    """Sectors, sweep directions and the common sweep speed of the lawnmower survey.

    Returns
    -------
    starts, ends : ndarray, shape (n_vehicles,), m (in the order of ``initial_positions``)
    sweep_speed : float, m/s
    """
    positions = _check_positions(initial_positions, config)
    n = positions.shape[0]
    edges = np.linspace(config.line_start, config.line_end, n + 1)
    order = np.argsort(positions, kind="stable")
    starts = np.empty(n)
    ends = np.empty(n)
    delivered_at_unit_speed = np.zeros(domain.size)
    for sector, vehicle in enumerate(order):
        a, b = edges[sector], edges[sector + 1]
        near_a = abs(positions[vehicle] - a) <= abs(positions[vehicle] - b)
        starts[vehicle], ends[vehicle] = (a, b) if near_a else (b, a)
        n_q = max(3, int(np.ceil((b - a) / quadrature_spacing)) + 1)
        path = np.linspace(a, b, n_q)
        weights = np.full(n_q, (b - a) / (n_q - 1))
        weights[[0, -1]] *= 0.5
        for part, rate in _rates(sensor, domain, path):
            delivered_at_unit_speed += weights[part] @ rate
    needed = domain.weights > 0
    # 0.1 % margin for the difference between the quadrature and the Euler steps
    sweep_speed = 0.999 * float(np.min(delivered_at_unit_speed[needed])) / config.c_star
    return starts, ends, sweep_speed


def simulate_lawnmower(
    domain, sensor, config, initial_positions, *, snapshot_interval=5.0, progress=None
):
    """Run the lawnmower survey through the same coverage loop as the controller.

    Returns
    -------
    CoverageHistory, with modes LAWNMOWER (then STOPPED once e = 0).
    """
    starts, ends, sweep_speed = plan_lawnmower(domain, sensor, config, initial_positions)
    transit = config.max_speed if config.max_speed is not None else DEFAULT_TRANSIT_SPEED
    if config.max_speed is not None:
        sweep_speed = min(sweep_speed, config.max_speed)
    controller = LawnmowerController(starts, ends, sweep_speed, transit, config.time_step)
    return run_fleet(
        domain,
        sensor,
        config,
        initial_positions,
        controller,
        snapshot_interval=snapshot_interval,
        progress=progress,
    )
