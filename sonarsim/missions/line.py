"""The paper's mission on a line: scenario -> beam-pattern (or imaging) sensor -> dyncov
controller -> LineMissionResult."""

from __future__ import annotations

import time
from collections.abc import Iterable
from typing import TYPE_CHECKING

import numpy as np

from dyncov import simulate_coverage, simulate_lawnmower
from dyncov.dose import coverage_time_lower_bound, remaining_work_limit
from dyncov.dose.line import dwell_time_limit
from sonarsim.missions.imaging import imaging_outcome
from sonarsim.missions.result import LineMissionResult

if TYPE_CHECKING:
    from sonarsim.missions.progress import MissionProgress
    from sonarsim.scenario.line import Scenario

SIMULATORS = {"controller": simulate_coverage, "lawnmower": simulate_lawnmower}
"""Strategy -> the dyncov simulation that runs it."""


def run_line_mission(
    scenario: Scenario, *, seed: int, strategy: str, progress: MissionProgress
) -> LineMissionResult:
    """Simulate a line scenario (arguments checked by sonarsim.missions.run_mission).

    Parameters
    ----------
    scenario : Scenario
        The line scenario.
    seed : int
        >= 0: the initial positions (when the scenario does not fix them), the speckle and
        the noise.
    strategy : {"controller", "lawnmower"}
        The scenario's feedback law, or the planned baseline (SIMULATORS).
    progress : MissionProgress
        Told the coverage loop's time (s) and error.

    Returns
    -------
    LineMissionResult
        The mission, its dwell-time limit and energy bound (s) and the least separation (m).
    """
    domain = scenario.domain()
    imaging = scenario.imaging.enabled and strategy == "controller"
    sensor = scenario.imaging_sensor(seed) if imaging else None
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
    if config.failures or config.stalls:
        limit = remaining_work_limit(
            domain, beam_sensor, config, initial.shape[0], history.snapshot_time,
            history.snapshots, history.positions,
        )  # fmt: skip
        limit = float("nan") if limit is None else limit
    else:
        limit = dwell_time_limit(domain, beam_sensor, config, initial.shape[0]).time
    energy_bound, _, _ = coverage_time_lower_bound(domain, beam_sensor, config, max(survivors, 1))
    return LineMissionResult(
        scenario=scenario,
        seed=seed,
        strategy=strategy,
        history=history,
        domain_x=np.array(domain.x),
        domain_z=np.array(domain.z),
        time_lower_bound=limit,
        wall_time=wall_time,
        imaging=imaging_outcome(sensor, scenario, history.positions) if imaging else None,
        energy_bound=energy_bound,
        min_separation=minimum_separation(history.positions, config.time_step, config.failures),
    )


SEPARATION_AFTER = 10.0
"""s: the least gap between vehicles is measured after this start-up time."""


def minimum_separation(
    positions: np.ndarray, time_step: float, failures: Iterable[tuple[int, float]] = ()
) -> float:
    """Least distance between two vehicles after SEPARATION_AFTER s, m (NaN for one vehicle).
    A vehicle lost at time t (``failures``: (vehicle, t) pairs) has left the line (surfaced):
    from t on it is not counted.

    Parameters
    ----------
    positions : ndarray, shape (T, N)
        The recorded positions on the line, m, one row per time step.
    time_step : float
        The time between rows, s.
    failures : iterable of tuple of (int, float)
        (vehicle index, time in s) of every vehicle lost; none by default.

    Returns
    -------
    float
        The least gap between two vehicles still on the line, m (NaN for one vehicle, or when
        no two are left).
    """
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
