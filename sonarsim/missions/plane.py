"""A planar survey: the scenario's law (the lane law by default) or the planned lawnmower on a
seabed surface (dyncov), the coverage checked on the full sensor model from the recorded
tracks, the dual dwell-time bound when asked for, pings along the tracks
(sonarsim.ping.strip), and the gridded bathymetry and the OpenCV mosaics
(sonarsim.products.swath) -> PlanarMissionResult. Nothing is written or drawn here
(sonarsim.workflow does that).
"""

from __future__ import annotations

import math
import time
from typing import TYPE_CHECKING

import numpy as np

from dyncov import simulate_coverage, simulate_lawnmower
from dyncov.dose.plane import planar_dose_bound
from sonarsim.coverage.check import check_coverage
from sonarsim.missions.result import PlanarMissionResult
from sonarsim.ping.strip import elevation_on, survey_pings
from sonarsim.products.swath import SwathMosaic, grid_soundings

if TYPE_CHECKING:
    from sonarsim.missions.progress import MissionProgress
    from sonarsim.scenario.plane import PlanarScenario

SIMULATORS = {"controller": simulate_coverage, "lawnmower": simulate_lawnmower}
"""Strategy -> the dyncov simulation that runs it."""
BOUND_POINT_SPACING = 1.0
"""m, constraint points of the lower bound (fewer points only lower it: any subset of the
constraints is a relaxation); its certificate checks the aliasing of the 2.5 m main lobes"""
BOUND_SETTINGS = {"position_spacing": 2.0, "headings": 8, "rounds": 1, "certify_levels": 1}
"""the bound's vehicle positions (m apart), headings over [0, pi), re-weighting rounds (the
re-weighted duals peak between positions, so their certified bounds came out lower than the
smooth first dual's) and the refinements of its check (1: positions 1 m apart, 16 headings;
the check's last change is added to the scale as a margin when it is not converged)"""
SNAPSHOT_BYTES = 64e6
"""The coverage snapshots kept (in memory and in the run file) over the whole time limit."""


def run_planar_mission(
    scenario: PlanarScenario, *, seed: int, strategy: str, progress: MissionProgress
) -> PlanarMissionResult:
    """Simulate a planar scenario (arguments checked by sonarsim.missions.run_mission).

    Parameters
    ----------
    scenario : PlanarScenario
        The planar survey.
    seed : int
        >= 0: the initial positions (when the scenario does not fix them), the check's
        sample, the speckle and the noise.
    strategy : {"controller", "lawnmower"}
        The scenario's feedback law, or the planned baseline (SIMULATORS).
    progress : MissionProgress
        Told the coverage loop's time (s) and error, then each later stage's units done.

    Returns
    -------
    PlanarMissionResult
        The survey, its check on the full sensor model, the bound (s, NaN unless
        ``simulation.lower_bound``), the gridded depths and the mosaics.
    """
    started = time.perf_counter()
    surface = scenario.surface
    sensor = scenario.coverage_sensor()
    config = scenario.controller_config()
    time_step, duration = config.time_step, config.duration
    initial = scenario.initial_positions(seed)
    history = SIMULATORS[strategy](
        surface, sensor, config, initial, workspace=scenario.workspace(),
        progress=progress.coverage,
        snapshot_interval=max(5.0, 50 * time_step, duration * 8 * surface.size / SNAPSHOT_BYTES),
    )  # fmt: skip
    full_model = sensor.full_model()
    check = check_coverage(
        full_model, history, surface, time_step, rng=np.random.default_rng([seed, 1]),
        progress=lambda done, total: progress.stage("coverage on the full model", done, total),
    )  # fmt: skip
    bound = math.nan
    if scenario.simulation.lower_bound:
        margin = scenario.fleet.margin
        x_min, x_max, y_min, y_max = surface.bounds
        area = (x_min - margin, x_max + margin, y_min - margin, y_max + margin)
        spacing = float(np.min(np.diff(surface.x)))
        bound = planar_dose_bound(
            surface, full_model, len(initial), config.c_star, area,
            point_stride=max(1, int(round(BOUND_POINT_SPACING / spacing))),
            progress=lambda done, total: progress.stage("dual dwell-time bound", done, total),
            **BOUND_SETTINGS,
        ).time  # fmt: skip
    every = max(1, int(round(scenario.imaging.ping_interval / time_step)))
    receive, transmit = scenario.arrays()
    pings = survey_pings(
        surface, history.positions[:-1], history.headings[:-1], scenario.fleet.line_height,
        every=every, config=scenario.ping_config(), receive=receive, transmit=transmit,
        rng=np.random.default_rng(seed),
        progress=lambda done, total: progress.stage("pings", done, total),
        projector=scenario.imaging.projector, nulls=scenario.imaging.along_track_nulls,
    )  # fmt: skip
    soundings = np.concatenate([p.soundings for p in pings])
    x_min, x_max, y_min, y_max = surface.bounds
    cell = scenario.imaging.cell
    gridded = grid_soundings(
        soundings,
        np.arange(x_min, x_max + cell / 2, cell),
        np.arange(y_min, y_max + cell / 2, cell),
    )
    resolution = scenario.imaging.mosaic_resolution
    mosaic = SwathMosaic((x_min, x_max), (y_min, y_max), resolution)
    # each swath as long as the distance its vehicle runs to its next ping (pings are in
    # survey_pings' order: step by step, vehicle by vehicle)
    tracks = history.positions[:-1]
    steps = np.arange(0, tracks.shape[0], every)
    run = np.linalg.norm(tracks[np.minimum(steps + every, tracks.shape[0] - 1)] - tracks[steps],
                         axis=2).ravel()  # fmt: skip
    for p, distance in zip(pings, run, strict=True):
        mosaic.add(p, along_width=max(resolution, float(distance)))
    return PlanarMissionResult(
        scenario=scenario,
        seed=seed,
        strategy=strategy,
        history=history,
        time_lower_bound=bound,
        wall_time=time.perf_counter() - started,
        min_separation=float(history.separation.min()),
        surface=surface,
        check=check,
        gridded=gridded,
        mosaic=mosaic.images(),
        n_pings=len(pings),
        depth_rmse=gridded.rmse(elevation_on(surface)),
    )
