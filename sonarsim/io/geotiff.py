"""Mosaics out: GeoTIFFs of float32 bands (NaN: no data), north-up, their transform from the
mosaic's pixel centres plus the local frame's origin (sonarsim.seabed.bathymetry.Georeference),
each band described by name; written to a temporary name and renamed, so an existing file is
never left half-written."""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from sonarsim.errors import SonarsimInputError
from sonarsim.io.atomic import write_atomically
from sonarsim.seabed.bathymetry import Georeference


def write_geotiff(
    path: str | os.PathLike,
    x: ArrayLike,
    y: ArrayLike,
    bands: Mapping[str, ArrayLike],
    *,
    georeference: Georeference | None = None,
    units: Mapping[str, str] | None = None,
    tags: Mapping[str, str] | None = None,
    overwrite: bool = False,
) -> Path:
    """Write bands on pixel centres x (nx,), y (ny,) (m, increasing, evenly spaced).

    Parameters
    ----------
    path : str or os.PathLike
        The GeoTIFF to write.
    x : array_like, shape (nx,)
        Local pixel centres along x (east), m, increasing and evenly spaced.
    y : array_like, shape (ny,)
        Local pixel centres along y (north), m, increasing and evenly spaced.
    bands : mapping of str to array_like
        Band name -> its values, shape (ny, nx), row j at y[j] (NaN: no data), written as
        float32, each band described by its name.
    georeference : Georeference or None
        Where the local frame lies (None: a local frame at the origin).
    units : mapping of str to str or None
        Band name -> its unit ("m", "dB"), written as the band's unit; None for none.
    tags : mapping of str to str or None
        Dataset metadata tags (e.g. what positive means), or None.
    overwrite : bool
        Replace an existing file; otherwise an existing file raises.

    Returns
    -------
    Path
        The written file.

    Raises
    ------
    SonarsimInputError
        Bad pixel centres, no band, a band of the wrong shape, or the file exists and
        ``overwrite`` is false.
    """
    import rasterio  # deferred: import cost (rasterio and GDAL, about 0.3 s)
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
                if units and name in units:
                    dataset.set_band_unit(k, units[name])
            if tags:
                dataset.update_tags(**tags)

    return write_atomically(path, write, overwrite=overwrite)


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
