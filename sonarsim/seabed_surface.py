"""Gridded seabed surfaces z_b(x, y) for the plane (MODEL.md §6), and the 1-D seabed as a strip.

A surface is z on the grid of two increasing axes, x (nx) and y (ny), points in row-major
order (y, then x), with the trapezoid rule's area weights times the density phi. A strip
(ny = 1) is the 1-D domain under a track along x: its weights are the 1-D trapezoid weights
(per metre of strip), so its coverage error is the 1-D one.

Analytic shapes (x0, y0 = ``origin``, z0 = ``elevation``):

- ``flat``:     z = z0
- ``slope``:    z = z0 + g_x (x - x0) + g_y (y - y0)
- ``v``:        z = z0 + g |x - x0|                    (the paper's V extruded along y)
- ``seamount``: z = z0 + h exp(-((x - x0)^2 + (y - y0)^2) / (2 w^2))
"""

from dataclasses import dataclass, field

import numpy as np

from .errors import SonarsimInputError

SURFACE_SHAPES = ("flat", "slope", "v", "seamount")


def _trapezoid(axis):
    """Trapezoid-rule weights of an increasing axis (one point: weight 1)."""
    if axis.shape[0] == 1:
        return np.ones(1)
    gaps = np.diff(axis)
    weights = np.zeros(axis.shape[0])
    weights[:-1] += 0.5 * gaps
    weights[1:] += 0.5 * gaps
    return weights


def _axis(name, values):
    axis = np.ascontiguousarray(values, dtype=np.float64)
    if axis.ndim != 1 or axis.shape[0] < 1:
        raise SonarsimInputError(f"{name} must be a 1-D array of at least one value (m)")
    if not np.all(np.isfinite(axis)):
        raise SonarsimInputError(f"{name} contains NaN or infinite values")
    if np.any(np.diff(axis) <= 0):
        raise SonarsimInputError(f"{name} must be strictly increasing")
    return axis


@dataclass(frozen=True)
class SeabedSurface:
    """z_b on a grid; see the module docstring.

    Parameters
    ----------
    x : ndarray, shape (nx,), m, strictly increasing (at least 2 values)
    y : ndarray, shape (ny,), m, strictly increasing (one value: a strip)
    z : ndarray, shape (ny, nx), m, elevation (z up)
    density : ndarray, shape (ny, nx), >= 0, the weighting phi (default 1)
    """

    x: np.ndarray
    y: np.ndarray
    z: np.ndarray
    density: np.ndarray = None
    weights: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        x, y = _axis("x", self.x), _axis("y", self.y)
        if x.shape[0] < 2:
            raise SonarsimInputError("x must have at least 2 values")
        shape = (y.shape[0], x.shape[0])
        z = np.ascontiguousarray(self.z, dtype=np.float64)
        if z.shape != shape:
            raise SonarsimInputError(f"z must have shape {shape} (ny, nx), got {z.shape}")
        if not np.all(np.isfinite(z)):
            raise SonarsimInputError("z contains NaN or infinite values")
        density = np.ones(shape) if self.density is None else self.density
        density = np.ascontiguousarray(density, dtype=np.float64)
        if density.shape != shape or not np.all(np.isfinite(density)) or np.any(density < 0):
            raise SonarsimInputError(f"density must be finite, >= 0, of shape {shape}")
        weights = np.outer(_trapezoid(y), _trapezoid(x)) * density
        for name, value in (("x", x), ("y", y), ("z", z), ("density", density)):
            object.__setattr__(self, name, value)
        object.__setattr__(self, "weights", weights.ravel())

    @property
    def is_strip(self):
        """Whether this is a strip (one row: the 1-D seabed under a track along x)."""
        return self.y.shape[0] == 1

    @property
    def points(self):
        """(M, 3) m: (x, y, z_b) of every grid point, row-major (y, then x)."""
        grid_x, grid_y = np.meshgrid(self.x, self.y)
        return np.column_stack((grid_x.ravel(), grid_y.ravel(), self.z.ravel()))

    def error(self, coverage, c_star, exponent=2.0):
        """e = sum w h(C* - P) / (C*^n sum w), h(d) = max(0, d)^n (1 at P = 0)."""
        coverage = np.asarray(coverage, dtype=np.float64).ravel()
        if coverage.shape != self.weights.shape:
            raise SonarsimInputError(
                f"coverage has {coverage.shape[0]} values for {self.weights.shape[0]} points"
            )
        deficit = np.maximum(0.0, c_star - coverage) ** exponent
        return float(self.weights @ deficit / (c_star**exponent * self.weights.sum()))


def strip(x, z, *, y=0.0, density=None):
    """The 1-D seabed z(x) as a strip of the plane at ``y`` (m)."""
    x = np.asarray(x, dtype=np.float64)
    density = None if density is None else np.asarray(density, dtype=np.float64)[None, :]
    return SeabedSurface(x, np.array([y]), np.asarray(z, dtype=np.float64)[None, :], density)


def analytic_surface(shape, x, y, *, elevation=0.0, origin=(0.0, 0.0), **parameters):
    """A SeabedSurface of one of SURFACE_SHAPES on the axes x, y (m); parameters: ``slope``
    (g, for v), ``gradient`` ((g_x, g_y), for slope), ``height`` and ``width`` (h, w, m, for
    seamount)."""
    x, y = _axis("x", x), _axis("y", y)
    if shape not in SURFACE_SHAPES:
        raise SonarsimInputError(f"shape = {shape!r}: must be one of {', '.join(SURFACE_SHAPES)}")
    allowed = {"flat": (), "slope": ("gradient",), "v": ("slope",), "seamount": ("height", "width")}
    unknown = sorted(set(parameters) - set(allowed[shape]))
    if unknown:
        raise SonarsimInputError(f"shape {shape!r} takes no parameter {', '.join(unknown)}")
    grid_x, grid_y = np.meshgrid(x - origin[0], y - origin[1])
    if shape == "flat":
        z = np.zeros_like(grid_x)
    elif shape == "slope":
        gx, gy = parameters.get("gradient", (0.0, 0.0))
        z = gx * grid_x + gy * grid_y
    elif shape == "v":
        z = parameters.get("slope", 2.5) * np.abs(grid_x)
    else:
        width = parameters.get("width", 10.0)
        if not (np.isfinite(width) and width > 0):
            raise SonarsimInputError(f"width = {width!r}: must be > 0 m")
        z = parameters.get("height", 10.0) * np.exp(-(grid_x**2 + grid_y**2) / (2 * width**2))
    return SeabedSurface(x, y, elevation + z)
