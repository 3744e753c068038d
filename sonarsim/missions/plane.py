"""A planar survey end to end: the lane law on a seabed surface (dyncov), the coverage checked
on the full sensor model, pings along the recorded tracks (sonarsim.ping.strip), the
gridded bathymetry and the OpenCV mosaics (sonarsim.products.swath), written as a planar run
file (HDF5 that xarray opens), a GeoTIFF of the two mosaics (elevation, backscatter) and two
figures.
"""

import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from tqdm.auto import tqdm

import dyncov
from dyncov.dose.plane import planar_dose_bound
from dyncov.motion import PlaneWorkspace
from sonarsim.coverage.check import FULL_CHECK_RATES, check_coverage
from sonarsim.coverage.mills_cross import MillsCrossSensor
from sonarsim.errors import SonarsimInputError
from sonarsim.io.plane import write_planar_run
from sonarsim.ping.strip import elevation_on, gate_for, survey_pings
from sonarsim.plots.plane import plot_planar_mission, plot_planar_products
from sonarsim.products.swath import SwathMosaic, grid_soundings
from sonarsim.seabed.bathymetry import Georeference, write_geotiff

STRATEGIES = ("lanes", "lawnmower")
BOUND_POINT_SPACING = 0.5
"""m, constraint points of the lower bound: samples the 2.5 m main lobes without aliasing"""
BOUND_SETTINGS = {"position_spacing": 2.0, "headings": 8, "rounds": 3}
"""the bound's vehicle positions (m apart), headings over [0, pi) and re-weighting rounds"""
SNAPSHOT_BYTES = 64e6
"""The coverage snapshots kept (in memory and in the run file) over the whole time limit."""


@dataclass(frozen=True)
class PlanarSurvey:
    """What run_planar_survey produced.

    Attributes
    ----------
    history : dyncov.CoverageHistory
    time_to_cover : float or None, s (None: e > 0 at the time limit)
    time_lower_bound : float, s, planar_dose_bound's (NaN when not computed)
    true_min_coverage : float, min P / C* of the full sensor model from the recorded tracks,
        at the checked points
    checked : str, which points were checked (planar_check: all, or a sample on large runs)
    min_separation : float, m, the least pairwise distance over the mission
    depth_rmse : float, m, gridded estimate against the true surface (cells with soundings)
    cells_filled : float, fraction of the depth cells with a sounding
    n_pings : int
    paths : dict name -> Path of the files written ("run", "geotiff", "figure", "products")
    wall_time : float, s
    """

    history: object
    time_to_cover: float | None
    time_lower_bound: float
    true_min_coverage: float
    checked: str
    min_separation: float
    depth_rmse: float
    cells_filled: float
    n_pings: int
    paths: dict
    wall_time: float


def run_planar_survey(
    surface, initial_positions, output, *, line_height, c_star=6000.0, max_speed=2.0,
    time_step=0.1, duration=7200.0, collision_distance=2.0, margin=3.0, strategy="lanes",
    receive=None, transmit=None, swath_deg=60.0, ping_interval=2.0, cell=0.5,
    mosaic_resolution=0.25, ping_config=None, georeference=None, seed=0, lower_bound=False,
    scenario_text=None, check_budget=FULL_CHECK_RATES, progress=True, overwrite=False,
):  # fmt: skip
    """Survey ``surface`` with the lane law (or the planned lawnmower) and image it; write the
    products into ``output``.

    Parameters
    ----------
    surface : dyncov.SurfaceDomain (analytic_surface, or read_bathymetry's)
    initial_positions : ndarray (N, 2), m
    output : folder for run.h5, mosaic.tif, survey.png and products.png
    line_height : float, m, the vehicles' plane (above every seabed point)
    c_star, max_speed (m/s), time_step (s), duration (s, the time limit; the
        coverage snapshots are spread over it), collision_distance
        (m), margin (m): the mission
    strategy : "lanes" (the feedback lane law, dyncov.laws.lanes) or "lawnmower" (the planned
        boustrophedon, dyncov.laws.lanes.PlannedLawnmower)
    receive, transmit : LineArray of the Mills cross (default: the paper's 40 elements);
        swath_deg : float, its swath half-angle
    ping_interval : float, s, between each vehicle's pings along its recorded track
    cell : float, m, depth cells of the gridded estimate
    mosaic_resolution : float, m, mosaic pixels
    ping_config : sonarsim.ping.chain.PingConfig (default: mode "baseband", eq. 2 in complex
        baseband, the fast alternative to "signal", its gate from planar_imaging.gate_for)
    georeference : geodata.Georeference of the surface's local frame (GeoTIFF placement)
    seed : int, speckle and noise
    lower_bound : bool, compute dyncov.dose.plane.planar_dose_bound for the fleet (full
        sensor model; seconds on a 20 m square, minutes on a 100 m one)
    scenario_text : str or None, the scenario's TOML, kept in the run file
    check_budget : float, rates (steps x vehicles x points) up to which the full model's
        coverage is checked at every point; above it, at a sample (sonarsim.coverage.check)
    progress : bool, progress bars
    overwrite : bool, replace existing files
    """
    started = time.perf_counter()
    positive = {"ping_interval": ping_interval, "cell": cell, "time_step": time_step}
    for name, value in dict(positive, mosaic_resolution=mosaic_resolution).items():
        if not (math.isfinite(value) and value > 0):
            raise SonarsimInputError(f"{name} = {value!r}: must be > 0")
    output = Path(output)
    paths = {"run": output / "run.h5", "geotiff": output / "mosaic.tif",
             "figure": output / "survey.png", "products": output / "products.png"}  # fmt: skip
    existing = [str(p) for p in paths.values() if p.exists()]
    if existing and not overwrite:
        raise SonarsimInputError(f"{', '.join(existing)} exist; pass overwrite=True")
    if strategy not in STRATEGIES:
        raise SonarsimInputError(f"strategy = {strategy!r}: must be one of {', '.join(STRATEGIES)}")
    sensor = MillsCrossSensor(
        line_height=line_height, receive=receive, transmit=transmit, swath_deg=swath_deg,
        window_nulls=1,
    )  # fmt: skip
    config = dyncov.ControllerConfig(
        c_star=c_star, max_speed=max_speed, time_step=time_step, duration=duration, law="lanes"
    )
    workspace = PlaneWorkspace(margin=margin, collision_distance=collision_distance)
    bar = tqdm(
        total=1.0, desc=f"coverage ({strategy})", disable=not progress,
        bar_format="{desc}: {percentage:3.0f}% of the way to e = 0 |{bar}| [{elapsed}{postfix}]",
    )  # fmt: skip

    def report(t, error):
        bar.set_postfix_str(f"t = {t:.0f} s, e = {error:.4f}", refresh=False)
        bar.update(min(1.0, max(0.0, 1.0 - error)) - bar.n)

    simulate = dyncov.simulate_coverage if strategy == "lanes" else dyncov.simulate_lawnmower
    history = simulate(
        surface, sensor, config, initial_positions, workspace=workspace, progress=report,
        snapshot_interval=max(5.0, 50 * time_step, duration * 8 * surface.size / SNAPSHOT_BYTES),
    )  # fmt: skip
    bar.close()
    full_model = sensor.full_model()
    with tqdm(total=1, desc="coverage on the full model", unit="block",
              disable=not progress) as check_bar:  # fmt: skip

        def checked(done, total):
            check_bar.total = total
            check_bar.update(done - check_bar.n)

        check = check_coverage(
            full_model, history, surface, time_step, rng=np.random.default_rng([seed, 1]),
            budget=check_budget, progress=checked,
        )  # fmt: skip
    bound = math.nan
    if lower_bound:
        if progress:
            tqdm.write("computing the dual dwell-time bound (dyncov.dose.plane)")
        x_min, x_max, y_min, y_max = surface.bounds
        area = (x_min - margin, x_max + margin, y_min - margin, y_max + margin)
        spacing = float(np.min(np.diff(surface.x)))
        bound = planar_dose_bound(
            surface, full_model, len(initial_positions), c_star, area,
            point_stride=max(1, int(round(BOUND_POINT_SPACING / spacing))),
            **BOUND_SETTINGS,
        ).time  # fmt: skip
    every = max(1, int(round(ping_interval / time_step)))
    ping_bar = tqdm(desc="pings", unit="step", disable=not progress)
    pings = survey_pings(
        surface, history.positions[:-1], history.headings[:-1], line_height, every=every,
        config=ping_config or gate_for(surface, line_height, mode="baseband"),
        receive=receive, transmit=transmit, rng=np.random.default_rng(seed),
        progress=lambda done, total: (setattr(ping_bar, "total", total), ping_bar.update(1)),
    )  # fmt: skip
    ping_bar.close()
    soundings = np.concatenate([p.soundings for p in pings])
    x_min, x_max, y_min, y_max = surface.bounds
    gridded = grid_soundings(
        soundings,
        np.arange(x_min, x_max + cell / 2, cell),
        np.arange(y_min, y_max + cell / 2, cell),
    )
    mosaic = SwathMosaic((x_min, x_max), (y_min, y_max), mosaic_resolution)
    # each swath as long as the distance its vehicle runs to its next ping (pings are in
    # survey_pings' order: step by step, vehicle by vehicle)
    tracks = history.positions[:-1]
    steps = np.arange(0, tracks.shape[0], every)
    run = np.linalg.norm(tracks[np.minimum(steps + every, tracks.shape[0] - 1)] - tracks[steps],
                         axis=2).ravel()  # fmt: skip
    for p, distance in zip(pings, run, strict=True):
        mosaic.add(p, along_width=max(mosaic_resolution, float(distance)))
    elevation = elevation_on(surface)
    rmse = gridded.rmse(elevation)
    output.mkdir(parents=True, exist_ok=True)
    write_planar_run(
        paths["run"], surface, history, c_star=c_star, strategy=strategy,
        time_lower_bound=bound, true_min_coverage=check.least(c_star),
        collision_distance=collision_distance, gridded=gridded, mosaic=mosaic,
        true_coverage=check.coverage, overwrite=overwrite,
        attributes={"depth_rmse": rmse, "n_pings": len(pings), "seed": seed,
                    "time_step": time_step,
                    "true_coverage_points": check.description(),
                    **({} if scenario_text is None else {"scenario": scenario_text})},
    )  # fmt: skip
    write_geotiff(
        paths["geotiff"], mosaic.x, mosaic.y,
        {"elevation": mosaic.image("elevation"), "backscatter": mosaic.image("backscatter")},
        georeference=georeference or Georeference(), overwrite=overwrite,
    )  # fmt: skip
    plot_planar_mission(
        paths["figure"],
        surface,
        history,
        check.coverage,
        c_star,
        collision_distance=collision_distance,
        time_lower_bound=bound,
    )
    plot_planar_products(paths["products"], surface, gridded, mosaic, elevation)
    return PlanarSurvey(
        history, history.time_to_cover, bound, check.least(c_star), check.description(),
        float(history.separation.min()), rmse, float(np.mean(gridded.count > 0)), len(pings),
        paths, time.perf_counter() - started,
    )  # fmt: skip
