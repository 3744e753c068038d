"""Bathymetry in: seabed surfaces from GeoTIFF (rasterio, GDAL georeferencing) and netCDF
(xarray, CF coordinates) grids, in local metric coordinates.

A grid read becomes a dyncov.SurfaceDomain whose x, y are metres from the grid's first cell
centre (``Georeference.origin`` holds that centre's projected coordinates and ``crs`` the
file's coordinate system), z its values as elevations (z up; ``positive_down=True`` for
files that store depths). Grids must be north-up with square or rectangular metric cells
(no rotation, no geographic degrees: a survey's local frame is metric). Mosaics out are
sonarsim.io.geotiff's.
"""

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from dyncov.surface import SurfaceDomain
from sonarsim.errors import SonarsimInputError


@dataclass(frozen=True)
class Georeference:
    """Where local (x, y) = (0, 0) is: ``origin`` (easting, northing) in ``crs``.

    Parameters
    ----------
    origin : tuple of two float, default (0.0, 0.0)
        (easting, northing) of local (0, 0), in the units of ``crs`` (m for the projected
        grids read here).
    crs : str or None
        The coordinate system, a WKT or EPSG string, or None (the default) for a local
        frame.
    """

    origin: tuple[float, float] = (0.0, 0.0)
    crs: str | None = None


def read_bathymetry(
    path: str | os.PathLike,
    *,
    variable: str | None = None,
    positive_down: bool = False,
    density: ArrayLike | None = None,
) -> tuple[SurfaceDomain, Georeference]:
    """A seabed surface from a GeoTIFF (band 1) or a netCDF grid (``variable``, default the
    file's one 2-D grid on y/x), in local metres.

    Parameters
    ----------
    path : str or os.PathLike
        The grid file: .tif/.tiff (GeoTIFF) or .nc/.nc4/.cdf (netCDF).
    variable : str or None
        The netCDF variable to read (None, the default: the file's one 2-D variable on
        projected y/x coordinates in metres; a file with several is refused, naming them);
        ignored for a GeoTIFF.
    positive_down : bool, default False
        The file stores depths (positive down), m: they are negated into elevations (z up).
    density : array_like, shape (ny, nx), or None
        The weighting phi of the surface's cells, >= 0, dimensionless (None, the default: 1).

    Returns
    -------
    surface : SurfaceDomain
        The grid's elevations, m, on x, y in metres from the grid's first cell centre.
    georeference : Georeference
        That centre's projected coordinates and the file's coordinate system.

    Raises
    ------
    SonarsimInputError
        Where the file is missing or unreadable, of another kind, rotated, in geographic
        degrees, or has cells with no data.
    """
    path = Path(path)
    if not path.is_file():
        raise SonarsimInputError(f"{path}: no such file")
    suffix = path.suffix.lower()
    if suffix in (".tif", ".tiff"):
        east, north, z, crs = _read_geotiff(path)
    elif suffix in (".nc", ".nc4", ".cdf"):
        east, north, z, crs = _read_netcdf(path, variable)
    else:
        raise SonarsimInputError(f"{path}: a bathymetry grid is a .tif/.tiff or .nc file")
    z = -z if positive_down else z
    if not np.all(np.isfinite(z)):
        raise SonarsimInputError(
            f"{path}: {int(np.count_nonzero(~np.isfinite(z)))} cells hold no data; "
            "fill or crop the grid first"
        )
    origin = (float(east[0]), float(north[0]))
    surface = SurfaceDomain(east - origin[0], north - origin[1], z, density)
    return surface, Georeference(origin, crs)


def _read_geotiff(path):
    import rasterio  # deferred: import cost (rasterio and GDAL, about 0.3 s)

    try:
        dataset = rasterio.open(path)
    except rasterio.errors.RasterioIOError as exc:
        raise SonarsimInputError(f"{path}: not a readable GeoTIFF ({exc})") from None
    with dataset:
        transform = dataset.transform
        if transform.b != 0 or transform.d != 0:
            raise SonarsimInputError(f"{path}: the grid is rotated; only north-up grids are read")
        if dataset.crs is not None and dataset.crs.is_geographic:
            raise SonarsimInputError(
                f"{path}: geographic (degree) coordinates; reproject to metres"
            )
        z = dataset.read(1, masked=True).astype(np.float64).filled(np.nan)
        crs = None if dataset.crs is None else dataset.crs.to_wkt()
    columns = np.arange(z.shape[1]) + 0.5
    rows = np.arange(z.shape[0]) + 0.5
    east = transform.c + transform.a * columns
    north = transform.f + transform.e * rows
    if transform.e < 0:  # north-up: flip so that y increases with the row
        north, z = north[::-1], z[::-1]
    return east, north, z, crs


def _read_netcdf(path, variable):
    import xarray as xr  # deferred: import cost (xarray, about 0.5 s)

    try:
        data = xr.open_dataset(path)
    except (OSError, ValueError) as exc:
        raise SonarsimInputError(f"{path}: not a readable netCDF file ({exc})") from None
    with data:
        present = ", ".join(map(str, data.data_vars)) or "none"
        if variable is not None:
            if variable not in data.data_vars:
                raise SonarsimInputError(
                    f"{path}: no variable {variable!r} (the file's variables: {present})"
                )
            grid, axes = data[variable], _metric_axes(data[variable])
            if axes is None:
                raise SonarsimInputError(
                    f"{path}: variable {variable!r} is not a 2-D grid on projected x/y "
                    "coordinates in metres"
                )
        else:
            candidates = [name for name in data.data_vars if _metric_axes(data[name])]
            if not candidates:
                raise SonarsimInputError(
                    f"{path}: no 2-D variable on projected x/y coordinates in metres (the "
                    f"file's variables: {present})"
                )
            if len(candidates) > 1:
                raise SonarsimInputError(
                    f"{path}: {len(candidates)} grids could be the bathymetry "
                    f"({', '.join(map(str, candidates))}); name one with seabed.variable"
                )
            grid = data[candidates[0]]
            axes = _metric_axes(grid)
        y_name, x_name = axes
        grid = grid.sortby(x_name).sortby(y_name).transpose(y_name, x_name)
        crs = grid.attrs.get("crs_wkt") or data.attrs.get("crs_wkt")
        mapping = grid.attrs.get("grid_mapping")  # CF: a variable holding the CRS
        if mapping and mapping in data and "crs_wkt" in data[mapping].attrs:
            crs = data[mapping].attrs["crs_wkt"]
        return (
            np.asarray(grid[x_name], dtype=np.float64),
            np.asarray(grid[y_name], dtype=np.float64),
            np.asarray(grid.values, dtype=np.float64),
            crs,
        )


def _metric_axes(grid):
    """(y name, x name) of a 2-D variable on projected coordinates in metres, else None."""
    if grid.ndim != 2:
        return None
    found = {}
    for name in grid.dims:
        if name not in grid.coords:
            return None
        attrs = grid[name].attrs
        standard = attrs.get("standard_name", "")
        if attrs.get("units", "m") not in ("m", "metre", "meter", "metres", "meters"):
            return None
        if standard == "projection_x_coordinate" or name in ("x", "easting"):
            found["x"] = name
        elif standard == "projection_y_coordinate" or name in ("y", "northing"):
            found["y"] = name
    return (found["y"], found["x"]) if len(found) == 2 else None
