"""The figure of a mission on the plane: the seabed with the vehicles' tracks, the coverage on
the true surface (P / C*), the error e(t), the least distance between two vehicles and the
credited coverage over time."""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

import matplotlib
import matplotlib.ticker
import numpy as np

from sonarsim.errors import SonarsimInputError
from sonarsim.plots.style import figure_and_axes, mosaic_figure, save, vehicle_colours

if TYPE_CHECKING:
    from matplotlib.figure import Figure
    from numpy.typing import ArrayLike

    from dyncov import CoverageHistory, SurfaceDomain
    from sonarsim.products.swath import GriddedDepth, MosaicImages, SwathMosaic
    from sonarsim.seabed.bathymetry import Georeference

TRACK_VERTICES = 4000
"""At most this many vertices per drawn track."""
SNAPSHOT_PANELS = 4
"""Panels of the credited coverage over time."""


def plot_planar_mission(path: str | os.PathLike, surface: SurfaceDomain,
                        history: CoverageHistory, coverage: ArrayLike, c_star: float, *,
                        collision_distance: float | None = None,
                        time_lower_bound: float | None = None,
                        georeference: Georeference | None = None) -> Path:  # fmt: skip
    """Write the figure of a planar mission (:func:`planar_mission_figure`) to ``path`` (PNG).

    Parameters
    ----------
    path : str or os.PathLike
        The PNG to write.
    surface : dyncov.SurfaceDomain
        The true surface.
    history : dyncov.CoverageHistory
        Of a planar run.
    coverage : array_like, shape (M,)
        The coverage on the true surface, units of P (NaN at points not checked).
    c_star : float
        The required coverage C*, units of P.
    collision_distance : float or None
        m, d_min drawn on the separation panel.
    time_lower_bound : float or None
        s, a lower bound on the time to cover, drawn on e(t).
    georeference : Georeference or None
        Where the local frame lies (map coordinates beside local metres with a CRS).

    Returns
    -------
    Path
        ``path``.
    """
    figure = planar_mission_figure(
        surface, history, coverage, c_star, collision_distance=collision_distance,
        time_lower_bound=time_lower_bound, georeference=georeference,
    )  # fmt: skip
    return save(figure, path)


def planar_mission_figure(surface: SurfaceDomain, history: CoverageHistory,
                          coverage: ArrayLike, c_star: float, *,
                          collision_distance: float | None = None,
                          time_lower_bound: float | None = None,
                          georeference: Georeference | None = None) -> Figure:  # fmt: skip
    """The figure of a planar mission (on an Agg canvas): the seabed and tracks, P / C* on
    the true surface, e(t), the least separation, and a row of the controller's credited
    P / C* at four times (its snapshots).

    Parameters
    ----------
    surface : dyncov.SurfaceDomain
        The true surface.
    history : dyncov.CoverageHistory
        Of a planar run (positions (T, N, 2) m, separation (T,) m).
    coverage : array_like, shape (M,)
        The coverage on the true surface (e.g. recomputed from the tracks with
        MillsCrossSensor.track_coverage), units of P; NaN at points not checked
        (sonarsim.coverage.check_coverage's sample: the credited map is drawn then).
    c_star : float
        > 0, the required coverage C*, units of P.
    collision_distance : float or None
        m, d_min drawn on the separation panel.
    time_lower_bound : float or None
        s, a lower bound on the time to cover, drawn on e(t).
    georeference : Georeference or None
        Where the local frame lies; with a CRS, the seabed panel shows easting and northing
        beside local metres.

    Returns
    -------
    matplotlib.figure.Figure
        The figure, to show in a notebook or save.

    Raises
    ------
    SonarsimInputError
        ``history`` is not a planar run's, or ``coverage`` does not have one value per
        surface point.
    """
    if history.separation is None or np.ndim(history.positions) != 3:
        raise SonarsimInputError("a planar mission figure needs a planar run (positions (T, N, 2))")
    coverage = np.asarray(coverage, dtype=np.float64)
    if coverage.shape != (surface.size,):
        raise SonarsimInputError(
            f"coverage has shape {coverage.shape}; the surface has {surface.size} points"
        )
    panels = [f"s{k}" for k in range(SNAPSHOT_PANELS)]
    half = SNAPSHOT_PANELS // 2
    figure, axes = mosaic_figure(
        [["seabed"] * half + ["ratio"] * half, ["error"] * half + ["separation"] * half, panels],
        width=10.0, height=10.5,
    )  # fmt: skip
    extent = surface.bounds
    seabed, ratio, error, separation = (axes[k] for k in ("seabed", "ratio", "error", "separation"))

    image = seabed.imshow(surface.z, origin="lower", extent=extent, cmap="viridis", aspect="equal")
    figure.colorbar(image, ax=seabed, label="seabed elevation z_b, m")
    stride = max(1, history.positions.shape[0] // TRACK_VERTICES)
    colours = vehicle_colours(history.positions.shape[1])
    for i, colour in enumerate(colours):
        track = history.positions[::stride, i]
        seabed.plot(track[:, 0], track[:, 1], color=colour, lw=0.7)
        seabed.plot(*history.positions[0, i], "o", color=colour, ms=4)
        seabed.plot(*history.positions[-1, i], "s", color=colour, ms=4)
    seabed.set(xlabel="x, m", ylabel="y, m", title="Seabed and tracks (o start, s end)")

    complete = bool(np.all(np.isfinite(coverage)))
    # the full model's map where every point was checked; else the credited map (which the
    # full model is never below), and the least of the checked points
    shown = (coverage if complete else history.coverage).reshape(surface.shape) / c_star
    least = float(np.nanmin(coverage) / c_star)
    top = max(1.5, float(np.quantile(shown, 0.99)))
    shade = ratio.imshow(
        shown, origin="lower", extent=extent, cmap="magma", vmin=0.0, vmax=top, aspect="equal"
    )
    below = bool(np.nanmin(shown) < 1.0)
    if below:  # a contour only where some of the map is below C*
        ratio.contour(surface.x, surface.y, shown, levels=[1.0], colors="cyan", linewidths=0.8)
    if complete:
        figure.colorbar(shade, ax=ratio, label="P / C* on the true surface")
        title = f"Coverage: least {least:.3f} C*" + (" (cyan: P = C*)" if below else "")
    else:
        figure.colorbar(shade, ax=ratio, label="credited P / C* (the full model's is not less)")
        checked = np.isfinite(coverage)
        title = (
            f"Credited coverage\n(full model at {np.count_nonzero(checked):,} points: "
            f"least {least:.3f} C*)"
        )
    ratio.set(xlabel="x, m", ylabel="y, m", title=title)

    positive = history.error > 0
    error.semilogy(history.time[positive], history.error[positive], color="k", lw=1.0)
    if history.time_to_cover is not None:
        error.axvline(history.time_to_cover, color="0.5", ls="--", lw=0.8, label="e = 0")
    if time_lower_bound is not None and np.isfinite(time_lower_bound):
        error.axvline(time_lower_bound, color="tab:blue", ls=":", lw=1.0, label="lower bound")
        error.legend(loc="lower left")
    error.set(
        xlabel="time, s",
        ylabel="e(t)",
        title="Coverage error"
        + (
            f" (e = 0 at {history.time_to_cover:.1f} s)"
            if history.time_to_cover is not None
            else " (not covered)"
        ),
    )
    error.grid(True, which="both", alpha=0.3)

    finite = np.isfinite(history.separation)
    separation.plot(history.time[finite], history.separation[finite], color="k", lw=0.8)
    if collision_distance:
        separation.axhline(collision_distance, color="r", ls="--", lw=0.8, label="d_min")
        separation.legend()
    least = float(np.min(history.separation[finite])) if np.any(finite) else float("nan")
    separation.set(
        xlabel="time, s",
        ylabel="least pairwise distance, m",
        title=f"Separation: least {least:.2f} m" if np.any(finite) else "Separation: one vehicle",
    )
    separation.grid(True, alpha=0.3)
    _snapshots(figure, [axes[k] for k in panels], surface, history, c_star, top)
    _map_coordinates(seabed, georeference)
    return figure


def _snapshots(figure, axes, surface, history, c_star, top):
    """The controller's credited P / C* at evenly spread snapshot times up to the end, on the
    colour scale 0 to ``top`` of the coverage panel, with their axes (m) and one colourbar."""
    count = history.snapshot_time.size
    chosen = np.unique(np.linspace(0, count - 1, len(axes) + 1).round().astype(int))[-len(axes) :]
    image = None
    for i, (ax, k) in enumerate(zip(axes, chosen, strict=False)):
        image = ax.imshow(
            history.snapshots[k].reshape(surface.shape) / c_star, origin="lower",
            extent=surface.bounds, cmap="magma", vmin=0.0, vmax=top, aspect="equal",
        )  # fmt: skip
        ax.set_title(f"credited at t = {history.snapshot_time[k]:.1f} s", fontsize=8)
        ax.set_xlabel("x, m", fontsize=7)
        ax.tick_params(labelsize=6, labelleft=i == 0)
    axes[0].set_ylabel("y, m", fontsize=7)
    for ax in axes[len(chosen) :]:
        ax.set_axis_off()
    if image is not None:
        figure.colorbar(image, ax=list(axes), label="credited P / C*", shrink=0.8)


def _map_coordinates(ax, georeference):
    """Secondary axes in the survey's map coordinates (the file's CRS), beside local metres."""
    if georeference is None or not georeference.crs:
        return
    east, north = (float(v) for v in georeference.origin)
    top = ax.secondary_xaxis("top", functions=(lambda x: x + east, lambda e: e - east))
    right = ax.secondary_yaxis("right", functions=(lambda y: y + north, lambda n: n - north))
    top.set_xlabel("easting, m (the file's CRS)", fontsize=7)
    right.set_ylabel("northing, m", fontsize=7)
    whole_metres = matplotlib.ticker.FuncFormatter(lambda value, _: f"{value:.0f}")
    top.xaxis.set_major_formatter(whole_metres)  # no offset: the coordinates as they are
    right.yaxis.set_major_formatter(whole_metres)
    for axis in (top, right):
        axis.tick_params(labelsize=6)


def plot_planar_products(
    path: str | os.PathLike,
    surface: SurfaceDomain,
    gridded: GriddedDepth,
    mosaic: MosaicImages | SwathMosaic,
    elevation: Callable[[np.ndarray, np.ndarray], np.ndarray],
    *,
    georeference: Georeference | None = None,
) -> Path:
    """Write the survey's products to ``path`` (PNG): the elevation (bathymetry) and
    backscatter mosaics and the gridded estimate's error against the true surface (m), each
    in plan view.

    Parameters
    ----------
    path : str or os.PathLike
        The PNG to write.
    surface : dyncov.SurfaceDomain
        The true surface (its rectangle frames the panels).
    gridded : GriddedDepth
        The gridded soundings (sonarsim.products.GriddedDepth), m.
    mosaic : MosaicImages or SwathMosaic
        The elevation (m) and backscatter (dB) mosaics (sonarsim.products.SwathMosaic, or the
        finished MosaicImages a PlanarMissionResult holds).
    elevation : callable
        ``elevation(x, y) -> z``, m, the true surface.
    georeference : Georeference or None
        Where the local frame lies; with a CRS, the mosaics show easting and northing beside
        local metres.

    Returns
    -------
    Path
        ``path``.
    """
    figure, axes = figure_and_axes(width=15.0, height=4.8, nrows=1, ncols=3)
    depth, backscatter, error = axes
    extent = surface.bounds
    for axis, name, label, cmap in (
        (depth, "elevation", "mosaic elevation z*, m (z up)", "viridis"),
        (backscatter, "backscatter", "mosaic backscatter 20 log10 s*, dB", "gray"),
    ):
        image = axis.imshow(
            mosaic.image(name), origin="lower", aspect="equal", cmap=cmap,
            extent=(mosaic.x[0], mosaic.x[-1], mosaic.y[0], mosaic.y[-1]),
        )  # fmt: skip
        figure.colorbar(image, ax=axis, label=label)
    grid_x, grid_y = np.meshgrid(gridded.x, gridded.y)
    difference = gridded.z - elevation(grid_x, grid_y)
    limit = float(np.nanpercentile(np.abs(difference), 99)) if np.any(gridded.count) else 1.0
    colours = matplotlib.colormaps["RdBu_r"].with_extremes(bad="0.55")  # grey: no sounding
    image = error.imshow(
        difference, origin="lower", aspect="equal", cmap=colours, vmin=-limit, vmax=limit,
        extent=(gridded.x[0], gridded.x[-1], gridded.y[0], gridded.y[-1]),
    )  # fmt: skip
    largest = float(np.nanmax(np.abs(difference))) if np.any(gridded.count) else 0.0
    figure.colorbar(
        image, ax=error, extend="both" if largest > limit else "neither",
        label="gridded z* - true z_b, m",
    )  # fmt: skip
    error.set_title(
        f"depth error: RMSE {gridded.rmse(elevation):.3f} m, largest {largest:.2f} m\n"
        f"grey: no sounding ({100 * np.mean(gridded.count == 0):.1f} % of cells)",
        fontsize=10,
    )
    depth.set_title("bathymetry mosaic")
    backscatter.set_title("backscatter mosaic")
    for axis in axes:
        axis.set_xlim(extent[0], extent[1])
        axis.set_ylim(extent[2], extent[3])
        axis.set_xlabel("x, m")
        axis.set_ylabel("y, m")
    for axis in (depth, backscatter):  # the mosaics, as a GIS would place them
        _map_coordinates(axis, georeference)
    return save(figure, path)
