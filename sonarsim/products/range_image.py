"""Range images: scan conversion of beam envelopes to Cartesian pixels, and mosaics (OpenCV).

A ping's envelopes live on a (beam angle, range) grid. ``scan_convert`` resamples them with
cv2.remap onto a Cartesian image in the vehicle's frame (x right, z up, the array centre at
the origin); ``Mosaic`` places such images in world coordinates by the vehicle's position
(a sub-pixel cv2.warpAffine translation) and blends overlapping pings by weight: each pixel
holds sum(w I) / sum(w), w = 1 inside a ping's fan and 0 outside (bilinear at the edges).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import ArrayLike

from sonarsim.errors import SonarsimInputError

MAX_REMAP_SIZE = 32767  # cv2.remap takes source images up to SHRT_MAX on each side


@dataclass(frozen=True)
class ImageGrid:
    """Pixel centres of a Cartesian image: x[j] = x0 + j res, z[i] = z0 + i res (z up).

    Row 0 is the lowest z; ``to_png`` flips so that up is up.

    Attributes
    ----------
    x0 : float
        x of the first column's pixel centres, m.
    z0 : float
        z of the first (lowest) row's pixel centres, m.
    resolution : float
        Pixel size res, m.
    width : int
        Columns.
    height : int
        Rows.
    """

    x0: float
    z0: float
    resolution: float
    width: int
    height: int

    @classmethod
    def covering(
        cls, x_range: tuple[float, float], z_range: tuple[float, float], resolution: float
    ) -> ImageGrid:
        """The grid of pixels of size ``resolution`` (m) covering the two ranges (m).

        Parameters
        ----------
        x_range : tuple of float
            (low, high) x to cover, m.
        z_range : tuple of float
            (low, high) z to cover, m.
        resolution : float
            Pixel size, m, > 0.

        Returns
        -------
        ImageGrid
            The grid, its first pixel centre at (x_range[0], z_range[0]).
        """
        if not (math.isfinite(resolution) and resolution > 0):
            raise SonarsimInputError(f"resolution = {resolution!r}: must be > 0 m")
        width = int(math.ceil((x_range[1] - x_range[0]) / resolution)) + 1
        height = int(math.ceil((z_range[1] - z_range[0]) / resolution)) + 1
        if width < 2 or height < 2 or width * height > 200_000_000:
            raise SonarsimInputError(
                f"image of {width} x {height} pixels: ranges or resolution out of bounds"
            )
        return cls(float(x_range[0]), float(z_range[0]), float(resolution), width, height)

    @property
    def x(self) -> np.ndarray:
        """x of the pixel centres of each column, m, shape (width,)."""
        return self.x0 + self.resolution * np.arange(self.width)

    @property
    def z(self) -> np.ndarray:
        """z of the pixel centres of each row, m, shape (height,)."""
        return self.z0 + self.resolution * np.arange(self.height)


def _pool_ranges(envelopes, factor):
    """Mean of ``factor`` consecutive range samples (keeps the speckle energy per pixel)."""
    if factor <= 1:
        return envelopes
    usable = envelopes.shape[1] // factor * factor
    return envelopes[:, :usable].reshape(envelopes.shape[0], -1, factor).mean(axis=2)


def scan_convert(
    envelopes: ArrayLike, *, angles: ArrayLike, ranges: ArrayLike, grid: ImageGrid
) -> tuple[np.ndarray, np.ndarray]:
    """Resample envelopes from (angle, range) to the Cartesian ``grid`` of the vehicle frame.

    Parameters
    ----------
    envelopes : array_like, shape (A, N)
        Beam envelopes, in the units of the beams.
    angles : array_like, shape (A,)
        Steering angles, rad, increasing, evenly spaced.
    ranges : array_like, shape (N,)
        Range of each envelope sample, m, increasing, evenly spaced.
    grid : ImageGrid
        Vehicle frame (the array centre at x = 0, z = 0), m.

    Returns
    -------
    image : ndarray of float32, shape (grid.height, grid.width)
        The envelopes on the grid's pixels.
    weight : ndarray of float32, shape (grid.height, grid.width)
        1 inside the fan of beams and 0 outside.
    """
    envelopes = np.asarray(envelopes)
    angles = np.asarray(angles, dtype=np.float64)
    ranges = np.asarray(ranges, dtype=np.float64)
    if envelopes.shape != (angles.shape[0], ranges.shape[0]) or angles.shape[0] < 2:
        raise SonarsimInputError(
            f"envelopes must have shape (n_angles, n_ranges) = ({angles.shape[0]}, "
            f"{ranges.shape[0]}) with n_angles >= 2, got {envelopes.shape}"
        )
    range_step = ranges[1] - ranges[0]
    factor = max(1, int(grid.resolution / (2 * range_step)))  # >= 2 samples per pixel
    factor = max(factor, -(-ranges.shape[0] // MAX_REMAP_SIZE))
    pooled = _pool_ranges(envelopes, factor).astype(np.float32)
    pooled_r0 = ranges[0] + 0.5 * (factor - 1) * range_step
    pooled_step = factor * range_step
    gx, gz = np.meshgrid(grid.x, grid.z)
    r = np.hypot(gx, gz)
    theta = np.arctan2(gx, -gz)  # from the downward vertical, positive towards +x
    map_col = ((r - pooled_r0) / pooled_step).astype(np.float32)
    map_row = ((theta - angles[0]) / (angles[1] - angles[0])).astype(np.float32)
    image = cv2.remap(
        pooled, map_col, map_row, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT, borderValue=0.0
    )
    ones = np.ones_like(pooled)
    weight = cv2.remap(
        ones, map_col, map_row, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT, borderValue=0.0
    )
    return image, weight


class Mosaic:
    """Weighted blend of range images in world coordinates.

    Parameters
    ----------
    grid : ImageGrid
        The mosaic's pixels, world coordinates (m).
    """

    def __init__(self, grid: ImageGrid):
        self.grid = grid
        self.weighted_sum = np.zeros((grid.height, grid.width), dtype=np.float32)
        self.weight_sum = np.zeros_like(self.weighted_sum)
        self.count = 0

    def add(
        self,
        image: np.ndarray,
        weight: np.ndarray,
        *,
        local_grid: ImageGrid,
        vehicle_x: float,
        vehicle_z: float,
    ) -> None:
        """Place a vehicle-frame image whose frame origin is the vehicle at (vehicle_x, vehicle_z).

        Parameters
        ----------
        image : ndarray of float32, shape (local_grid.height, local_grid.width)
            ``scan_convert``'s image on ``local_grid``.
        weight : ndarray of float32, shape (local_grid.height, local_grid.width)
            ``scan_convert``'s weight on ``local_grid``.
        local_grid : ImageGrid
            The vehicle frame, m; its resolution must be the mosaic's.
        vehicle_x : float
            x of the vehicle (the frame's origin), m.
        vehicle_z : float
            z of the vehicle (the frame's origin), m.
        """
        if not math.isclose(local_grid.resolution, self.grid.resolution):
            raise SonarsimInputError("a ping's image must have the mosaic's resolution")
        # world pixel = local pixel + shift (sub-pixel translation)
        shift_x = (vehicle_x + local_grid.x0 - self.grid.x0) / self.grid.resolution
        shift_z = (vehicle_z + local_grid.z0 - self.grid.z0) / self.grid.resolution
        transform = np.array([[1.0, 0.0, shift_x], [0.0, 1.0, shift_z]], dtype=np.float64)
        size = (self.grid.width, self.grid.height)
        placed_weight = cv2.warpAffine(
            weight,
            transform,
            size,
            flags=cv2.INTER_LINEAR,
            borderMode=cv2.BORDER_CONSTANT,
            borderValue=0.0,
        )
        # scan_convert's image is already weighted at the fan's border (the remap blends the
        # envelope with the zero outside the fan, as it blends the ones into ``weight``):
        # multiplying by the weight again would count the border twice
        placed = cv2.warpAffine(
            image,
            transform,
            size,
            flags=cv2.INTER_LINEAR,
            borderMode=cv2.BORDER_CONSTANT,
            borderValue=0.0,
        )
        cv2.add(self.weighted_sum, placed, dst=self.weighted_sum)
        cv2.add(self.weight_sum, placed_weight, dst=self.weight_sum)
        self.count += 1

    def image(self) -> np.ndarray:
        """The blended mosaic, float32 (height, width); NaN where no ping reached.

        Returns
        -------
        ndarray, shape (height, width)
            sum(w I) / sum(w) per pixel, in the units of the images; NaN where no ping
            reached.
        """
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(self.weight_sum > 1e-6, self.weighted_sum / self.weight_sum, np.nan)


def to_png(
    path: str | os.PathLike, image: ArrayLike, *, dynamic_range_db: float = 40.0
) -> str | os.PathLike:
    """Write an intensity image as a colour PNG: 20 log10 of the image over its 99.5th
    percentile, clipped to ``dynamic_range_db``; NaN pixels black. Row 0 at the bottom."""
    image = np.asarray(image, dtype=np.float64)
    finite = np.isfinite(image) & (image > 0)
    if not np.any(finite):
        raise SonarsimInputError("the image holds no positive pixel to draw")
    reference = np.percentile(image[finite], 99.5)
    with np.errstate(divide="ignore", invalid="ignore"):
        level = 20 * np.log10(np.where(finite, image, np.nan) / reference)
    scaled = np.clip((level + dynamic_range_db) / dynamic_range_db, 0, 1)
    grey = np.nan_to_num(scaled * 255, nan=0.0).astype(np.uint8)
    colour = cv2.applyColorMap(grey, cv2.COLORMAP_INFERNO)
    colour[~finite] = 0
    if not cv2.imwrite(str(path), np.flipud(colour)):
        raise SonarsimInputError(f"cannot write {path}")
    return path
