"""Bathymetry in and mosaics out: GeoTIFF (rasterio, GDAL georeferencing) and netCDF (xarray,
CF coordinates), in local metric coordinates.

A grid read becomes a dyncov.SurfaceDomain whose x, y are metres from the grid's first cell
centre (``Georeference.origin`` holds that centre's projected coordinates and ``crs`` the
file's coordinate system), z its values as elevations (z up; ``positive_down=True`` for
files that store depths). Grids must be north-up with square or rectangular metric cells
(no rotation, no geographic degrees: a survey's local frame is metric).

A mosaic written is a GeoTIFF of float32 bands (NaN: no data), north-up, its transform from
the mosaic's pixel centres plus the origin, each band described by name; written to a
temporary name and renamed, so an existing file is never left half-written.
"""

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dyncov.surface import SurfaceDomain
from sonarsim.errors import SonarsimInputError
from sonarsim.io.atomic import write_atomically


@dataclass(frozen=True)
class Georeference:
    """Where local (x, y) = (0, 0) is: ``origin`` (easting, northing) in ``crs`` (a WKT or
    EPSG string, or None for a local frame)."""

    origin: tuple = (0.0, 0.0)
    crs: str | None = None


def write_geotiff(path, x, y, bands, *, georeference=None, overwrite=False):
    """Write bands on pixel centres x (nx,), y (ny,) (m, increasing, evenly spaced).

    Parameters
    ----------
    path : str or Path
    x, y : ndarray, m, local pixel centres
    bands : dict name -> ndarray (ny, nx), row j at y[j] (NaN: no data)
    georeference : Georeference or None (local frame at the origin)
    overwrite : bool

    Returns
    -------
    Path
    """
    import rasterio
    from rasterio.transform import Affine

    georeference = georeference or Georeference()
    x, y = (_even_axis(name, v) for name, v in (("x", x), ("y", y)))
    if not bands:
        raise SonarsimInputError("bands: at least one band is needed")
    stack = []
    for name, band in bands.items():
        band = np.asarray(band, dtype=np.float32)
        if band.shape != (y.size, x.size):
            raise SonarsimInputError(
                f"band {name!r} has shape {band.shape}, the pixels are {(y.size, x.size)}"
            )
        stack.append(band[::-1])  # north-up: the first row is the largest y
    dx, dy = _spacing(x), _spacing(y)
    east, north = georeference.origin
    # north-up: the west edge of the first column, the north edge of the first row
    transform = Affine(dx, 0.0, east + x[0] - dx / 2, 0.0, -dy, north + y[-1] + dy / 2)

    def write(temporary):
        with rasterio.open(
            temporary, "w", driver="GTiff", width=x.size, height=y.size, count=len(stack),
            dtype="float32", crs=georeference.crs, transform=transform, nodata=np.nan,
        ) as dataset:  # fmt: skip
            for k, (name, band) in enumerate(zip(bands, stack, strict=True), start=1):
                dataset.write(band, k)
                dataset.set_band_description(k, name)

    return write_atomically(path, write, overwrite=overwrite)


def read_bathymetry(path, *, variable=None, positive_down=False, density=None):
    """A seabed surface from a GeoTIFF (band 1) or a netCDF grid (``variable``, default the
    first 2-D variable on y/x), in local metres. Returns (SurfaceDomain, Georeference)."""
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
    import rasterio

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
    import xarray as xr

    try:
        data = xr.open_dataset(path)
    except (OSError, ValueError) as exc:
        raise SonarsimInputError(f"{path}: not a readable netCDF file ({exc})") from None
    with data:
        names = [variable] if variable is not None else list(data.data_vars)
        for name in names:
            if name not in data:
                raise SonarsimInputError(f"{path}: no variable {name!r}")
            grid = data[name]
            axes = _metric_axes(grid)
            if axes is not None:
                break
        else:
            raise SonarsimInputError(
                f"{path}: no 2-D variable on projected x/y coordinates in metres"
            )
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


def _even_axis(name, values):
    values = np.asarray(values, dtype=np.float64)
    if values.ndim != 1 or values.size < 2 or not np.all(np.isfinite(values)):
        raise SonarsimInputError(f"{name} must be at least two finite pixel centres (m)")
    step = np.diff(values)
    if np.any(step <= 0) or not np.allclose(step, step[0], rtol=1e-6, atol=0):
        raise SonarsimInputError(f"{name} must be increasing and evenly spaced")
    return values


def _spacing(axis):
    return float((axis[-1] - axis[0]) / (axis.size - 1))
