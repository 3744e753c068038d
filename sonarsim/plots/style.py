"""What every figure of sonarsim shares: the Agg canvas (no display, no global backend
change), the resolution, and the colours and traces of the vehicles."""

from pathlib import Path

import numpy as np
from matplotlib import colormaps
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure

DPI = 120
FAMILY_ABOVE = 10
"""Fleets larger than this are drawn as one family (a colour map by vehicle index, one
collection per panel, no per-vehicle legend): one artist per vehicle does not scale."""


def figure_and_axes(*, width=6.4, height=4.0, **subplots):
    figure = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(figure)
    return figure, figure.subplots(**subplots)


def mosaic_figure(layout, *, width, height):
    """A figure and its axes by name, laid out as ``layout`` (Figure.subplot_mosaic)."""
    figure = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(figure)
    return figure, figure.subplot_mosaic(layout)


def save(figure, path):
    path = Path(path)
    figure.savefig(path, dpi=DPI)
    return path


def single_panel(path, draw, *args):
    figure, ax = figure_and_axes()
    draw(ax, *args)
    return save(figure, path)


def series_colour(i):
    """A distinct colour for each of the first ten series (tab10)."""
    return colormaps["tab10"](i % 10)


def vehicle_colours(n_vehicles):
    """One colour per vehicle: tab10 up to FAMILY_ABOVE vehicles, else a map by index."""
    if n_vehicles <= FAMILY_ABOVE:
        return [series_colour(i) for i in range(n_vehicles)]
    return list(colormaps["turbo"](np.linspace(0.05, 0.95, n_vehicles)))


def vehicle_traces(ax, time, values, *, widths=0.8, label):
    """One line per vehicle (column of ``values``); one LineCollection for a large fleet."""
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
