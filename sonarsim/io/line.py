"""Line run files: one HDF5 file per line mission (h5py), netCDF-4 style.

Layout version 1 (named dimensions are HDF5 dimension scales, every dataset has a ``units``
attribute); the root attributes and /scenario are every run file's (sonarsim.io.header), plus
energy_bound (s):

/time (time)                           s
/vehicle (vehicle)                     index
/x (x)                                 m, seabed points' horizontal position
/snapshot_time (snapshot_time)         s
/error (time)                          normalised e(t)
/positions, /controls, /modes, /targets (time, vehicle)
/seabed_z (x)                          m
/coverage (x)                          P at the final time
/coverage_snapshots (snapshot_time, x) P at snapshot_time
/imaging            only with imaging in the loop; attrs: profile_rmse (m)
    sounding_x, sounding_z (sounding) m; ping_time (ping) s, ping_vehicle, ping_position (ping) m;
    beam (beam) rad, the steering angles; ping_range (ping, beam) m, ping_strength (ping, beam):
    the triplets (theta, R*, s*);
    profile_edges (cell_edge) m; profile_x, profile_z, profile_spread (cell) m, profile_count;
    true_coverage (x); mosaic (mosaic_z, mosaic_x) with mosaic_x, mosaic_z in m;
    with [imaging] store_envelopes: envelopes (ping, beam, range), float32, chunked one ping
    per chunk and gzip-compressed, with range (range) in m. Raw element signals are not
    stored: a run is reproducible from its stored scenario and seed.
"""

import math

import numpy as np

from dyncov import CoverageHistory
from sonarsim.errors import RunFileError, ScenarioError
from sonarsim.io.hdf5 import write_variables
from sonarsim.io.header import read_core, write_header
from sonarsim.io.imaging import read_imaging, write_imaging
from sonarsim.missions.result import HISTORY_FIELDS, LineMissionResult
from sonarsim.scenario.line import parse_line_scenario

# name in file -> (LineMissionResult field, dimensions, units, description); a variable named
# after its one dimension is that dimension's scale (sonarsim.io.hdf5)
VARIABLES = {
    "time": ("time", ("time",), "s", "simulated time"),
    "vehicle": (None, ("vehicle",), "1", "vehicle index"),
    "x": ("domain_x", ("x",), "m", "horizontal position of the seabed points"),
    "snapshot_time": ("snapshot_time", ("snapshot_time",), "s", "time of coverage snapshots"),
    "error": ("error", ("time",), "1", "coverage error e(t) normalised by (C*)^n l"),
    "positions": ("positions", ("time", "vehicle"), "m", "vehicle position on the line"),
    "controls": ("controls", ("time", "vehicle"), "m s-1", "velocity command applied"),
    "modes": ("modes", ("time", "vehicle"), "1", "control mode (dyncov.Mode)"),
    "targets": ("targets", ("time", "vehicle"), "1", "perturbation target index, -1 if none"),
    "seabed_z": ("domain_z", ("x",), "m", "seabed elevation"),
    "coverage": ("coverage", ("x",), "1", "effective coverage P at the final time"),
    "coverage_snapshots": (
        "snapshots",
        ("snapshot_time", "x"),
        "1",
        "effective coverage P at snapshot_time",
    ),
}


def _write(handle, result):
    """Write a LineMissionResult into an open h5py file."""
    write_header(handle, result, result.scenario.to_toml())
    handle.attrs["energy_bound"] = result.energy_bound
    n_vehicles = result.positions.shape[1]
    write_variables(
        handle,
        {
            name: (
                np.arange(n_vehicles) if field is None else getattr(result, field),
                dims,
                units,
                description,
            )
            for name, (field, dims, units, description) in VARIABLES.items()
        },
    )
    if result.imaging is not None:
        write_imaging(handle, result.imaging)


def _read(handle, path):
    """The LineMissionResult of an open line run file (its header already checked)."""
    missing = [name for name in VARIABLES if name not in handle]
    if missing:
        raise RunFileError(f"{path}: damaged run file, missing {', '.join(missing)}")
    try:
        scenario = parse_line_scenario(str(handle["scenario"].attrs["toml"]), accept_renamed=True)
    except ScenarioError as exc:
        raise RunFileError(f"{path}: the stored scenario is invalid: {exc}") from None
    fields = {field: handle[name][()] for name, (field, *_) in VARIABLES.items() if field}
    core, time_to_cover = read_core(handle)
    series = {name: fields.pop(name) for name in HISTORY_FIELDS if name in fields}
    return LineMissionResult(
        scenario=scenario,
        history=CoverageHistory(**series, time_to_cover=time_to_cover),
        energy_bound=float(handle.attrs.get("energy_bound", math.nan)),
        imaging=read_imaging(handle["imaging"]) if "imaging" in handle else None,
        **core,
        **fields,
    )
