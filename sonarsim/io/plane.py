"""Planar run files: one HDF5 file per planar mission (h5py, netCDF-4 style, so that
``xarray.open_dataset(path, engine="h5netcdf")`` opens it).

Layout version 2. The root attributes and /scenario are every run file's (sonarsim.io.header),
plus collision_distance (m: d_min, the scenario's fleet.min_separation), time_step (s),
depth_rmse (m), n_pings, true_coverage_points (which points the full model checked, in words),
and the georeference of the local frame: origin_easting, origin_northing (m, in crs) and crs
(WKT or EPSG text, "" for a local frame), so that the file alone places the survey on a map,
frame (where the local (x, y) lie, in words: says so when a bathymetry file had no CRS), and
geotransform (GDAL's six numbers of the seabed grid, north-up, in map metres).

/x (x), /y (y)        m, the seabed grid;  /seabed_z (y, x) m
/time (time)          s;  /vehicle (vehicle);  /axis (axis) 0 = x, 1 = y
/error (time);  /separation (time) m;  /positions, /controls (time, vehicle, axis) m, m s-1
/modes, /targets (time, vehicle): dyncov.Mode, and the target grid index or -1
/headings (time, vehicle) rad: psi during step k (from time[k] to time[k+1]) is the direction
                      of the velocity of step k - 1 (the heading is state, updated after
                      each step; row 0 is the initial heading)
/coverage (y, x)      P at the end, as the controller credited it (its windowed sensor)
/coverage_snapshots (snapshot_time, y, x), /snapshot_time (snapshot_time) s
/true_coverage (y, x) P of the full sensor model from the recorded tracks (NaN where not
                      checked: attribute true_coverage_points)
/cell_x (cell_x), /cell_y (cell_y)  m;  /elevation_estimate, /sounding_count,
                      /elevation_spread (cell_y, cell_x): the gridded soundings (z up)
/mosaic_x, /mosaic_y  m;  /mosaic_elevation (m, z up), /mosaic_backscatter (dB)
                      (mosaic_y, mosaic_x)
"""

import tomllib

import numpy as np

from dyncov import CoverageHistory, SurfaceDomain
from sonarsim.coverage.check import CoverageCheck
from sonarsim.errors import RunFileError, ScenarioError
from sonarsim.io.hdf5 import write_variables
from sonarsim.io.header import read_core, write_header
from sonarsim.missions.result import PlanarMissionResult
from sonarsim.products.swath import GriddedDepth, MosaicImages
from sonarsim.scenario.plane import parse_planar_scenario
from sonarsim.seabed.bathymetry import Georeference

SERIES = {
    # name in file -> (CoverageHistory field, dimensions, units, description)
    "time": ("time", ("time",), "s", "time"),
    "snapshot_time": ("snapshot_time", ("snapshot_time",), "s", "snapshot times"),
    "error": ("error", ("time",), "1", "normalised coverage error e(t)"),
    "separation": ("separation", ("time",), "m", "least pairwise distance"),
    "positions": ("positions", ("time", "vehicle", "axis"), "m", "vehicle positions"),
    "controls": ("controls", ("time", "vehicle", "axis"), "m s-1", "velocity command applied"),
    "modes": ("modes", ("time", "vehicle"), "1", "control mode (dyncov.Mode)"),
    "targets": ("targets", ("time", "vehicle"), "1", "target grid index, -1 if none"),
    "headings": ("headings", ("time", "vehicle"), "rad", "headings from the x axis"),
}


def _write(handle, result):
    """Write a PlanarMissionResult into an open h5py file."""
    scenario, surface, history = result.scenario, result.surface, result.history
    write_header(handle, result, scenario.text)
    georeference = scenario.georeference or Georeference()
    attrs = handle.attrs
    attrs["collision_distance"] = float(scenario.fleet.min_separation)
    attrs["time_step"] = float(scenario.simulation.time_step)
    attrs["depth_rmse"] = float(result.depth_rmse)
    attrs["n_pings"] = int(result.n_pings)
    attrs["true_coverage_points"] = result.check.description()
    attrs["origin_easting"], attrs["origin_northing"] = map(float, georeference.origin)
    attrs["crs"] = georeference.crs or ""
    attrs["frame"] = scenario.frame
    attrs["geotransform"] = _geotransform(surface, georeference)
    shape = surface.shape
    n_vehicles = history.positions.shape[1]
    variables = {
        "x": (surface.x, ("x",), "m", "seabed grid, x"),
        "y": (surface.y, ("y",), "m", "seabed grid, y"),
        "vehicle": (np.arange(n_vehicles), ("vehicle",), "1", "vehicle index"),
        "axis": (np.arange(2), ("axis",), "1", "0: x, 1: y"),
        "seabed_z": (surface.z, ("y", "x"), "m", "seabed elevation (z up)"),
    }
    for name, (field, dims, units, description) in SERIES.items():
        variables[name] = (getattr(history, field), dims, units, description)
    gridded, mosaic = result.gridded, result.mosaic
    variables.update(
        coverage=(
            history.coverage.reshape(shape), ("y", "x"), "1",
            "coverage P at the end, as the controller credited it (its sensor)",
        ),
        coverage_snapshots=(
            history.snapshots.reshape((-1,) + shape), ("snapshot_time", "y", "x"), "1",
            "coverage P at snapshot_time",
        ),
        true_coverage=(
            result.check.coverage.reshape(shape), ("y", "x"), "1",
            "coverage P of the full sensor model from the recorded tracks",
        ),
        cell_x=(gridded.x, ("cell_x",), "m", "depth cells, x"),
        cell_y=(gridded.y, ("cell_y",), "m", "depth cells, y"),
        elevation_estimate=(gridded.z, ("cell_y", "cell_x"), "m", "mean sounding z per cell"),
        sounding_count=(gridded.count, ("cell_y", "cell_x"), "1", "soundings per cell"),
        elevation_spread=(gridded.spread, ("cell_y", "cell_x"), "m", "soundings' z std"),
        mosaic_x=(mosaic.x, ("mosaic_x",), "m", "mosaic pixels, x"),
        mosaic_y=(mosaic.y, ("mosaic_y",), "m", "mosaic pixels, y"),
        mosaic_elevation=(
            mosaic.elevation, ("mosaic_y", "mosaic_x"), "m", "elevation mosaic, z up"
        ),
        mosaic_backscatter=(
            mosaic.backscatter, ("mosaic_y", "mosaic_x"), "dB", "backscatter mosaic"
        ),
    )  # fmt: skip
    write_variables(handle, variables)


def _geotransform(surface, georeference):
    """GDAL's geotransform of the seabed grid in map coordinates (north-up, as the GeoTIFF
    mosaic): west edge, pixel width, 0, north edge, 0, -pixel height, m."""
    east, north = (float(v) for v in georeference.origin)
    dx = float((surface.x[-1] - surface.x[0]) / (surface.x.size - 1))
    dy = float((surface.y[-1] - surface.y[0]) / max(surface.y.size - 1, 1))
    west = east + float(surface.x[0]) - dx / 2
    top = north + float(surface.y[-1]) + dy / 2
    return np.array([west, dx, 0.0, top, 0.0, -dy])


def _read(handle, path):
    """The PlanarMissionResult of an open planar run file (its header already checked)."""
    names = set(SERIES) | {"x", "y", "seabed_z", "coverage", "coverage_snapshots",
                           "true_coverage", "elevation_estimate", "mosaic_elevation"}  # fmt: skip
    missing = sorted(name for name in names if name not in handle)
    if missing:
        raise RunFileError(f"{path}: damaged run file, missing {', '.join(missing)}")
    data = {name: handle[name][()] for name in handle if name != "scenario"}
    attrs = handle.attrs
    surface = SurfaceDomain(data["x"], data["y"], data["seabed_z"])
    crs = str(attrs.get("crs", ""))
    georeference = Georeference(
        (float(attrs["origin_easting"]), float(attrs["origin_northing"])), crs or None
    )
    text = str(handle["scenario"].attrs["toml"])
    try:
        scenario = parse_planar_scenario(
            tomllib.loads(text), name=str(handle["scenario"].attrs.get("name", "scenario")),
            text=text, surface=(surface, georeference),
        )  # fmt: skip
    except (ScenarioError, tomllib.TOMLDecodeError) as exc:
        raise RunFileError(f"{path}: the stored scenario is invalid: {exc}") from None
    core, time_to_cover = read_core(handle)
    series = {field: data[name] for name, (field, *_) in SERIES.items()}
    history = CoverageHistory(
        coverage=data["coverage"].ravel(),
        snapshots=data["coverage_snapshots"].reshape(data["coverage_snapshots"].shape[0], -1),
        time_to_cover=time_to_cover,
        **series,
    )
    true_coverage = data["true_coverage"].ravel()
    checked = np.flatnonzero(np.isfinite(true_coverage))
    return PlanarMissionResult(
        scenario=scenario,
        history=history,
        surface=surface,
        check=CoverageCheck(checked, true_coverage, checked.size == true_coverage.size),
        gridded=GriddedDepth(
            data["cell_x"],
            data["cell_y"],
            data["elevation_estimate"],
            data["sounding_count"],
            data["elevation_spread"],
        ),  # fmt: skip
        mosaic=MosaicImages(
            data["mosaic_x"],
            data["mosaic_y"],
            data["mosaic_elevation"],
            data["mosaic_backscatter"],
        ),  # fmt: skip
        n_pings=int(attrs["n_pings"]),
        depth_rmse=float(attrs["depth_rmse"]),
        **core,
    )
