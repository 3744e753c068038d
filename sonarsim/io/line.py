"""Run files: one HDF5 file per mission (h5py), written atomically.

Layout version 1 (netCDF-4 style: named dimensions are HDF5 dimension scales, every dataset
has a ``units`` attribute):

/                   attrs: format = "sonarsim-run", layout_version, sonarsim_version (and
                    numpy, numba, scipy, h5py, python versions; machine; kernel_layout,
                    cpu, cpu_features: see sonarsim.io.provenance), seed,
                    strategy, time_to_cover (s, NaN if never), time_lower_bound (s,
                    the dwell-time limit), energy_bound (s), min_separation (m),
                    true_min_coverage (min P / C* on the true seabed), covered_on_true_seabed,
                    wall_time (s), created (UTC, ISO 8601)
/scenario           attrs: toml (the scenario as TOML text: what read_run trusts, C* included)
                    and one attribute per key ("seabed.slope", ...), a mirror for browsing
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
    stored: a run is reproducible from its stored scenario and seed, bit for bit on a machine
    with the same kernel_layout and cpu_features, to rounding (1e-12) elsewhere.

Files are written to a temporary name in the target folder and renamed, so an interrupted
write never leaves a partial file under the final name.
"""

import dataclasses
import math
import platform
from datetime import UTC, datetime
from pathlib import Path

import h5py
import numpy as np

from dyncov import CoverageHistory
from sonarsim.errors import ScenarioError, SonarsimInputError
from sonarsim.io.atomic import write_atomically
from sonarsim.io.hdf5 import write_variables
from sonarsim.io.imaging import read_imaging, write_imaging
from sonarsim.io.provenance import cpu_description, kernel_layout
from sonarsim.missions.line import HISTORY_FIELDS, MissionResult
from sonarsim.scenario.line import parse_line_scenario

FORMAT = "sonarsim-run"
LAYOUT_VERSION = 1

# name in file -> (MissionResult field, dimensions, units, description); a variable named
# after its one dimension is that dimension's scale (hdf5_variables)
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


class RunFileError(SonarsimInputError):
    """A file is not a sonarsim run, has an unknown layout version, or is damaged."""


def _scenario_attributes(scenario):
    attrs = {}
    for table in ("seabed", "fleet", "sensor", "control", "simulation", "imaging"):
        for key, value in dataclasses.asdict(getattr(scenario, table)).items():
            if value is not None:
                attrs[f"{table}.{key}"] = np.asarray(value) if isinstance(value, tuple) else value
    return attrs


def _version(package):
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version(package)
    except PackageNotFoundError:
        return "unknown"


def _write(handle, result):
    handle.attrs["format"] = FORMAT
    handle.attrs["layout_version"] = LAYOUT_VERSION
    from sonarsim._version import __version__

    handle.attrs["sonarsim_version"] = __version__
    for package in ("numpy", "numba", "scipy", "h5py"):
        handle.attrs[f"{package}_version"] = _version(package)
    handle.attrs["python_version"] = platform.python_version()
    handle.attrs["machine"] = platform.platform()
    handle.attrs["kernel_layout"] = kernel_layout()
    handle.attrs["cpu"], handle.attrs["cpu_features"] = cpu_description()
    handle.attrs["seed"] = result.seed
    handle.attrs["strategy"] = result.strategy
    handle.attrs["time_to_cover"] = (
        math.nan if result.time_to_cover is None else result.time_to_cover
    )
    handle.attrs["time_lower_bound"] = result.time_lower_bound
    handle.attrs["energy_bound"] = result.energy_bound
    handle.attrs["min_separation"] = result.min_separation
    handle.attrs["true_min_coverage"] = result.true_min_coverage
    handle.attrs["covered_on_true_seabed"] = result.covered_on_true_seabed
    handle.attrs["wall_time"] = result.wall_time
    handle.attrs["created"] = datetime.now(UTC).isoformat(timespec="seconds")
    group = handle.create_group("scenario")
    group.attrs["toml"] = result.scenario.to_toml()
    for key, value in _scenario_attributes(result.scenario).items():
        group.attrs[key] = value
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


def write_run(path, result, *, overwrite=False):
    """Write ``result`` to ``path`` (HDF5), atomically.

    Parameters
    ----------
    path : str or Path
    result : MissionResult
    overwrite : bool, replace an existing file (otherwise an existing file raises)

    Returns
    -------
    Path of the written file.
    """
    if not isinstance(result, MissionResult):
        raise SonarsimInputError(f"result must be a MissionResult, got {type(result).__name__}")

    def write(temporary):
        with h5py.File(temporary, "w") as handle:
            _write(handle, result)

    return write_atomically(
        path, write, overwrite=overwrite, hint="pass overwrite=True (--overwrite)"
    )


def read_run(path):
    """Read a run file written by :func:`write_run`.

    Returns
    -------
    MissionResult

    Raises
    ------
    RunFileError
        Missing, not HDF5, not a sonarsim run, unknown layout version, or damaged.
    """
    path = Path(path)
    if not path.is_file():
        raise RunFileError(f"{path}: no such file")
    try:
        if not h5py.is_hdf5(path):
            raise RunFileError(f"{path}: not an HDF5 file")
        with h5py.File(path, "r") as handle:
            return _read(handle, path)
    except RunFileError:
        raise
    except (OSError, KeyError, ValueError, TypeError) as exc:
        raise RunFileError(f"{path}: damaged or truncated run file ({exc})") from None


open_run = read_run
"""``sonarsim.open_run(path)``: the name the data-set tools use for :func:`read_run`."""


def _read(handle, path):
    if handle.attrs.get("format") != FORMAT:
        raise RunFileError(f"{path}: not a sonarsim run file (no format = {FORMAT!r})")
    version = int(handle.attrs.get("layout_version", -1))
    if version != LAYOUT_VERSION:
        raise RunFileError(
            f"{path}: layout version {version} is not supported (this sonarsim reads "
            f"version {LAYOUT_VERSION})"
        )
    missing = [name for name in VARIABLES if name not in handle]
    if missing or "scenario" not in handle:
        raise RunFileError(
            f"{path}: damaged run file, missing {', '.join(missing or ['scenario'])}"
        )
    try:
        scenario = parse_line_scenario(str(handle["scenario"].attrs["toml"]), accept_renamed=True)
    except ScenarioError as exc:
        raise RunFileError(f"{path}: the stored scenario is invalid: {exc}") from None
    fields = {field: handle[name][()] for name, (field, *_) in VARIABLES.items() if field}
    time_to_cover = float(handle.attrs["time_to_cover"])
    series = {name: fields.pop(name) for name in HISTORY_FIELDS if name in fields}
    history = CoverageHistory(
        **series, time_to_cover=None if math.isnan(time_to_cover) else time_to_cover
    )
    return MissionResult(
        scenario=scenario,
        seed=int(handle.attrs["seed"]),
        strategy=str(handle.attrs["strategy"]),
        history=history,
        time_lower_bound=float(handle.attrs["time_lower_bound"]),
        energy_bound=float(handle.attrs.get("energy_bound", math.nan)),
        min_separation=float(handle.attrs.get("min_separation", math.nan)),
        wall_time=float(handle.attrs["wall_time"]),
        imaging=read_imaging(handle["imaging"]) if "imaging" in handle else None,
        **fields,
    )
