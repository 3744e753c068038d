"""What ``sonarsim run`` does, for a scenario of either kind: the mission, its run file (and on
the plane its GeoTIFF mosaic), its figures and a report, into one folder.

    report = sonarsim.run(sonarsim.load_scenario("data/scenarios/paper.toml"), "out/paper")
    print("\\n".join(report.lines))

The folder is checked before any work (created if need be, writable, no earlier run file
replaced unless ``overwrite``); a run that fails or is interrupted removes the folders it
created while they are still empty, and never leaves a partial run file.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sonarsim.display import MissionDisplay
from sonarsim.errors import SonarsimInputError
from sonarsim.io.geotiff import write_geotiff
from sonarsim.io.runfile import write_run
from sonarsim.missions.line import SEPARATION_AFTER
from sonarsim.missions.result import MissionResult
from sonarsim.missions.run import run_mission
from sonarsim.plots.figures import write_figures
from sonarsim.plots.line import plot_error_comparison
from sonarsim.scenario.line import Scenario
from sonarsim.scenario.plane import PlanarScenario
from sonarsim.scenario.shipped import with_shipped_front_law
from sonarsim.seabed.bathymetry import Georeference

RUN_FILE = "mission.h5"
"""The run file's name in the output folder (either kind)."""
GEOTIFF = "mosaic.tif"
"""The planar mosaic's GeoTIFF (bands: elevation, m, z up; backscatter, dB)."""
COMPARISON_FIGURE = "fig6_error_comparison.png"
MOSAIC_TAGS = {
    "elevation": "z up, m: a depth (positive down) is minus the elevation, whatever the "
    "bathymetry file held",
    "backscatter": "20 log10 s*, dB, of each beam's envelope maximum",
}
"""The GeoTIFF mosaic's metadata: what its bands mean."""


@dataclass(frozen=True)
class RunReport:
    """What :func:`run` did.

    Attributes
    ----------
    result : MissionResult
        The mission (line or plane).
    comparison : MissionResult or None
        The same scenario and seed under the coverage-front law, run beside a line mission of
        the paper's laws (the main command's comparison), else None.
    paths : dict
        Name -> Path of every file written: "run", "geotiff" (the plane), "figures" (a list).
    lines : list of str
        The report, as ``sonarsim run`` prints it.
    """

    result: MissionResult
    comparison: MissionResult | None
    paths: dict
    lines: list

    @property
    def reached_goal(self) -> bool:
        """The mission covered the seabed within its duration, checked on the true seabed
        (``MissionResult.covered_on_true_seabed``); ``sonarsim run`` exits with
        GOAL_MISSED_STATUS where it did not."""
        return bool(self.result.covered_on_true_seabed)


def _simulate(scenario, seed, strategy, progress, name):
    display = MissionDisplay(name, scenario.simulation.duration, enabled=progress)
    try:
        return run_mission(scenario, seed=seed, strategy=strategy, progress=display)
    finally:
        display.close()


def prepare_folder(
    folder: str | os.PathLike, *, overwrite: bool = False, files: Iterable[str] = (RUN_FILE,)
) -> tuple[Path, list[Path]]:
    """The output folder, created if need be; returns (folder, the folders this call made).

    Parameters
    ----------
    folder : str or os.PathLike
        The output folder.
    overwrite : bool
        Allow ``files`` to exist already (they will be replaced).
    files : iterable of str
        The names of the files the run will write into the folder (default: RUN_FILE).

    Returns
    -------
    folder : Path
        The folder, created if need be and writable.
    made : list of Path
        The folders this call created, innermost first (removed again if the run fails
        while they are still empty).

    Raises
    ------
    SonarsimInputError
        The folder cannot be created or written, or holds one of ``files`` and ``overwrite``
        is false.
    """
    folder = Path(folder)
    made = [parent for parent in (folder, *folder.parents) if not parent.exists()]
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise SonarsimInputError(
            f"--out {folder}: cannot create the folder ({exc.strerror})"
        ) from None
    if not os.access(folder, os.W_OK | os.X_OK):
        raise SonarsimInputError(f"--out {folder}: the folder is not writable")
    for name in files:
        if (folder / name).exists() and not overwrite:
            raise SonarsimInputError(
                f"--out {folder}: {name} exists; pass --overwrite to replace it"
            )
    return folder, made


def _remove_if_empty(made):
    """Remove the folders a failed or interrupted run created, where they are still empty."""
    for folder in made:  # innermost first
        try:
            folder.rmdir()
        except OSError:
            return


def run(
    scenario: Scenario | PlanarScenario,
    out: str | os.PathLike,
    *,
    seed: int = 0,
    strategy: str = "controller",
    overwrite: bool = False,
    progress: bool = True,
) -> RunReport:
    """Run ``scenario`` and write its run file, figures (and on the plane its GeoTIFF) into
    ``out``.

    Parameters
    ----------
    scenario : Scenario or PlanarScenario
        From sonarsim.load_scenario.
    out : str or os.PathLike
        The output folder (created if need be).
    seed : int
        >= 0: the deployment, speckle and noise.
    strategy : {"controller", "lawnmower"}
        The scenario's ``[control] law``, or the planned baseline.
    overwrite : bool
        Replace an earlier run file (and mosaic) in ``out``.
    progress : bool
        Progress bars on standard error.

    Returns
    -------
    RunReport
        The result, the files written, and the report's lines.

    Raises
    ------
    SonarsimInputError
        The folder cannot be used (see :func:`prepare_folder`), or a bad argument.
    """
    if not isinstance(scenario, (Scenario, PlanarScenario)):
        raise SonarsimInputError(
            "scenario must be a Scenario or a PlanarScenario (see sonarsim.load_scenario), "
            f"got {type(scenario).__name__}"
        )
    planar = scenario.kind == "plane"
    files = (RUN_FILE, GEOTIFF) if planar else (RUN_FILE,)
    folder, made = prepare_folder(out, overwrite=overwrite, files=files)
    try:
        return _run_into(folder, scenario, seed, strategy, overwrite, progress)
    except BaseException:
        _remove_if_empty(made)
        raise


def _run_into(folder, scenario, seed, strategy, overwrite, progress):
    result = _simulate(scenario, seed, strategy, progress, f"{scenario.name} seed {seed}")
    paths = {"run": write_run(folder / RUN_FILE, result, overwrite=overwrite)}
    if result.kind == "plane":
        mosaic = result.mosaic
        paths["geotiff"] = write_geotiff(
            folder / GEOTIFF, mosaic.x, mosaic.y,
            {"elevation": mosaic.elevation, "backscatter": mosaic.backscatter},
            georeference=scenario.georeference or Georeference(),
            units={"elevation": "m", "backscatter": "dB"}, tags=MOSAIC_TAGS, overwrite=overwrite,
        )  # fmt: skip
    figures = write_figures(folder, result)
    comparison = None
    if (
        result.kind == "line"
        and strategy == "controller"
        and scenario.control.law == "paper"
        and not scenario.imaging.enabled
    ):
        # the main command's comparison: the same scenario and seed under the front law
        comparison = _simulate(
            with_shipped_front_law(scenario), seed, "controller", progress,
            f"{scenario.name} seed {seed}, the same with the front law",
        )  # fmt: skip
        figures.append(
            plot_error_comparison(
                folder / COMPARISON_FIGURE,
                {"paper's laws (7)+(8)": result, "coverage-front law": comparison},
            )
        )
    paths["figures"] = figures
    lines = REPORTS[result.kind](result, comparison)
    lines.append(f"run file: {paths['run']}")
    if "geotiff" in paths:
        lines.append(f"geotiff:  {paths['geotiff']}")
    lines += [f"figure:   {path}" for path in figures]
    return RunReport(result, comparison, paths, lines)


def _headline(result):
    scenario = result.scenario
    strategy = result.strategy
    if strategy == "controller":
        strategy += f" ({scenario.control.law})"
    return f"{scenario.name}, seed {result.seed}, {strategy}"


def _not_covered(result):
    return (
        f"NOT covered within {result.scenario.simulation.duration:g} s "
        f"(final e = {result.error[-1]:.3g})"
    )


def _line_report(result, comparison):
    if result.time_to_cover is not None:
        covered = f"covered at t = {result.time_to_cover:.2f} s"
    else:
        covered = _not_covered(result)
    if result.imaging is not None:
        imaging = result.imaging
        covered = (
            f"{covered} on the estimate after {imaging.ping_time.size} pings (profile RMSE "
            f"{imaging.profile_rmse:.3f} m); true seabed min P = "
            f"{result.true_min_coverage:.3f} C* ("
            + ("covered" if result.covered_on_true_seabed else "NOT covered on the true seabed")
            + ")"
        )
    line = f"{_headline(result)}: {covered}; dwell-time limit {result.time_lower_bound:.2f} s"
    if result.time_to_cover is not None:
        line += f" ({result.time_to_cover / result.time_lower_bound:.2f}x)"
    if np.isfinite(result.min_separation) and result.time[-1] > SEPARATION_AFTER:
        line += f"; least separation after {SEPARATION_AFTER:g} s {result.min_separation:.3g} m"
    elif np.isfinite(result.min_separation):  # shorter than the settling time
        line += f"; least separation at the end {result.min_separation:.3g} m"
    lines = [line + f"; wall time {result.wall_time:.1f} s"]
    if comparison is not None:
        front = comparison.time_to_cover
        front = f"{front:.2f} s" if front is not None else "never"
        lines.append(f"the same with the front law (as paper_efficient.toml): covered at {front}")
    return lines


def _planar_report(result, comparison):
    scenario, t, bound = result.scenario, result.time_to_cover, result.time_lower_bound
    covered = f"covered at t = {t:.1f} s" if t is not None else _not_covered(result)
    if math.isfinite(bound):
        covered += f"; dual dwell-time bound {bound:.1f} s"
        covered += f" ({t / bound:.2f}x)" if t is not None else ""
    separation = (
        f"least separation {result.min_separation:.2f} m (d_min "
        f"{scenario.fleet.min_separation:g} m)"
        if np.isfinite(result.min_separation)
        else "one vehicle"
    )
    lines = [
        f"{_headline(result)}: {covered}; true seabed min P = {result.true_min_coverage:.3f} C* "
        f"(C* = {result.c_star:g}, full sensor model on the recorded tracks, "
        f"{result.check.description()}); {separation}; depth RMSE {result.depth_rmse:.3f} m "
        f"over {100 * result.cells_filled:.1f} % of cells from {result.n_pings} pings; wall "
        f"time {result.wall_time:.1f} s"
    ]
    if scenario.unplaced:
        lines.append(f"note: x, y are {scenario.frame}")
    return lines


REPORTS = {"line": _line_report, "plane": _planar_report}
"""The mission kind -> its report's lines."""
