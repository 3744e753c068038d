"""The energy bound on a line mission's duration (the looser yardstick beside the dwell-time
limit of dyncov.dose.line).

d/dt of the integral of P phi over D is sum_i R(q_i), where
R(q) = integral of S(q, q~) phi(q~) dq~ is the delivery rate of one vehicle at q. Full
coverage needs that integral to reach at least C* times the integral of phi, and
sum_i R(q_i) <= N max R, so no controller finishes before

    T_lb = C* * integral(phi) / (N * max_q R(q)).

The bound ignores transit and overshoot (P > C*), so it is not attainable in general.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import minimize_scalar

from dyncov.dose.line import rate_chunks
from dyncov.errors import DyncovInputError

if TYPE_CHECKING:
    from dyncov.config import ControllerConfig
    from dyncov.domain import Domain
    from dyncov.sensor import SensorModel


def delivery_rate(sensor: SensorModel, domain: Domain, positions: ArrayLike) -> np.ndarray:
    """R(q) = integral over D of S(q, q~) phi dq~ for each vehicle position q.

    Parameters
    ----------
    sensor : dyncov.SensorModel
        The sensor model on the line.
    domain : dyncov.Domain
        The seabed curve (its points and weights).
    positions : array_like, shape (n,)
        The vehicle positions q, m (a scalar counts as one).

    Returns
    -------
    ndarray, shape (n,)
        R(q), units of P times m per s.
    """
    positions = np.atleast_1d(np.asarray(positions, dtype=np.float64))
    out = np.empty(positions.shape[0])
    for part, rate in rate_chunks(sensor, domain.x, domain.z, positions):
        out[part] = rate @ domain.weights
    return out


def coverage_time_lower_bound(
    domain: Domain,
    sensor: SensorModel,
    config: ControllerConfig,
    n_vehicles: int,
    *,
    grid_spacing: float = 0.01,
) -> tuple[float, float, float]:
    """T_lb = C* integral(phi) / (N max_q R(q)), s; see the module docstring.

    max_q R(q) is searched on a grid over [line_start, line_end], then refined around the
    grid's best position (scipy.optimize.minimize_scalar).

    Parameters
    ----------
    domain : dyncov.Domain
        The seabed curve.
    sensor : dyncov.SensorModel
        The sensor model on the line.
    config : dyncov.ControllerConfig
        The controller settings (c_star, line_start, line_end).
    n_vehicles : int
        Number of vehicles N, >= 1.
    grid_spacing : float
        Step of the grid of positions searched, m (at least 3 positions).

    Returns
    -------
    t_lb : float
        T_lb, s.
    q_best : float
        The best position q, m.
    r_max : float
        max R, units of P times m per s.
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
