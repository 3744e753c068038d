"""What every figure of sonarsim shares: the Agg canvas (no display, no global backend
change), the resolution, and the colours and traces of the vehicles."""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from matplotlib import colormaps
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from numpy.typing import ArrayLike

DPI = 120
FAMILY_ABOVE = 10
"""Fleets larger than this are drawn as one family (a colour map by vehicle index, one
collection per panel, no per-vehicle legend): one artist per vehicle does not scale."""


def figure_and_axes(
    *, width: float = 6.4, height: float = 4.0, **subplots: object
) -> tuple[Figure, Axes | np.ndarray]:
    """A figure on an Agg canvas (constrained layout) and its axes.

    The keywords other than the size are Figure.subplots's (nrows, ncols, sharex, ...).

    Parameters
    ----------
    width : float
        The figure's width, inches.
    height : float
        The figure's height, inches.

    Returns
    -------
    figure : matplotlib.figure.Figure
        The figure.
    axes : Axes or ndarray of Axes
        One Axes, or an array of them for several rows or columns.
    """
    figure = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(figure)
    return figure, figure.subplots(**subplots)


def mosaic_figure(
    layout: list[list[str]], *, width: float, height: float
) -> tuple[Figure, dict[str, Axes]]:
    """A figure and its axes by name, laid out as ``layout`` (Figure.subplot_mosaic).

    Parameters
    ----------
    layout : list of list of str
        The panels' names, row by row (a name repeated spans cells).
    width : float
        The figure's width, inches.
    height : float
        The figure's height, inches.

    Returns
    -------
    figure : matplotlib.figure.Figure
        The figure, on an Agg canvas.
    axes : dict of str to Axes
        Panel name -> its Axes.
    """
    figure = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(figure)
    return figure, figure.subplot_mosaic(layout)


def save(figure: Figure, path: str | os.PathLike) -> Path:
    """Write ``figure`` to ``path`` at DPI dots per inch.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        The figure.
    path : str or os.PathLike
        The file (its suffix picks the format: .png).

    Returns
    -------
    Path
        ``path``.
    """
    path = Path(path)
    figure.savefig(path, dpi=DPI)
    return path


def single_panel(path: str | os.PathLike, draw: Callable[..., None], *args: object) -> Path:
    """Write a one-panel figure drawn by ``draw(ax, *args)`` to ``path``.

    Parameters
    ----------
    path : str or os.PathLike
        The PNG to write.
    draw : callable
        ``draw(ax, *args)`` draws into the figure's one Axes.

    Returns
    -------
    Path
        ``path``.
    """
    figure, ax = figure_and_axes()
    draw(ax, *args)
    return save(figure, path)


def series_colour(i: int) -> tuple[float, float, float, float]:
    """A distinct colour for each of the first ten series (tab10).

    Parameters
    ----------
    i : int
        The series' index (the colours repeat every ten).

    Returns
    -------
    tuple of float
        RGBA, each in [0, 1].
    """
    return colormaps["tab10"](i % 10)


def vehicle_colours(n_vehicles: int) -> list:
    """One colour per vehicle: tab10 up to FAMILY_ABOVE vehicles, else a map by index.

    Parameters
    ----------
    n_vehicles : int
        The fleet's size.

    Returns
    -------
    list
        One RGBA colour per vehicle.
    """
    if n_vehicles <= FAMILY_ABOVE:
        return [series_colour(i) for i in range(n_vehicles)]
    return list(colormaps["turbo"](np.linspace(0.05, 0.95, n_vehicles)))


def vehicle_traces(
    ax: Axes,
    time: np.ndarray,
    values: np.ndarray,
    *,
    widths: float | ArrayLike = 0.8,
    label: str,
) -> None:
    """One line per vehicle (column of ``values``); one LineCollection for a large fleet.

    Parameters
    ----------
    ax : Axes
        Where to draw.
    time : ndarray, shape (T,)
        The x of every trace, s.
    values : ndarray, shape (T, N)
        One column per vehicle, in its unit (m, m/s).
    widths : float or array_like
        Line width, points: one for all, or one per vehicle (a large fleet's are 0.6).
    label : str
        Legend label prefix: vehicle i is "{label}{i + 1}"; a large fleet's one family says
        how many vehicles.
    """
    n_vehicles = values.shape[1]
    colours = vehicle_colours(n_vehicles)
    if n_vehicles > FAMILY_ABOVE:
        stride = max(1, time.shape[0] // 4000)  # a few thousand vertices per trace are enough
        segments = [
            np.column_stack([time[::stride], values[::stride, i]]) for i in range(n_vehicles)
        ]
        family = f"{label} of {n_vehicles} vehicles (colour: index)"
        ax.add_collection(LineCollection(segments, colors=colours, linewidths=0.6, label=family))
        ax.autoscale_view()
        return
    widths = np.broadcast_to(widths, (n_vehicles,))
    for i in range(n_vehicles):
        ax.plot(time, values[:, i], color=colours[i], lw=widths[i], label=f"{label}{i + 1}")
