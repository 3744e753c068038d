"""Planar run files: one HDF5 file per mission on the plane (h5py, netCDF-4 style, so that
``xarray.open_dataset(path, engine="h5netcdf")`` opens it), written atomically.

/                     attrs: format = "sonarsim-planar-run", layout_version, sonarsim_version,
                      strategy, time_to_cover (s, NaN if never), time_lower_bound (s),
                      true_min_coverage (min P / C* from the recorded tracks), c_star,
                      collision_distance (m: d_min, the scenario's fleet.min_separation),
                      min_separation (m: the least pairwise distance observed), created, and
                      any extra attributes given (run_planar_survey's: time_step (s),
                      depth_rmse (m), n_pings, seed, true_coverage_points, scenario)
/x (x), /y (y)        m, the seabed grid;  /seabed_z (y, x) m
/time (time)          s;  /vehicle (vehicle);  /axis (axis) 0 = x, 1 = y
/error (time);  /separation (time) m;  /positions (time, vehicle, axis) m
/headings (time, vehicle) rad: psi during step k (from time[k] to time[k+1]) is the direction
                      of the velocity of step k - 1 (the heading is state, updated after
                      each step; row 0 is the initial heading)
/coverage (y, x)      P at the end
/coverage_snapshots (snapshot_time, y, x), /snapshot_time (snapshot_time) s
products, when given:
/true_coverage (y, x) P of the full sensor model from the recorded tracks, when given
                      (NaN where not checked: attribute true_coverage_points)
                      (/coverage is the controller's, on the sensor it used)
/cell_x (cell_x), /cell_y (cell_y)  m;  /elevation_estimate, /sounding_count,
                      /elevation_spread (cell_y, cell_x): the gridded soundings
                      (swath_products.GriddedDepth; z up)
/mosaic_x, /mosaic_y  m;  /mosaic_elevation (m, z up), /mosaic_backscatter (dB)
                      (mosaic_y, mosaic_x)
"""

import math
from datetime import UTC, datetime
from pathlib import Path

import h5py
import numpy as np

from sonarsim.errors import SonarsimInputError
from sonarsim.io.atomic import write_atomically
from sonarsim.io.hdf5 import write_variables

FORMAT = "sonarsim-planar-run"
LAYOUT_VERSION = 1


class PlanarRunFileError(SonarsimInputError):
    """A file that is not a readable planar run file."""


def write_planar_run(
    path, surface, history, *, c_star, strategy, time_lower_bound=math.nan,
    true_min_coverage=math.nan, collision_distance=math.nan, gridded=None, mosaic=None,
    true_coverage=None, attributes=None, overwrite=False,
):  # fmt: skip
    """Write a planar mission (dyncov.CoverageHistory on a SurfaceDomain) and its products.

    Parameters
    ----------
    path : str or Path
    surface : dyncov.SurfaceDomain; history : dyncov.CoverageHistory (planar: headings set)
    c_star : float; strategy : str; time_lower_bound, true_min_coverage,
        collision_distance : float
    gridded : swath_products.GriddedDepth or None; mosaic : swath_products.SwathMosaic or None
    true_coverage : ndarray (M,) or None, the full model's P from the tracks
    attributes : dict of extra root attributes, or None
    overwrite : bool, replace an existing file (otherwise it raises)

    Returns
    -------
    Path
    """
    if history.headings is None or np.ndim(history.positions) != 3:
        raise SonarsimInputError("history must be a planar mission (positions (T, N, 2))")
    if history.coverage.shape != (surface.size,):
        raise SonarsimInputError("history's coverage does not match the surface's grid")
    summary = (c_star, strategy, time_lower_bound, true_min_coverage, collision_distance)

    def write(temporary):
        with h5py.File(temporary, "w") as handle:
            _write(handle, surface, history, *summary, gridded, mosaic, attributes or {},
                   true_coverage)  # fmt: skip

    return write_atomically(path, write, overwrite=overwrite)


def _write(handle, surface, history, c_star, strategy, bound, true_min, distance, gridded,
           mosaic, attributes, true_coverage):  # fmt: skip
    from sonarsim._version import __version__

    attrs = handle.attrs
    attrs["format"] = FORMAT
    attrs["layout_version"] = LAYOUT_VERSION
    attrs["sonarsim_version"] = __version__
    attrs["strategy"] = str(strategy)
    attrs["time_to_cover"] = math.nan if history.time_to_cover is None else history.time_to_cover
    attrs["time_lower_bound"] = float(bound)
    attrs["true_min_coverage"] = float(true_min)
    attrs["c_star"] = float(c_star)
    attrs["collision_distance"] = float(distance)
    attrs["min_separation"] = float(np.min(history.separation))
    attrs["created"] = datetime.now(UTC).isoformat(timespec="seconds")
    for key, value in attributes.items():
        attrs[str(key)] = value
    shape = surface.shape
    n_vehicles = history.positions.shape[1]
    variables = {
        "x": (surface.x, ("x",), "m", "seabed grid, x"),
        "y": (surface.y, ("y",), "m", "seabed grid, y"),
        "time": (history.time, ("time",), "s", "time"),
        "vehicle": (np.arange(n_vehicles), ("vehicle",), "1", "vehicle index"),
        "axis": (np.arange(2), ("axis",), "1", "0: x, 1: y"),
        "snapshot_time": (history.snapshot_time, ("snapshot_time",), "s", "snapshot times"),
        "seabed_z": (surface.z, ("y", "x"), "m", "seabed elevation (z up)"),
        "error": (history.error, ("time",), "1", "normalised coverage error e(t)"),
        "separation": (history.separation, ("time",), "m", "least pairwise distance"),
        "positions": (history.positions, ("time", "vehicle", "axis"), "m", "vehicle positions"),
        "headings": (history.headings, ("time", "vehicle"), "rad", "headings from the x axis"),
        "coverage": (
            history.coverage.reshape(shape),
            ("y", "x"),
            "1",
            "coverage P at the end, as the controller credited it (its sensor)",
        ),  # fmt: skip
        "coverage_snapshots": (
            history.snapshots.reshape((-1,) + shape),
            ("snapshot_time", "y", "x"),
            "1",
            "coverage P at snapshot_time",
        ),
    }
    if true_coverage is not None:
        variables["true_coverage"] = (
            np.asarray(true_coverage).reshape(shape), ("y", "x"), "1",
            "coverage P of the full sensor model from the recorded tracks",
        )  # fmt: skip
    if gridded is not None:
        variables.update(
            cell_x=(gridded.x, ("cell_x",), "m", "depth cells, x"),
            cell_y=(gridded.y, ("cell_y",), "m", "depth cells, y"),
            elevation_estimate=(gridded.z, ("cell_y", "cell_x"), "m", "mean sounding z per cell"),
            sounding_count=(gridded.count, ("cell_y", "cell_x"), "1", "soundings per cell"),
            elevation_spread=(gridded.spread, ("cell_y", "cell_x"), "m", "soundings' z std"),
        )
    if mosaic is not None:
        variables.update(
            mosaic_x=(mosaic.x, ("mosaic_x",), "m", "mosaic pixels, x"),
            mosaic_y=(mosaic.y, ("mosaic_y",), "m", "mosaic pixels, y"),
            mosaic_elevation=(
                mosaic.image("elevation"),
                ("mosaic_y", "mosaic_x"),
                "m",
                "elevation mosaic, z up",
            ),
            mosaic_backscatter=(
                mosaic.image("backscatter"),
                ("mosaic_y", "mosaic_x"),
                "dB",
                "backscatter mosaic",
            ),
        )
    write_variables(handle, variables)


def read_planar_run(path):
    """The root attributes and every variable of a planar run file, as (dict, dict of
    ndarray). Raises PlanarRunFileError for anything that is not one."""
    path = Path(path)
    if not path.is_file():
        raise PlanarRunFileError(f"{path}: no such file")
    if not h5py.is_hdf5(path):
        raise PlanarRunFileError(f"{path}: not an HDF5 file")
    try:
        with h5py.File(path, "r") as handle:
            if handle.attrs.get("format") != FORMAT:
                raise PlanarRunFileError(f"{path}: not a planar run file (no format = {FORMAT!r})")
            if handle.attrs.get("layout_version") != LAYOUT_VERSION:
                raise PlanarRunFileError(f"{path}: unknown layout_version")
            attrs = dict(handle.attrs)
            data = {name: handle[name][()] for name in handle}
    except PlanarRunFileError:
        raise
    except (OSError, KeyError, ValueError, TypeError) as exc:
        raise PlanarRunFileError(f"{path}: damaged or truncated planar run file ({exc})") from None
    return attrs, data
