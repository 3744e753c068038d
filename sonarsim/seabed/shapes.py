"""Seabed curves z_b(x) of a scenario, and profiles read from a table or a file.

Shapes (x0 = ``origin``, z0 = ``elevation``):

- ``v``:       z = z0 + slope |x - x0|              (paper §5: a V valley, slope 2.5; a ridge
                                                    has a negative slope)
- ``flat``:    z = z0
- ``slope``:   z = z0 + slope (x - x0)              (one-sided: an incline)
- ``step``:    z = z0 for x < x0, z0 + step_height for x >= x0
- ``sine``:    z = z0 + amplitude sin(2 pi (x - x0) / wavelength)
- ``profile``: straight lines between given (x, z) points, from the scenario's ``points``
  table or from a file: CSV (two columns x, z in m, comma or white space, one header line
  allowed), NPY (an array of shape (n, 2)) or netCDF (one 1-D variable over one coordinate;
  a variable named ``z`` or ``elevation`` is preferred).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike

from sonarsim.errors import ScenarioError


class ShapeParameters(Protocol):
    """What a seabed curve reads of its scenario table (a validated
    sonarsim.scenario.line_tables.SeabedConfig).

    Attributes
    ----------
    shape : str
        One of SEABED_SHAPES.
    elevation : float
        z0, the shape's base level, m.
    origin : float
        x0, m.
    slope : float
        dz/dx of "v" and "slope".
    step_height : float
        The step of "step", m.
    amplitude : float
        The amplitude of "sine", m.
    wavelength : float
        The wavelength of "sine", m.
    points : tuple of (float, float) or None
        The (x, z) vertices of "profile", m.
    """

    shape: str
    elevation: float
    origin: float
    slope: float
    step_height: float
    amplitude: float
    wavelength: float
    points: tuple | None


def _profile(s, x):
    points = np.asarray(s.points, dtype=np.float64)
    return np.interp(x, points[:, 0], points[:, 1])


SHAPE_TABLE = {
    "v": lambda s, x: s.elevation + s.slope * np.abs(x - s.origin),
    "flat": lambda s, x: np.full_like(x, s.elevation),
    "slope": lambda s, x: s.elevation + s.slope * (x - s.origin),
    "step": lambda s, x: np.where(x >= s.origin, s.elevation + s.step_height, s.elevation),
    "sine": lambda s, x: (
        s.elevation + s.amplitude * np.sin(2.0 * np.pi * (x - s.origin) / s.wavelength)
    ),
    "profile": _profile,
}
"""Each shape's curve z_b(parameters, x), m (see the module docstring)."""
SEABED_SHAPES = tuple(SHAPE_TABLE)
PROFILE_SUFFIXES = (".csv", ".txt", ".npy", ".nc", ".nc4", ".cdf")


def elevation(seabed: ShapeParameters, x: ArrayLike) -> np.ndarray:
    """z_b(x) of a validated SeabedConfig, m; x in m, any shape.

    Parameters
    ----------
    seabed : ShapeParameters
        The validated seabed (a SeabedConfig): its shape (one of SEABED_SHAPES) and that
        shape's parameters.
    x : array_like
        Horizontal positions, m, any shape.

    Returns
    -------
    ndarray
        The seabed's elevation z_b at ``x``, m, of the shape of ``x``.
    """
    return SHAPE_TABLE[seabed.shape](seabed, np.asarray(x, dtype=np.float64))


def checked_points(dotted, value):
    """A profile's points as a tuple of (x, z) pairs, or ScenarioError naming ``dotted``."""
    rule = "must be a list of at least 2 [x, z] pairs (m), finite, x strictly increasing"
    try:
        points = np.array(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ScenarioError(f"{dotted} = {_short(value)}: {rule}") from None
    if points.ndim != 2 or points.shape[1] != 2 or points.shape[0] < 2:
        raise ScenarioError(f"{dotted} = {_short(value)}: {rule}")
    bad = np.flatnonzero(~np.isfinite(points).all(axis=1))
    if bad.size:
        raise ScenarioError(f"{dotted}[{bad[0]}] = {points[bad[0]].tolist()}: not finite; {rule}")
    steps = np.diff(points[:, 0])
    if np.any(steps <= 0):
        i = int(np.flatnonzero(steps <= 0)[0]) + 1
        raise ScenarioError(
            f"{dotted}[{i}] = {points[i].tolist()}: x must be strictly increasing "
            f"(the point before has x = {points[i - 1, 0]:g} m)"
        )
    if points.shape[0] > 10_000_000:
        raise ScenarioError(f"{dotted}: {points.shape[0]} points; at most 10,000,000")
    return tuple(map(tuple, points.tolist()))


def _short(value):
    """A one-line description of ``value`` for an error message (an array by its shape)."""
    if isinstance(value, np.ndarray):
        return f"an array of shape {value.shape}"
    text = " ".join(repr(value).split())
    return text if len(text) < 80 else text[:77] + "..."


def read_profile_file(dotted: str, path: str | os.PathLike) -> np.ndarray:
    """The (n, 2) points of a profile file (CSV, NPY or netCDF), or ScenarioError.

    Parameters
    ----------
    dotted : str
        The scenario key the file was named by, for error messages.
    path : str or os.PathLike
        The profile file: .csv, .txt, .npy, .nc, .nc4 or .cdf.

    Returns
    -------
    ndarray, shape (n, 2)
        The profile's (x, z) points, m, as the file holds them.

    Raises
    ------
    ScenarioError
        Where the file is of an unknown kind, missing or unreadable.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in PROFILE_SUFFIXES:
        raise ScenarioError(
            f"{dotted} = {str(path)!r}: unknown kind of file; give a "
            f"{', '.join(PROFILE_SUFFIXES)} file"
        )
    try:
        exists = path.is_file()
    except (OSError, ValueError):  # a name the file system cannot hold (a NUL byte, too long)
        exists = False
    if not exists:
        raise ScenarioError(f"{dotted} = {str(path)!r}: no such file")
    try:
        if suffix in (".csv", ".txt"):
            return _read_csv(path)
        if suffix == ".npy":
            return np.load(path, allow_pickle=False)
        return _read_netcdf(dotted, path)
    except ScenarioError:
        raise
    except (OSError, ValueError) as exc:
        raise ScenarioError(f"{dotted} = {str(path)!r}: cannot read it: {exc}") from None


def _read_csv(path):
    rows = []
    first = True
    for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        fields = line.replace(",", " ").split()
        try:
            values = [float(f) for f in fields]
        except ValueError:
            if first:  # one header line
                first = False
                continue
            raise ValueError(f"line {number} is not two numbers: {line!r}") from None
        first = False
        if len(values) != 2:
            raise ValueError(f"line {number} has {len(values)} columns, not 2 (x, z)")
        rows.append(values)
    return np.array(rows, dtype=np.float64).reshape(-1, 2)


def _read_netcdf(dotted, path):
    import xarray as xr  # deferred: import cost (xarray, about 0.5 s)

    with xr.open_dataset(path) as data:
        names = [name for name, var in data.data_vars.items() if var.ndim == 1]
        preferred = [name for name in ("z", "elevation") if name in names]
        if not preferred and len(names) != 1:
            raise ScenarioError(
                f"{dotted} = {str(path)!r}: holds the 1-D variables {names or 'none'}; "
                "name the elevation variable z or elevation"
            )
        variable = data[(preferred or names)[0]]
        x = variable[variable.dims[0]].values
        return np.column_stack([np.asarray(x, dtype=np.float64), variable.values])
