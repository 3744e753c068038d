"""Seabed surfaces z_b(x, y) for the plane (docs/model.md §6): analytic shapes, and the 1-D seabed
as a strip. Each is a dyncov.surface.SurfaceDomain (the grid, its area weights, the error e).

Analytic shapes (x0, y0 = ``origin``, z0 = ``elevation``):

- ``flat``:     z = z0
- ``slope``:    z = z0 + g_x (x - x0) + g_y (y - y0)
- ``v``:        z = z0 + g |x - x0|                    (the paper's V extruded along y)
- ``seamount``: z = z0 + h exp(-((x - x0)^2 + (y - y0)^2) / (2 w^2))
"""

import numpy as np
from numpy.typing import ArrayLike

from dyncov.surface import SurfaceDomain
from sonarsim.errors import SonarsimInputError

SURFACE_SHAPES = ("flat", "slope", "v", "seamount")


def _axis(name, values):
    axis = np.ascontiguousarray(values, dtype=np.float64)
    if axis.ndim != 1 or axis.shape[0] < 1 or not np.all(np.isfinite(axis)):
        raise SonarsimInputError(f"{name} must be a 1-D array of finite values (m)")
    return axis


def strip(
    x: ArrayLike, z: ArrayLike, *, y: float = 0.0, density: ArrayLike | None = None
) -> SurfaceDomain:
    """The 1-D seabed z(x) as a strip of the plane at ``y`` (m).

    Parameters
    ----------
    x : array_like, shape (nx,)
        Horizontal positions, m, strictly increasing.
    z : array_like, shape (nx,)
        The seabed's elevation at ``x``, m.
    y : float, default 0.0
        The strip's position across the line, m.
    density : array_like, shape (nx,), or None
        The weighting phi at ``x``, >= 0, dimensionless (None, the default: 1).

    Returns
    -------
    SurfaceDomain
        The strip: one row at ``y``.
    """
    x = np.asarray(x, dtype=np.float64)
    density = None if density is None else np.asarray(density, dtype=np.float64)[None, :]
    return SurfaceDomain(x, np.array([y]), np.asarray(z, dtype=np.float64)[None, :], density)


def analytic_surface(
    shape: str,
    x: ArrayLike,
    y: ArrayLike,
    *,
    elevation: float = 0.0,
    origin: tuple[float, float] = (0.0, 0.0),
    **parameters: float | tuple[float, float],
) -> SurfaceDomain:
    """A SurfaceDomain of one of SURFACE_SHAPES on the axes x, y (m).

    The shape's parameters, as keywords (``**parameters``): ``slope`` (g, for v; default
    2.5), ``gradient`` ((g_x, g_y), for slope; default (0, 0)), ``height`` and ``width``
    (h, w, m, for seamount; default 10 and 10, w > 0). See the module docstring for the
    shapes.

    Parameters
    ----------
    shape : {"flat", "slope", "v", "seamount"}
        One of SURFACE_SHAPES.
    x : array_like, shape (nx,)
        The grid's x axis, m, finite.
    y : array_like, shape (ny,)
        The grid's y axis, m, finite.
    elevation : float, default 0.0
        z0, m.
    origin : tuple of two float, default (0.0, 0.0)
        (x0, y0), m.

    Returns
    -------
    SurfaceDomain
        z_b(x, y) of the shape on the grid, m.
    """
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
    return SurfaceDomain(x, y, elevation + z)
