"""The paper's figures (matplotlib, Agg canvas: no display and no global backend change)."""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from matplotlib import colormaps
from matplotlib.collections import PolyCollection

from dyncov import Mode
from sonarsim.acoustics.array import LineArray
from sonarsim.plots.style import (
    FAMILY_ABOVE,
    figure_and_axes,
    save,
    series_colour,
    single_panel,
    vehicle_colours,
    vehicle_traces,
)

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from sonarsim.missions.result import LineMissionResult, MissionResult

OVERLAP_BELOW = 1e-3
"""m: vehicles closer than this after the start-up overlap on a figure's scale."""


def _overlap_note(ax, result):
    """Say so on the figure when the fleet has collapsed (traces drawn over one another)."""
    gap = result.min_separation
    if np.isfinite(gap) and gap < OVERLAP_BELOW:
        n_vehicles = result.positions.shape[1]
        if n_vehicles == 2:
            what = "the vehicles are"
            why = "the fleet has collapsed into one vehicle; drawn widest first"
        else:
            what = "two of the vehicles are"
            why = "drawn widest first" if n_vehicles <= FAMILY_ABOVE else "one line seen"
        low, high = ax.get_ylim()
        ax.set_ylim(low, high + 0.3 * (high - low))  # a band above the traces for the note
        ax.text(
            0.5, 0.97,
            f"{what} {gap:.3g} m apart after 10 s: their traces lie on one "
            f"another\n({why})",
            transform=ax.transAxes, ha="center", va="top", fontsize=7,
            bbox=dict(facecolor="lightyellow", edgecolor="tab:red", lw=0.6),
        )  # fmt: skip


def _collapse_widths(result):
    """Widest first, so that vehicles on one another stay visible as nested lines."""
    n_vehicles = result.positions.shape[1]
    if n_vehicles > FAMILY_ABOVE or not (result.min_separation < OVERLAP_BELOW):
        return 0.8
    return np.linspace(3.5, 0.8, n_vehicles)


def draw_beam_pattern(ax: Axes, array: LineArray) -> None:
    """Fig. 3's panel: 20 log10 (``abs(BP)`` / Ns) (dB) against the arrival angle β (deg),
    steering 0, with the first nulls, the -3 dB level and the highest sidelobe.

    Parameters
    ----------
    ax : Axes
        Where to draw.
    array : LineArray
        The array whose beam pattern is drawn.
    """
    beta = np.radians(np.linspace(-90.0, 90.0, 7201))
    value = array.pattern(beta)[0]
    level = 20.0 * np.log10(np.maximum(np.abs(value) / array.n_elements, 1e-6))
    ax.plot(np.degrees(beta), level, color="k", lw=1.0)
    null = math.degrees(math.asin(min(1.0, array.wavelength / (array.n_elements * array.spacing))))
    for sign in (-1, 1):
        ax.axvline(sign * null, color="tab:red", lw=0.7, ls=":")
    outside = np.abs(np.degrees(beta)) > null
    sidelobe = float(level[outside].max())
    ax.axhline(-3.0, color="tab:blue", lw=0.7, ls="--", label="-3 dB")
    ax.axhline(
        sidelobe, color="tab:gray", lw=0.7, ls="--", label=f"highest sidelobe {sidelobe:.2f} dB"
    )
    ax.set(xlim=(-90, 90), ylim=(-60, 3), xlabel="arrival angle β (deg)", ylabel="|BP| / Ns (dB)")
    ax.set_title(
        f"Beam pattern, Ns = {array.n_elements}, d = {array.spacing * 1e3:g} mm, "
        f"f = {array.frequency / 1e3:g} kHz (first null ±{null:.3f}°)",
        fontsize=9,
    )
    ax.legend(loc="upper right", fontsize=8)


def plot_beam_pattern(path: str | os.PathLike, array: LineArray | None = None) -> Path:
    """Fig. 3: 20 log10 ``abs(BP)`` / Ns against the arrival angle, steering 0.

    Parameters
    ----------
    path : str or os.PathLike
        The PNG to write.
    array : LineArray or None
        The array (None: the paper's, ``LineArray()``).

    Returns
    -------
    Path
        ``path``.
    """
    return single_panel(path, draw_beam_pattern, array or LineArray())


def draw_deployment(ax: Axes, result: LineMissionResult) -> None:
    """Fig. 4's panel: the seabed (domain D), the vehicles' line and the initial positions,
    each vehicle's beam wedge drawn 5x the -3 dB half-width; x and z in m.

    Parameters
    ----------
    ax : Axes
        Where to draw.
    result : LineMissionResult
        A line mission's result (sonarsim.run_mission, or read back with sonarsim.open_run).
    """
    scenario = result.scenario
    x, z = result.domain_x, result.domain_z
    line = scenario.fleet.line_height
    ax.fill_between(x, z, z.min() - 1.0, color="tan", alpha=0.5, lw=0)
    ax.plot(x, z, color="saddlebrown", lw=1.5, label="seabed (domain D)")
    ax.plot(
        [scenario.fleet.line_start, scenario.fleet.line_end],
        [line, line],
        color="k",
        lw=0.8,
        label="vehicles' line",
    )
    array = scenario.line_array()
    half_width = math.asin(0.443 * array.wavelength / (array.n_elements * array.spacing))
    start = result.positions[0]
    depth = line - np.interp(start, x, z)
    reach = depth * math.tan(5 * half_width)
    colours = vehicle_colours(start.shape[0])
    wedges = [
        [(q, line), (q - r, line - d), (q + r, line - d)]
        for q, r, d in zip(start, reach, depth, strict=True)
    ]
    ax.add_collection(PolyCollection(wedges, facecolors=colours, alpha=0.25, linewidths=0))
    if start.shape[0] > FAMILY_ABOVE:
        ax.scatter(start, np.full_like(start, line), c=colours, marker="v", s=30, zorder=3,
                   label=f"{start.shape[0]} vehicles (colour: index)")  # fmt: skip
    else:
        for i, q in enumerate(start):
            ax.plot(q, line, marker="v", ms=10, color=colours[i], ls="", label=f"vehicle {i + 1}")
    ax.set(xlabel="x (m)", ylabel="z (m)", ylim=(z.min() - 1.0, line + 2.0))
    ax.set_title("Initial deployment (beam wedge drawn 5× the -3 dB half-width)", fontsize=9)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7)  # off the data


def plot_deployment(path: str | os.PathLike, result: LineMissionResult) -> Path:
    """Fig. 4: seabed, vehicles' line and the initial positions.

    Parameters
    ----------
    path : str or os.PathLike
        The PNG to write.
    result : LineMissionResult
        A line mission's result (sonarsim.run_mission, or read back with sonarsim.open_run).

    Returns
    -------
    Path
        ``path``.
    """
    return single_panel(path, draw_deployment, result)


def draw_controls(ax: Axes, result: LineMissionResult) -> None:
    """Fig. 5's upper panel: the control effort u_i(t) of every vehicle, m/s, against time, s.

    Parameters
    ----------
    ax : Axes
        Where to draw.
    result : LineMissionResult
        A line mission's result (sonarsim.run_mission, or read back with sonarsim.open_run).
    """
    vehicle_traces(ax, result.time, result.controls, widths=_collapse_widths(result), label="u")
    ax.set(xlabel="time (s)", ylabel="control u_i (m/s)")
    ax.set_title("Control effort", fontsize=9)
    ax.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=7)


def draw_positions(ax: Axes, result: LineMissionResult) -> None:
    """Fig. 5's lower panel: the positions q_i(t), m, against time, s, thick where a vehicle
    is in the perturbation law (8), with a note when vehicles lie on one another.

    Parameters
    ----------
    ax : Axes
        Where to draw.
    result : LineMissionResult
        A line mission's result (sonarsim.run_mission, or read back with sonarsim.open_run).
    """
    vehicle_traces(ax, result.time, result.positions, widths=_collapse_widths(result), label="q")
    title = "Positions"
    perturbing = np.any(result.modes == Mode.PERTURBATION)
    n_vehicles = result.positions.shape[1]
    if n_vehicles <= FAMILY_ABOVE and perturbing:
        # one bar a vehicle beneath the traces, over the intervals of the perturbation law
        colours = vehicle_colours(n_vehicles)
        low, high = float(np.min(result.positions)), float(np.max(result.positions))
        height = 0.04 * max(high - low, 1e-9)
        dt = float(result.time[1] - result.time[0]) if result.time.size > 1 else 1.0
        for i in range(n_vehicles):
            on = np.diff(np.concatenate(([0], (result.modes[:, i] == Mode.PERTURBATION), [0])))
            starts, ends = np.flatnonzero(on == 1), np.flatnonzero(on == -1)
            spans = [(result.time[a], (b - a) * dt) for a, b in zip(starts, ends, strict=True)]
            ax.broken_barh(spans, (low - (i + 1.5) * height * 1.3, height), color=colours[i])
        title = "Positions (bars beneath: perturbation law (8), one a vehicle)"
    ax.set(xlabel="time (s)", ylabel="position q_i (m)")
    ax.set_title(title, fontsize=9)
    _overlap_note(ax, result)


def plot_controls(path: str | os.PathLike, result: LineMissionResult) -> Path:
    """Fig. 5: control effort u_i(t), with the positions and modes beneath.

    Parameters
    ----------
    path : str or os.PathLike
        The PNG to write.
    result : LineMissionResult
        A line mission's result (sonarsim.run_mission, or read back with sonarsim.open_run).

    Returns
    -------
    Path
        ``path``.
    """
    figure, (top, bottom) = figure_and_axes(height=5.5, nrows=2, sharex=True)
    draw_controls(top, result)
    top.tick_params(labelbottom=True)  # the shared time axis labelled on both panels
    draw_positions(bottom, result)
    return save(figure, path)


def draw_error(ax: Axes, result: LineMissionResult) -> None:
    """Fig. 6's panel: the normalised error e(t) against time (s), with the time to cover,
    the dwell-time limit (LP) and, when known, the energy bound (s).

    Parameters
    ----------
    ax : Axes
        Where to draw.
    result : LineMissionResult
        A line mission's result (sonarsim.run_mission, or read back with sonarsim.open_run).
    """
    ax.plot(result.time, result.error, color="k", lw=1.0, label="e(t)")
    if result.time_to_cover is not None:
        ax.axvline(
            result.time_to_cover,
            color="tab:green",
            ls="--",
            lw=0.8,
            label=f"e = 0 at {result.time_to_cover:.1f} s",
        )
    ax.axvline(
        result.time_lower_bound,
        color="tab:red",
        ls=":",
        lw=0.8,
        label=f"dwell-time limit (LP) {result.time_lower_bound:.1f} s",
    )
    if np.isfinite(result.energy_bound):
        ax.axvline(
            result.energy_bound,
            color="tab:purple",
            ls="-.",
            lw=0.8,
            label=f"energy bound {result.energy_bound:.1f} s",
        )
    ax.set(xlabel="time (s)", ylabel="normalised error e", ylim=(0, 1.05))
    on = " (on the estimated seabed: what the controller credited)" if result.imaging else ""
    ax.set_title(f"Coverage error{on}", fontsize=9)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7)  # off the lines


def plot_error(path: str | os.PathLike, result: LineMissionResult) -> Path:
    """Fig. 6: the normalised error e(t).

    Parameters
    ----------
    path : str or os.PathLike
        The PNG to write.
    result : LineMissionResult
        A line mission's result (sonarsim.run_mission, or read back with sonarsim.open_run).

    Returns
    -------
    Path
        ``path``.
    """
    return single_panel(path, draw_error, result)


def snapshot_indices(snapshot_time: np.ndarray, count: int = 5) -> np.ndarray:
    """Indices of ``count`` snapshots spread evenly over the run (first and last included).

    Parameters
    ----------
    snapshot_time : ndarray, shape (K,)
        The snapshots' times, s, increasing.
    count : int
        How many to pick (fewer when snapshots coincide).

    Returns
    -------
    ndarray of int
        Distinct indices into ``snapshot_time``, increasing.
    """
    wanted = np.linspace(snapshot_time[0], snapshot_time[-1], count)
    return np.unique(np.searchsorted(snapshot_time, wanted).clip(0, len(snapshot_time) - 1))


COVERAGE_FLOOR = 1e-3
"""P / C* below this is drawn at it on Fig. 7's log axis (P = 0 before the first pass)."""


def draw_coverage(ax: Axes, result: LineMissionResult) -> None:
    """P / C* on a log axis (so that P >= C* everywhere is visible at a glance), the snapshots
    in a sequential map from early (light) to late (dark), the final least P / C* marked.

    Parameters
    ----------
    ax : Axes
        Where to draw.
    result : LineMissionResult
        A line mission's result (sonarsim.run_mission, or read back with sonarsim.open_run).
    """
    picks = snapshot_indices(result.snapshot_time)
    colours = colormaps["viridis_r"](np.linspace(0.15, 1.0, len(picks)))
    for colour, k in zip(colours, picks, strict=True):
        ax.plot(
            result.domain_x,
            np.maximum(result.snapshots[k] / result.c_star, COVERAGE_FLOOR),
            color=colour,
            lw=1.0,
            label=f"t = {result.snapshot_time[k]:.4g} s",
        )
    ax.axhline(1.0, color="tab:red", ls="--", lw=0.8, label="C*")
    final = result.true_coverage / result.c_star
    if result.imaging is not None:  # the snapshots are what the controller credited
        ax.plot(result.domain_x, np.maximum(final, COVERAGE_FLOOR), color="k", ls=":", lw=1.0,
                label="on the true seabed, at the end")  # fmt: skip
    least = int(np.argmin(final))
    ax.plot(
        result.domain_x[least],
        max(final[least], COVERAGE_FLOOR),
        "o",
        ms=5,
        mfc="none",
        color="tab:red",
        label=f"least at the end{' (true seabed)' if result.imaging is not None else ''}: "
        f"{final[least]:.3f} C* (x = {result.domain_x[least]:.2f} m)",
    )
    ax.set_yscale("log")
    ax.set(xlabel="x (m)", ylabel=f"P / C* (log; below {COVERAGE_FLOOR:g} drawn at it)")
    ax.set_title("Effective coverage at several times", fontsize=9)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7)  # off the curves
    _draw_final_close_up(ax, result.domain_x, final, result.imaging is not None)


CLOSE_UP_SPAN = 0.02
"""Fig. 7's linear close-up spans at least C* (1 +- this)."""


def _draw_final_close_up(ax, x, final, on_true_seabed):
    """A linear inset of the final P / C* around 1, where the log axis hides a deficit of a
    fraction of a per cent; the points below C* marked (on the true seabed with imaging)."""
    inset = ax.inset_axes([0.2, 0.12, 0.5, 0.3])
    below = final < 1.0 - 1e-9
    low = min(1.0 - CLOSE_UP_SPAN, float(np.min(final)) - 0.2 * CLOSE_UP_SPAN)
    inset.plot(x, final, color="k", lw=0.7)
    inset.axhline(1.0, color="tab:red", ls="--", lw=0.6)
    if np.any(below):
        inset.plot(x[below], final[below], "o", ms=2.5, color="tab:red", ls="")
    inset.set_ylim(low, 1.0 + CLOSE_UP_SPAN)
    inset.tick_params(labelsize=6)
    where = "true seabed" if on_true_seabed else "seabed"
    count = f"{np.count_nonzero(below)} points below C* (red)" if np.any(below) else "none below C*"
    inset.set_title(f"at the end, linear, {where}: {count}", fontsize=6)


def plot_coverage(path: str | os.PathLike, result: LineMissionResult) -> Path:
    """Fig. 7: P(x, t) at several times, against C*.

    Parameters
    ----------
    path : str or os.PathLike
        The PNG to write.
    result : LineMissionResult
        A line mission's result (sonarsim.run_mission, or read back with sonarsim.open_run).

    Returns
    -------
    Path
        ``path``.
    """
    return single_panel(path, draw_coverage, result)


def plot_summary(path: str | os.PathLike, result: LineMissionResult) -> Path:
    """Deployment, error, controls and coverage of one run on one page.

    Parameters
    ----------
    path : str or os.PathLike
        The PNG to write.
    result : LineMissionResult
        A line mission's result (sonarsim.run_mission, or read back with sonarsim.open_run).

    Returns
    -------
    Path
        ``path``.
    """
    figure, axes = figure_and_axes(width=11.0, height=7.5, nrows=2, ncols=2)
    draw_deployment(axes[0, 0], result)
    draw_error(axes[0, 1], result)
    draw_positions(axes[1, 0], result)
    draw_coverage(axes[1, 1], result)
    return save(figure, path)


def plot_error_comparison(path: str | os.PathLike, results: Mapping[str, MissionResult]) -> Path:
    """e(t) of several strategies on one scenario against their common dwell-time limit.

    Parameters
    ----------
    path : str or os.PathLike
        The PNG to write.
    results : mapping of str to MissionResult
        Label -> MissionResult (same scenario and fleet size); the dwell-time limit drawn is
        the last one's ``time_lower_bound``, s.

    Returns
    -------
    Path
        ``path``.
    """
    figure, ax = figure_and_axes()
    limit = None
    for i, (label, result) in enumerate(results.items()):
        done = (
            f"e = 0 at {result.time_to_cover:.1f} s"
            if result.time_to_cover is not None
            else "not covered"
        )
        ax.plot(result.time, result.error, color=series_colour(i), lw=1.0, label=f"{label}: {done}")
        limit = result.time_lower_bound
    ax.axvline(limit, color="tab:red", ls=":", lw=0.8, label=f"dwell-time limit (LP) {limit:.1f} s")
    ax.set(xlabel="time (s)", ylabel="normalised error e", ylim=(0, 1.05), xscale="log")
    ax.set_title("Coverage error: the paper's laws and the coverage-front law", fontsize=9)
    ax.legend(loc="lower left", fontsize=7)
    return save(figure, path)
