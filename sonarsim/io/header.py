"""What every run file carries at its root, line and plane alike: its format and layout
version, the provenance of its numbers, the mission's core outcomes, and the scenario.

/            attrs: format ("sonarsim-run" on the line, "sonarsim-planar-run" on the plane),
             layout_version, sonarsim_version, numpy_version, numba_version, scipy_version,
             h5py_version, python_version, machine, kernel_layout, cpu, cpu_features (see
             sonarsim.io.provenance), seed, strategy ("controller" or "lawnmower"), law (the
             scenario's [control] law), c_star, time_to_cover (s, NaN if never),
             time_lower_bound (s), min_separation (m), true_min_coverage (least true P / C*),
             covered_on_true_seabed, wall_time (s), created (UTC, ISO 8601)
/scenario    attrs: toml (the scenario as TOML text: what the readers trust), name, and
             one attribute per key ("seabed.slope", ...), a mirror for browsing

A run is reproducible from its scenario and seed, bit for bit on a machine with the same
kernel_layout and cpu_features, to rounding (1e-12) elsewhere.
"""

from __future__ import annotations

import dataclasses
import math
import os
import platform
from datetime import UTC, datetime
from importlib.metadata import PackageNotFoundError, version
from typing import TYPE_CHECKING

import numpy as np

from sonarsim._version import __version__
from sonarsim.errors import RunFileError
from sonarsim.io.provenance import cpu_description, kernel_layout

if TYPE_CHECKING:
    import h5py

    from sonarsim.missions.result import MissionResult

FORMATS = {"sonarsim-run": ("line", 1), "sonarsim-planar-run": ("plane", 2)}
"""format attribute -> (the mission kind, the layout version this sonarsim writes and reads)."""
FORMAT_OF_KIND = {kind: name for name, (kind, _) in FORMATS.items()}
PROVENANCE_PACKAGES = ("numpy", "numba", "scipy", "h5py")
SCENARIO_TABLES = ("seabed", "fleet", "sensor", "control", "simulation", "imaging")


def _version(package):
    try:
        return version(package)
    except PackageNotFoundError:
        return "unknown"


def provenance() -> dict[str, str]:
    """What a run's numbers depend on beyond its scenario and seed: the package versions, the
    machine, the kernels' layout and the CPU's features, as root attributes.

    Returns
    -------
    dict of str to str
        Attribute name -> value: sonarsim_version, numpy_version, numba_version,
        scipy_version, h5py_version ("unknown" for a package not installed),
        python_version, machine, kernel_layout, cpu and cpu_features.
    """
    attrs = {"sonarsim_version": __version__}
    for package in PROVENANCE_PACKAGES:
        attrs[f"{package}_version"] = _version(package)
    attrs["python_version"] = platform.python_version()
    attrs["machine"] = platform.platform()
    attrs["kernel_layout"] = kernel_layout()
    attrs["cpu"], attrs["cpu_features"] = cpu_description()
    return attrs


def _scenario_attributes(scenario):
    attrs = {}
    for table in SCENARIO_TABLES:
        for key, value in dataclasses.asdict(getattr(scenario, table)).items():
            if value is not None:
                attrs[f"{table}.{key}"] = np.asarray(value) if isinstance(value, tuple) else value
    return attrs


def write_header(handle: h5py.File, result: MissionResult, toml: str) -> None:
    """Write the root attributes and the /scenario group of ``result`` (a MissionResult) into
    an open h5py file; ``toml`` is the scenario's TOML as the file keeps it.

    Parameters
    ----------
    handle : h5py.File
        The run file, open for writing.
    result : MissionResult
        The mission, line or plane.
    toml : str
        The scenario's TOML as the file keeps it (what the readers trust).
    """
    attrs = handle.attrs
    attrs["format"] = FORMAT_OF_KIND[result.kind]
    attrs["layout_version"] = FORMATS[attrs["format"]][1]
    for key, value in provenance().items():
        attrs[key] = value
    attrs["seed"] = result.seed
    attrs["strategy"] = result.strategy
    attrs["law"] = result.scenario.control.law
    attrs["c_star"] = float(result.c_star)
    attrs["time_to_cover"] = math.nan if result.time_to_cover is None else result.time_to_cover
    attrs["time_lower_bound"] = float(result.time_lower_bound)
    attrs["min_separation"] = float(result.min_separation)
    attrs["true_min_coverage"] = result.true_min_coverage
    attrs["covered_on_true_seabed"] = result.covered_on_true_seabed
    attrs["wall_time"] = result.wall_time
    attrs["created"] = datetime.now(UTC).isoformat(timespec="seconds")
    group = handle.create_group("scenario")
    group.attrs["toml"] = toml
    group.attrs["name"] = result.scenario.name
    for key, value in _scenario_attributes(result.scenario).items():
        group.attrs[key] = value


def read_kind(handle: h5py.File, path: str | os.PathLike) -> str:
    """The mission kind ("line" or "plane") of an open run file, after checking its format
    and layout version; raises RunFileError otherwise.

    Parameters
    ----------
    handle : h5py.File
        The run file, open for reading.
    path : str or os.PathLike
        Its path, as the messages name it.

    Returns
    -------
    str
        "line" or "plane".

    Raises
    ------
    RunFileError
        Not a sonarsim run file, of a layout version this sonarsim does not read, or
        missing its scenario.
    """
    name = handle.attrs.get("format")
    if name not in FORMATS:
        raise RunFileError(
            f"{path}: not a sonarsim run file (no format = "
            + " or ".join(repr(f) for f in FORMATS)
            + ")"
        )
    kind, supported = FORMATS[name]
    found = int(handle.attrs.get("layout_version", -1))
    if found != supported:
        raise RunFileError(
            f"{path}: {kind} run file of layout version {found}, which this sonarsim does not "
            f"read (it reads version {supported}); re-run its scenario"
        )
    if "scenario" not in handle or "toml" not in handle["scenario"].attrs:
        raise RunFileError(f"{path}: damaged run file, missing scenario")
    return kind


def read_core(handle: h5py.File) -> tuple[dict[str, object], float | None]:
    """The core fields every run file holds (seed, strategy, time_lower_bound, wall_time,
    min_separation, time_to_cover), as keyword arguments of a MissionResult (time_to_cover
    for its CoverageHistory).

    Parameters
    ----------
    handle : h5py.File
        The run file, open for reading (its header already checked).

    Returns
    -------
    core : dict
        seed, strategy, time_lower_bound (s), wall_time (s) and min_separation (m, NaN when
        the file has none), as keyword arguments of a MissionResult.
    time_to_cover : float or None
        s, None when the mission never covered (stored as NaN).
    """
    attrs = handle.attrs
    time_to_cover = float(attrs["time_to_cover"])
    return {
        "seed": int(attrs["seed"]),
        "strategy": str(attrs["strategy"]),
        "time_lower_bound": float(attrs["time_lower_bound"]),
        "wall_time": float(attrs["wall_time"]),
        "min_separation": float(attrs.get("min_separation", math.nan)),
    }, None if math.isnan(time_to_cover) else time_to_cover
