"""The paper's mission on a line: scenario -> beam-pattern (or imaging) sensor -> dyncov
controller -> LineMissionResult."""

import time

import numpy as np

from dyncov import simulate_coverage, simulate_lawnmower
from dyncov.dose import coverage_time_lower_bound
from dyncov.dose.line import dwell_time_limit
from sonarsim.coverage.imaging import build_imaging_sensor
from sonarsim.missions.imaging import imaging_outcome
from sonarsim.missions.result import LineMissionResult

SIMULATORS = {"controller": simulate_coverage, "lawnmower": simulate_lawnmower}
"""Strategy -> the dyncov simulation that runs it."""


def run_line_mission(scenario, *, seed, strategy, progress):
    """Simulate a line scenario (arguments checked by sonarsim.missions.run_mission).

    Returns
    -------
    LineMissionResult
    """
    domain = scenario.domain()
    imaging = scenario.imaging.enabled and strategy == "controller"
    sensor = build_imaging_sensor(scenario, seed=seed) if imaging else None
    config = scenario.controller_config()
    initial = scenario.initial_positions(seed)
    started = time.perf_counter()
    beam_sensor = scenario.coverage_sensor()
    history = SIMULATORS[strategy](
        domain,
        sensor or beam_sensor,
        config,
        initial,
        snapshot_interval=scenario.simulation.snapshot_interval,
        progress=progress.coverage,
    )
    wall_time = time.perf_counter() - started
    survivors = initial.shape[0] - len(config.failures)
    limit = dwell_time_limit(domain, beam_sensor, config, max(survivors, 1))
    energy_bound, _, _ = coverage_time_lower_bound(domain, beam_sensor, config, max(survivors, 1))
    return LineMissionResult(
        scenario=scenario,
        seed=seed,
        strategy=strategy,
        history=history,
        domain_x=np.array(domain.x),
        domain_z=np.array(domain.z),
        time_lower_bound=limit.time,
        wall_time=wall_time,
        imaging=imaging_outcome(sensor, scenario, history.positions) if imaging else None,
        energy_bound=energy_bound,
        min_separation=minimum_separation(history.positions, config.time_step, config.failures),
    )


SEPARATION_AFTER = 10.0
"""s: the least gap between vehicles is measured after this start-up time."""


def minimum_separation(positions, time_step, failures=()):
    """Least distance between two vehicles after SEPARATION_AFTER s, m (NaN for one vehicle).
    A vehicle lost at time t (``failures``: (vehicle, t) pairs) has left the line (surfaced):
    from t on it is not counted."""
    if positions.shape[1] < 2:
        return float("nan")
    positions = np.array(positions, dtype=np.float64)
    for vehicle, when in failures:
        positions[int(round(when / time_step)) :, vehicle] = np.nan
    later = positions[int(round(SEPARATION_AFTER / time_step)) :]
    if later.shape[0] == 0:
        later = positions[-1:]
    gaps = np.diff(np.sort(later, axis=1), axis=1)  # NaNs sort last: their gaps are NaN
    return float(np.nanmin(gaps)) if np.any(np.isfinite(gaps)) else float("nan")
