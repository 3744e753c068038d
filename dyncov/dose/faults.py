"""Remaining-work limits of a line mission with faults: the dwell-time limit T_LP
(dyncov.dose.line.dwell_time_limit) carried past a lost or a stalled vehicle.

Lost vehicles. Let t_L be the last failure time and P(t_L) the dose the fleet had delivered by
then (the mission's own snapshot at t_L, dyncov.run_fleet keeps one). From t_L on at most N_L
vehicles survive, and whatever they do they must deliver max(C* - P(t_L), 0) everywhere, so

    T >= t_L + LP(C* - P(t_L)) / N_L,

LP(b) being the least total dwell that delivers b (transit free). Given the history up to t_L
no controller does better; T_LP / N_L of the whole work is no bound at all (the vehicles lost
at t_L had done part of it).

Stalled vehicles. A vehicle stalled from s to e (and the mission not over before e) dwells
d = e - s at its position q there: a fixed dwell that delivers d S(q, x) whatever the others
do. The fleet's other dwell adds up to N T - sum d, so

    T >= (LP(C* - sum_stalls d S(q, x)) + sum_stalls d) / N,

valid when that is past every stall's end (else only T_LP holds: a mission over before a
stall ends never had all of it); T_LP itself holds too, and the larger is returned.

A mission with both kinds of fault gets no limit here (None).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from dyncov.dose.line import dwell_time_limit, rate_table

if TYPE_CHECKING:
    from dyncov.config import ControllerConfig
    from dyncov.domain import Domain
    from dyncov.sensor import SensorModel


def remaining_work_limit(
    domain: Domain,
    sensor: SensorModel,
    config: ControllerConfig,
    n_vehicles: int,
    snapshot_time: np.ndarray,
    snapshots: np.ndarray,
    positions: np.ndarray,
) -> float | None:
    """The least time to cover of a mission with ``config.failures`` or ``config.stalls``
    (module docstring), given its history up to the fault; T_LP when it has neither.

    Parameters
    ----------
    domain : dyncov.Domain
        The seabed curve; its points of positive weight must get C*.
    sensor : dyncov.SensorModel
        The sensor model on the true seabed.
    config : dyncov.ControllerConfig
        The controller settings read: c_star, time_step, failures, stalls, line_start,
        line_end.
    n_vehicles : int
        Number of vehicles N at the start.
    snapshot_time : ndarray, shape (K,)
        The mission's snapshot times, s (dyncov.CoverageHistory.snapshot_time; it holds one
        at every failure time).
    snapshots : ndarray, shape (K, M)
        P at those times (units of P).
    positions : ndarray, shape (T, N)
        The recorded positions, one row per step of config.time_step, m.

    Returns
    -------
    float or None
        The limit, s; None for a mission with both failures and stalls, or one whose
        vehicles are all lost.
    """
    failures, stalls = config.failures, config.stalls
    if failures and stalls:
        return None
    if failures:
        last = max(when for _, when in failures)
        steps = int(np.ceil(last / config.time_step - 1e-9))
        at = steps * config.time_step
        k = int(np.argmin(np.abs(np.asarray(snapshot_time) - at)))
        if abs(snapshot_time[k] - at) > 1e-9 * max(1.0, at):
            raise ValueError(f"no snapshot of P at the failure time {at} s")
        survivors = n_vehicles - len({vehicle for vehicle, _ in failures})
        if survivors < 1:
            return None
        remaining = dwell_time_limit(domain, sensor, config, survivors, delivered=snapshots[k])
        return at + remaining.time
    plain = dwell_time_limit(domain, sensor, config, n_vehicles).time
    if not stalls:
        return plain
    dt = config.time_step
    delivered = np.zeros(domain.x.shape[0])
    stalled_time = 0.0
    for vehicle, start, end in stalls:
        # the steps k of the window, start <= k dt < end (as dyncov.run_fleet counts them)
        first = int(np.ceil((start - 1e-12) / dt))
        steps = int(np.ceil((end - 1e-12) / dt)) - first
        row = min(first, positions.shape[0] - 1)
        rates = rate_table(sensor, domain.x, domain.z, positions[row : row + 1, vehicle])[0]
        delivered += steps * dt * rates
        stalled_time += steps * dt
    free = dwell_time_limit(domain, sensor, config, 1, delivered=delivered)
    limit = (free.total_dwell + stalled_time) / n_vehicles
    # the stalled dwell is all there only if the mission outlasts its stalls
    return max(limit, plain) if limit >= max(end for _, _, end in stalls) else plain
