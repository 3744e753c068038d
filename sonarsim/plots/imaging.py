"""The imaging figures: Fig. 8 (actual vs estimated profile) and the mosaic of range images."""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from matplotlib import colormaps
from matplotlib.patches import Patch

from sonarsim.acoustics.detection import DETECTOR_TABLE
from sonarsim.plots.style import figure_and_axes, save

if TYPE_CHECKING:
    from sonarsim.missions.result import LineMissionResult


def plot_profile(path: str | os.PathLike, result: LineMissionResult) -> Path:
    """Fig. 8: the actual seabed against the profile estimated from the soundings.

    The soundings, the median per cell with its spread, the profile line and its kinks (an
    inset shows the first kink up close); x and z in m.

    Parameters
    ----------
    path : str or os.PathLike
        The PNG to write.
    result : LineMissionResult
        A line mission's result with imaging in the loop (``result.imaging`` not None).

    Returns
    -------
    Path
        ``path``.
    """
    imaging = result.imaging
    figure, ax = figure_and_axes(width=8.6, height=4.4)
    valid = np.isfinite(imaging.sounding_x)
    ax.plot(
        imaging.sounding_x[valid],
        imaging.sounding_z[valid],
        ".",
        ms=1.0,
        color="0.7",
        label=_soundings_label(valid, result.scenario.imaging.detector),
        rasterized=True,
    )
    ax.plot(result.domain_x, result.domain_z, color="saddlebrown", lw=1.5, label="actual seabed")
    profile = imaging.profile
    filled = profile.count > 0
    ax.errorbar(
        profile.x[filled],
        profile.z[filled],
        yerr=profile.spread[filled],
        fmt="o",
        ms=2.5,
        lw=0.8,
        color="tab:blue",
        label="median per cell (bar: spread)",
    )
    line_x, line_z = profile.nodes
    ax.plot(line_x, line_z, color="tab:blue", lw=1.0, label="profile line (kinks kept sharp)")
    kink_x, kink_z = profile.kinks
    if kink_x.size:
        ax.plot(kink_x, kink_z, "v", ms=6, color="tab:red", label="kink vertex")
    low, high = float(result.domain_z.min()), float(result.domain_z.max())
    span = max(high - low, 1.0)  # the seabed's own range, with room for the legend above
    ylim = (low - 0.1 * span - 0.3, high + 0.25 * span + 0.5)
    ax.set(
        xlabel="x (m)",
        ylabel="z (m)",
        xlim=(result.domain_x[0] - 0.5, result.domain_x[-1] + 0.5),
        ylim=ylim,
    )
    z = imaging.sounding_z[valid]
    outside = int(np.count_nonzero((z < ylim[0]) | (z > ylim[1])))
    if outside:
        note = f"{outside} sounding{'s' if outside > 1 else ''} beyond the z range shown"
        ax.text(0.01, 0.01, note, fontsize=7, transform=ax.transAxes, color="0.4")
    scenario = result.scenario
    ax.set_title(
        f"Actual vs estimated profile: line RMSE {imaging.profile_rmse:.3f} m "
        f"({scenario.imaging.detector}, {scenario.imaging.mode}, "
        f"noise {scenario.imaging.noise_level:g})",
        fontsize=9,
    )
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7)  # off the data
    if kink_x.size:  # the kink up close: where the soundings are biased and the line is not
        _draw_kink_inset(ax, result, profile, kink_x[0], kink_z[0])
    return save(figure, path)


def _soundings_label(valid, detector):
    """Legend text of the soundings: how many beams gave one, and why the others did not."""
    why = "no echo above noise"
    if DETECTOR_TABLE[detector].refusal:
        why += f",\nor {DETECTOR_TABLE[detector].refusal}"
    return f"soundings: {valid.sum()} of {valid.size} beams\n(others: {why})"


INSET_CORNERS = tuple(
    (left, bottom, 0.28, 0.27) for bottom in (0.05, 0.55) for left in (0.70, 0.02, 0.36)
)
"""Places for the kink inset, in axes fractions: the lower and upper thirds (the legend sits
outside the axes). A V leaves its upper centre, between the arms, empty."""


def _emptiest_corner(ax, result):
    """The INSET_CORNERS box over the fewest data: the true seabed's points and the soundings
    (a V leaves the lower corners empty; another seabed may leave an upper one)."""
    imaging = result.imaging
    valid = np.isfinite(imaging.sounding_x)
    x = np.concatenate((result.domain_x, imaging.sounding_x[valid]))
    z = np.concatenate((result.domain_z, imaging.sounding_z[valid]))
    (x0, x1), (z0, z1) = ax.get_xlim(), ax.get_ylim()
    u, v = (x - x0) / (x1 - x0), (z - z0) / (z1 - z0)
    weight = np.concatenate((np.full(result.domain_x.size, 50.0), np.ones(valid.sum())))

    def covered(box):
        left, bottom, width, height = box
        inside = (u >= left) & (u <= left + width) & (v >= bottom) & (v <= bottom + height + 0.05)
        return float(np.sum(weight[inside]))  # + the inset's title above it

    return min(INSET_CORNERS, key=covered)


def _draw_kink_inset(ax, result, profile, kink_x, kink_z, half_width=1.5):
    imaging = result.imaging
    inset = ax.inset_axes(_emptiest_corner(ax, result))
    near = np.isfinite(imaging.sounding_x) & (np.abs(imaging.sounding_x - kink_x) < half_width)
    inset.plot(
        imaging.sounding_x[near],
        imaging.sounding_z[near],
        ".",
        ms=1.5,
        color="0.6",
        rasterized=True,
    )
    close = np.abs(result.domain_x - kink_x) < half_width
    inset.plot(result.domain_x[close], result.domain_z[close], color="saddlebrown", lw=2.0)
    filled = (profile.count > 0) & (np.abs(profile.x - kink_x) < half_width)
    inset.plot(profile.x[filled], profile.z[filled], "o", ms=3, color="tab:blue", mfc="none")
    line_x, line_z = profile.nodes
    inset.plot(line_x, line_z, color="tab:blue", lw=1.0)
    inset.plot([kink_x], [kink_z], "v", ms=6, color="tab:red")
    z_low = min(kink_z, float(np.min(result.domain_z[close]))) - 0.3
    z_high = float(np.max(result.domain_z[close])) + 0.3
    inset.set(xlim=(kink_x - half_width, kink_x + half_width), ylim=(z_low, z_high))
    inset.set_title(f"kink at x = {kink_x:.2f} m, z = {kink_z:.2f} m", fontsize=7)
    inset.tick_params(labelsize=6)


MASK_BELOW = 0.5
"""m: the mosaic is masked deeper than this under the detected seabed (echoes there are the
seabed's sidelobes and noise, blended into a pattern that looks like structure)."""


def plot_mosaic(
    path: str | os.PathLike, result: LineMissionResult, *, dynamic_range_db: float = 40.0
) -> Path:
    """The blended range images of all pings, in dB, cropped to the insonified area around the
    seabed and masked below the detected seabed, with the actual seabed drawn over.

    Parameters
    ----------
    path : str or os.PathLike
        The PNG to write.
    result : LineMissionResult
        A line mission's result with imaging in the loop (``result.imaging`` not None).
    dynamic_range_db : float
        The colour scale's span, dB below the 99.5th percentile of the echo level.

    Returns
    -------
    Path
        ``path``.
    """
    imaging = result.imaging
    image = np.asarray(imaging.mosaic, dtype=np.float64)
    finite = np.isfinite(image) & (image > 0)
    reference = np.percentile(image[finite], 99.5) if np.any(finite) else 1.0
    with np.errstate(divide="ignore", invalid="ignore"):
        level = 20 * np.log10(np.where(finite, image, np.nan) / reference)
    x, z = imaging.mosaic_x, imaging.mosaic_z
    detected = imaging.profile.elevation_at(x, np.nan)  # the estimate, not the truth
    below = z[:, None] < (detected - MASK_BELOW)[None, :]
    level[below & finite] = np.nan
    masked = np.zeros(level.shape + (4,))
    masked[below & finite] = (0.8, 0.8, 0.8, 1.0)
    figure, ax = figure_and_axes(width=7.0, height=5.0)
    extent = (x[0], x[-1], z[0], z[-1])
    cmap = colormaps["inferno"].with_extremes(bad=(0, 0, 0, 0))
    shown = ax.imshow(level, origin="lower", extent=extent, cmap=cmap, vmin=-dynamic_range_db,
                      vmax=0.0, aspect="equal", interpolation="nearest")  # fmt: skip
    ax.imshow(masked, origin="lower", extent=extent, aspect="equal", interpolation="nearest")
    ax.plot(result.domain_x, result.domain_z, color="cyan", lw=0.6, ls="--", label="actual seabed")
    columns = np.flatnonzero(finite.any(axis=0))
    seabed_low, seabed_high = float(result.domain_z.min()), float(result.domain_z.max())
    if columns.size:  # the insonified part of the seabed (beyond it: the scatterers' margin)
        ax.set_xlim(
            max(x[columns[0]], result.domain_x[0] - 0.5),
            min(x[columns[-1]], result.domain_x[-1] + 0.5),
        )
    ax.set_ylim(max(z[0], seabed_low - 2.0), min(z[-1], seabed_high + 0.5 * (z[-1] - seabed_high)))
    figure.colorbar(shown, ax=ax, label="echo level (dB re 99.5th percentile)", shrink=0.8)
    ax.set(xlabel="x (m)", ylabel="z (m)")
    ax.set_title(f"Mosaic of {imaging.ping_time.size} pings (weighted blend)", fontsize=9)
    handles, _ = ax.get_legend_handles_labels()
    handles.append(Patch(color=(0.8, 0.8, 0.8), label=f"> {MASK_BELOW:g} m below the detected "
                         "seabed: masked (sidelobes and noise)"))  # fmt: skip
    ax.legend(handles=handles, loc="upper center", fontsize=7)
    return save(figure, path)
