"""Products of a planar survey: the gridded bathymetry (count, mean, spread of the soundings'
elevation z* per cell) and plan-view mosaics of elevation and backscatter placed and blended
with OpenCV. Elevations are z up, as the surface's (depth below the vehicles is z_line - z).

Gridding: every valid sounding (x*, y*, z*) falls in one cell of the edges given; a cell
holds its soundings' count, mean z* and spread (standard deviation, NaN below 2 soundings).

Mosaic: each ping's swath becomes a small image in the vehicle's frame, one column per
``resolution`` across track (the soundings' elevation z* and backscatter 20 log10 s*
interpolated along the array's axis between its detections) and as many rows as cover
``along_width`` (the distance run between pings) along track. cv2.warpAffine rotates it by
the heading and places it at the vehicle's position in the mosaic's grid (bilinear,
sub-pixel), into the bounding region it reaches only; overlapping swaths blend by weight,
each pixel holding sum(w I) / sum(w) (w = 1 inside a swath, bilinear at its edges), as the
range-image mosaic does.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import cv2
import numpy as np
from numpy.typing import ArrayLike

from sonarsim.errors import SonarsimInputError


class Swath(Protocol):
    """One ping's swath as a mosaic places it (a sonarsim.ping.PlanarPing).

    Attributes
    ----------
    position : ndarray, shape (2,)
        The vehicle's position, m.
    heading : float
        Its heading from the x axis, rad.
    soundings : ndarray, shape (A, 3)
        (x*, y*, z*) per beam, m (NaN where not detected).
    strength : ndarray, shape (A,)
        s*, the beams' envelope maxima (backscatter).
    """

    position: np.ndarray
    heading: float
    soundings: np.ndarray
    strength: np.ndarray


@dataclass(frozen=True)
class GriddedDepth:
    """Soundings binned on a grid of cells.

    Attributes
    ----------
    x : ndarray, shape (nx,)
        x of the cell centres, m.
    y : ndarray, shape (ny,)
        y of the cell centres, m.
    z : ndarray, shape (ny, nx)
        Mean z* per cell, m (NaN where no sounding).
    count : ndarray of int, shape (ny, nx)
        Soundings per cell.
    spread : ndarray, shape (ny, nx)
        Standard deviation of z* per cell, m (NaN below 2 soundings).
    """

    x: np.ndarray
    y: np.ndarray
    z: np.ndarray
    count: np.ndarray
    spread: np.ndarray

    def rmse(self, elevation: Callable[[np.ndarray, np.ndarray], np.ndarray]) -> float:
        """RMS of z - elevation(x, y) over the cells with soundings, m.

        Parameters
        ----------
        elevation : callable
            The true seabed ``elevation(x, y)`` -> z, m, at the cell centres.

        Returns
        -------
        float
            The RMS, m (NaN differences ignored).
        """
        filled = self.count > 0
        if not np.any(filled):
            raise SonarsimInputError("no cell holds a sounding")
        grid_x, grid_y = np.meshgrid(self.x, self.y)
        error = self.z[filled] - elevation(grid_x[filled], grid_y[filled])
        return float(np.sqrt(np.nanmean(error**2)))


def grid_soundings(soundings: ArrayLike, x_edges: ArrayLike, y_edges: ArrayLike) -> GriddedDepth:
    """GriddedDepth of soundings (K, 3) m (NaN rows skipped) on cells between the edges (m).

    Parameters
    ----------
    soundings : array_like, shape (K, 3)
        (x*, y*, z*) of each sounding, m; rows with NaN are skipped.
    x_edges : array_like, shape (nx + 1,)
        Cell edges along x, m, at least two, increasing.
    y_edges : array_like, shape (ny + 1,)
        Cell edges along y, m, at least two, increasing.

    Returns
    -------
    GriddedDepth
        Count, mean z* and spread of the soundings per cell.
    """
    soundings = np.asarray(soundings, dtype=np.float64)
    if soundings.ndim != 2 or soundings.shape[1] != 3:
        raise SonarsimInputError(f"soundings must have shape (K, 3), got {soundings.shape}")
    edges = []
    for name, values in (("x_edges", x_edges), ("y_edges", y_edges)):
        values = np.asarray(values, dtype=np.float64)
        if values.ndim != 1 or values.size < 2 or np.any(np.diff(values) <= 0):
            raise SonarsimInputError(f"{name} must be at least two increasing values (m)")
        edges.append(values)
    x_edges, y_edges = edges
    valid = np.all(np.isfinite(soundings), axis=1)
    x, y, z = soundings[valid].T
    column = np.searchsorted(x_edges, x, side="right") - 1
    row = np.searchsorted(y_edges, y, side="right") - 1
    inside = (column >= 0) & (column < x_edges.size - 1) & (row >= 0) & (row < y_edges.size - 1)
    shape = (y_edges.size - 1, x_edges.size - 1)
    cell = row[inside] * shape[1] + column[inside]
    z = z[inside]
    count = np.bincount(cell, minlength=shape[0] * shape[1])
    total = np.bincount(cell, weights=z, minlength=count.size)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = total / count
        square = np.bincount(cell, weights=(z - mean[cell]) ** 2, minlength=count.size)
        spread = np.where(count >= 2, np.sqrt(square / np.maximum(count - 1, 1)), np.nan)
    mean = np.where(count > 0, mean, np.nan)
    return GriddedDepth(
        0.5 * (x_edges[1:] + x_edges[:-1]),
        0.5 * (y_edges[1:] + y_edges[:-1]),
        mean.reshape(shape),
        count.reshape(shape),
        spread.reshape(shape),
    )


@dataclass(frozen=True)
class MosaicImages:
    """Finished plan-view mosaics on pixel centres x, y.

    Attributes
    ----------
    x : ndarray
        Shape (nx,), m: the pixel centres along x.
    y : ndarray
        Shape (ny,), m: the pixel centres along y.
    elevation : ndarray
        Shape (ny, nx), m (z up), NaN where no swath reached.
    backscatter : ndarray
        Shape (ny, nx), dB (20 log10 s*), NaN where no swath reached.
    """

    x: np.ndarray
    y: np.ndarray
    elevation: np.ndarray
    backscatter: np.ndarray

    def image(self, name: str) -> np.ndarray:
        """The mosaic ``name``: "elevation" (m) or "backscatter" (dB), shape (ny, nx).

        Parameters
        ----------
        name : str
            "elevation" or "backscatter".

        Returns
        -------
        ndarray, shape (ny, nx)
            The mosaic, m (elevation) or dB (backscatter).
        """
        if name not in ("elevation", "backscatter"):
            raise SonarsimInputError(f"mosaic {name!r}: must be 'elevation' or 'backscatter'")
        return getattr(self, name)


class SwathMosaic:
    """Plan-view mosaics of elevation (m, z up) and backscatter (dB) on a grid; see the module
    docstring.

    Parameters
    ----------
    x_range : tuple of float
        (low, high) x of the area, m.
    y_range : tuple of float
        (low, high) y of the area, m.
    resolution : float
        Pixel size, m.
    """

    def __init__(
        self, x_range: tuple[float, float], y_range: tuple[float, float], resolution: float
    ):
        if not (math.isfinite(resolution) and resolution > 0):
            raise SonarsimInputError(f"resolution = {resolution!r}: must be > 0 m")
        if not (x_range[1] > x_range[0] and y_range[1] > y_range[0]):
            raise SonarsimInputError("x_range and y_range must be (low, high) with low < high")
        self.resolution = float(resolution)
        self.x = np.arange(x_range[0], x_range[1] + 0.5 * resolution, resolution)
        self.y = np.arange(y_range[0], y_range[1] + 0.5 * resolution, resolution)
        shape = (self.y.size, self.x.size)
        if shape[0] * shape[1] > 100_000_000:
            raise SonarsimInputError(f"mosaic of {shape[1]} x {shape[0]} pixels is too large")
        self._sum = {
            name: np.zeros(shape, dtype=np.float32) for name in ("elevation", "backscatter")
        }
        self._weight = np.zeros(shape, dtype=np.float32)

    def add(self, planar_ping: Swath, along_width: float) -> None:
        """Place one PlanarPing's swath, ``along_width`` m long along track.

        Parameters
        ----------
        planar_ping : Swath
            The ping (a PlanarPing) whose soundings and backscatter are placed (nothing is
            placed with fewer than two valid soundings).
        along_width : float
            Length of the swath along track, m (the distance run between pings), > 0.
        """
        if not (math.isfinite(along_width) and along_width > 0):
            raise SonarsimInputError(f"along_width = {along_width!r}: must be > 0 m")
        valid = np.all(np.isfinite(planar_ping.soundings), axis=1) & (planar_ping.strength > 0)
        if np.count_nonzero(valid) < 2:
            return
        res = self.resolution
        heading = planar_ping.heading
        h = np.array([math.cos(heading), math.sin(heading)])
        a = np.array([-math.sin(heading), math.cos(heading)])
        q = planar_ping.position
        across = (planar_ping.soundings[valid, :2] - q) @ a
        order = np.argsort(across)
        across = across[order]
        columns = np.arange(across[0], across[-1] + 0.5 * res, res)
        rows = max(1, int(math.ceil(along_width / res)))
        values = {
            "elevation": np.interp(columns, across, planar_ping.soundings[valid, 2][order]),
            "backscatter": np.interp(
                columns, across, 20.0 * np.log10(planar_ping.strength[valid][order])
            ),
        }
        s0, o0 = columns[0], -0.5 * (rows - 1) * res
        # source pixel (u, v) -> world q + (s0 + u res) a + (o0 + v res) h -> mosaic pixel
        corner = (q + s0 * a + o0 * h - np.array([self.x[0], self.y[0]])) / res
        matrix = np.array([[a[0], h[0], corner[0]], [a[1], h[1], corner[1]]])
        # the region of the mosaic the swath reaches (its four corners, one pixel of margin)
        u, v = np.array([0, columns.size - 1]), np.array([0, rows - 1])
        uu, vv = np.meshgrid(u, v)
        reached = matrix[:, :2] @ np.vstack((uu.ravel(), vv.ravel())) + matrix[:, 2:]
        left = max(0, int(math.floor(reached[0].min())) - 1)
        top = max(0, int(math.floor(reached[1].min())) - 1)
        right = min(self.x.size, int(math.ceil(reached[0].max())) + 2)
        bottom = min(self.y.size, int(math.ceil(reached[1].max())) + 2)
        if right <= left or bottom <= top:
            return
        matrix[:, 2] -= (left, top)
        size = (right - left, bottom - top)

        def place(image):
            return cv2.warpAffine(
                image.astype(np.float32), matrix, size, flags=cv2.INTER_LINEAR,
                borderMode=cv2.BORDER_CONSTANT, borderValue=0.0,
            )  # fmt: skip

        weight = place(np.ones((rows, columns.size)))
        region = (slice(top, bottom), slice(left, right))
        self._weight[region] += weight
        for name, line in values.items():
            # bilinear with a zero border: the placed image is already w I
            self._sum[name][region] += place(np.repeat(line[None, :], rows, axis=0))

    def image(self, name: str) -> np.ndarray:
        """The blended mosaic ``name`` ("elevation", m, or "backscatter", dB).

        Parameters
        ----------
        name : str
            "elevation" or "backscatter".

        Returns
        -------
        ndarray, shape (ny, nx)
            The mosaic, m (elevation) or dB (backscatter), NaN where no swath reached.
        """
        if name not in self._sum:
            raise SonarsimInputError(f"mosaic {name!r}: must be 'elevation' or 'backscatter'")
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(self._weight > 1e-3, self._sum[name] / self._weight, np.nan)

    def images(self) -> MosaicImages:
        """The blended mosaics as they stand, a MosaicImages.

        Returns
        -------
        MosaicImages
            Elevation (m) and backscatter (dB) on the pixel centres x, y.
        """
        return MosaicImages(self.x, self.y, self.image("elevation"), self.image("backscatter"))

    @property
    def weight(self) -> np.ndarray:
        """Sum of the swaths' weights per pixel, shape (ny, nx)."""
        return self._weight.copy()
