"""A sweep's index.h5 (the table of runs over a named ``run`` dimension, with external links
to the run files) and ``open_sweep``, every run of a sweep as one xarray data set."""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Protocol

import h5py
import numpy as np

from sonarsim.errors import RunFileError

if TYPE_CHECKING:
    import xarray


class IndexedRun(Protocol):
    """One planned run as the index records it (a sonarsim.sweep.PlannedRun).

    Attributes
    ----------
    run_id : str
        The run's id (a hash of its scenario, seed and strategy).
    file_name : str
        Its run file's name in the sweep's folder.
    seed : int
        Its seed.
    strategy : str
        Its strategy.
    parameters : dict
        The swept keys' values of this run ("table.key" -> value).
    """

    run_id: str
    file_name: str
    seed: int
    strategy: str
    parameters: dict


class IndexedSweep(Protocol):
    """A sweep as the index records it (a sonarsim.sweep.SweepSpec).

    Attributes
    ----------
    name : str
        The sweep's name.
    runs : tuple of IndexedRun
        Every planned run.
    grid_keys : tuple of str
        The swept keys ("table.key").
    """

    name: str
    runs: tuple
    grid_keys: tuple


INDEX_FILE = "index.h5"
SUMMARY_UNITS = {
    "time_to_cover": "s",
    "time_lower_bound": "s",
    "cover_over_limit": "1",
    "energy_bound": "s",
    "min_separation": "m",
    "true_min_coverage": "1",
    "covered_on_true_seabed": "1",
    "profile_rmse": "m",
    "depth_rmse": "m",
    "wall_time": "s",
}
"""The outcomes of every run the index keeps, with their units (cover_over_limit: time to
cover / the dwell-time limit; true_min_coverage: least P / C* on the true seabed; profile_rmse:
a line run's imaged profile, depth_rmse: a planar run's gridded estimate, each NaN for the other
kind)."""


INDEX_LAYOUT_VERSION = 2
"""1: the table in the group /table; 2: the table at the root over a named ``run``
dimension (a dimension scale of run ids), so xarray opens it as a data set."""


def write_index(
    folder: Path, spec: IndexedSweep, summaries: Mapping[str, Mapping[str, float]]
) -> Path:
    """index.h5: the table of parameters and outcomes over a ``run`` dimension, and external
    links to the runs (/runs/<id>).

    Parameters
    ----------
    folder : Path
        The sweep's output folder (holding the run files); the index is written into it,
        to a temporary name and renamed.
    spec : IndexedSweep
        The sweep (a SweepSpec): its name, its planned runs and its grid's keys.
    summaries : mapping of str to mapping
        Run id -> the run's outcomes by SUMMARY_UNITS name (in their units; an absent one is
        stored as NaN).

    Returns
    -------
    Path
        The index file, ``folder / INDEX_FILE``.
    """
    index = folder / INDEX_FILE
    temporary = folder / f".{INDEX_FILE}.{os.getpid()}.part"
    runs = spec.runs
    text = h5py.string_dtype()
    with h5py.File(temporary, "w") as handle:
        handle.attrs["format"] = "sonarsim-sweep"
        handle.attrs["layout_version"] = INDEX_LAYOUT_VERSION
        handle.attrs["name"] = spec.name
        handle["run"] = np.array([r.run_id for r in runs], dtype=text)
        handle["run"].make_scale("run")
        handle["run"].attrs["long_name"] = "run id (hash of scenario, seed and strategy)"
        columns = {
            "file": np.array([r.file_name for r in runs], dtype=text),
            "seed": np.array([r.seed for r in runs]),
            "strategy": np.array([r.strategy for r in runs], dtype=text),
        }
        for key in spec.grid_keys:
            values = [r.parameters[key] for r in runs]
            if all(isinstance(v, str) for v in values):
                columns[key] = np.array(values, dtype=text)
            elif all(isinstance(v, (int, np.integer)) and not isinstance(v, bool) for v in values):
                columns[key] = np.array(values, dtype=np.int64)
            else:
                columns[key] = np.array(values, dtype=np.float64)
        for column in SUMMARY_UNITS:
            values = [summaries[r.run_id].get(column, np.nan) for r in runs]
            columns[column] = np.array(values, dtype=float)
        columns["covered_on_true_seabed"] = columns["covered_on_true_seabed"] == 1.0
        units = SUMMARY_UNITS
        for name, values in columns.items():
            handle[name] = values
            handle[name].dims[0].attach_scale(handle["run"])
            if name in units:
                handle[name].attrs["units"] = units[name]
        links = handle.create_group("runs")
        for run in runs:
            links[run.run_id] = h5py.ExternalLink(run.file_name, "/")
    os.replace(temporary, index)
    return index


def read_index(path: str | os.PathLike) -> dict[str, np.ndarray]:
    """The table of a sweep's index file, as a dict of column name -> ndarray (``run``: the
    run ids).

    Parameters
    ----------
    path : str or os.PathLike
        The index file, or a sweep's folder (its index.h5 is read).

    Returns
    -------
    dict of str to ndarray
        Column name -> its values along ``run`` (file, seed, strategy, every swept key, and
        the outcomes of SUMMARY_UNITS, in their units).

    Raises
    ------
    RunFileError
        Missing, unreadable, not a sonarsim sweep index, or of an unknown layout.
    """
    return _read_index(path)[0]


def _read_index(path):
    """(the table as read_index gives it, the sweep's name), from one read of the file."""

    path = Path(path)
    if path.is_dir():  # a sweep's folder, as open_sweep takes
        path = path / INDEX_FILE
    if not path.is_file():
        raise RunFileError(f"{path}: no such file (a sweep's folder or its {INDEX_FILE})")
    try:
        with h5py.File(path, "r") as handle:
            if handle.attrs.get("format") != "sonarsim-sweep":
                raise RunFileError(f"{path}: not a sonarsim sweep index")
            version = int(handle.attrs.get("layout_version", 1))
            if version not in (1, INDEX_LAYOUT_VERSION):
                raise RunFileError(f"{path}: sweep index layout {version} is not known here")
            group = handle["table"] if version == 1 else handle
            table = {
                name: (column.asstr()[()] if column.dtype.kind == "O" else column[()])
                for name, column in group.items()
                if isinstance(column, h5py.Dataset)
            }
            return table, str(handle.attrs.get("name", ""))
    except OSError as exc:
        raise RunFileError(f"{path}: cannot read the sweep index ({exc})") from None


def open_sweep(folder: str | os.PathLike) -> xarray.Dataset:
    """Every run of a sweep as one xarray.Dataset with a ``run`` dimension.

    Parameters
    ----------
    folder : str or os.PathLike
        The sweep's output folder (holding index.h5 and the run files).

    Returns
    -------
    xarray.Dataset
        Along ``run``: the index's columns (file, seed, strategy, every swept key, and the
        outcomes of SUMMARY_UNITS: time_to_cover, time_lower_bound, cover_over_limit,
        min_separation, true_min_coverage, ...) and each run file's variables (error,
        positions, coverage, ...). Runs that differ in length (a run stops when e = 0) or in
        fleet size are aligned on their coordinates and padded with NaN (an outer join), so
        ``ds.error.sel(run=...)`` is one run and ``ds.time_to_cover`` compares them all.

    Raises
    ------
    RunFileError
        The folder holds no index.h5, the index cannot be read, or a run file cannot be
        opened.
    """
    import xarray as xr  # deferred: import cost (xarray, about 0.5 s)

    folder = Path(folder)
    index_path = folder / INDEX_FILE
    if not index_path.is_file():
        raise RunFileError(f"{folder}: no {INDEX_FILE}; is this a sweep's output folder?")
    table, sweep_name = _read_index(index_path)
    runs = []
    for run_id, file_name in zip(table["run"], table["file"], strict=True):
        path = folder / file_name
        try:
            with xr.open_dataset(path, engine="h5netcdf") as data:
                runs.append(data.load())
        except (OSError, ValueError) as exc:
            raise RunFileError(f"{path}: cannot open run {run_id} ({exc})") from None
    # the runs' own attributes (seed, time_to_cover, ...) are columns along run, not attributes
    combined = xr.concat(runs, dim="run", join="outer", combine_attrs="drop", data_vars="all")
    combined.attrs = {"format": "sonarsim-sweep", "name": sweep_name}
    combined = combined.assign_coords(run=table["run"])
    columns = {name: ("run", values) for name, values in table.items() if name != "run"}
    return combined.assign(columns)
