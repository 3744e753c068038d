"""Every figure of a mission result, by kind (the table FIGURES): the paper's Figs. 3-7 and
the summary on the line (with Fig. 8 and the mosaic when it imaged in the loop), the survey
and its products on the plane."""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

from sonarsim.ping.strip import elevation_on
from sonarsim.plots.imaging import plot_mosaic, plot_profile
from sonarsim.plots.line import (
    plot_beam_pattern,
    plot_controls,
    plot_coverage,
    plot_deployment,
    plot_error,
    plot_summary,
)
from sonarsim.plots.plane import plot_planar_mission, plot_planar_products

if TYPE_CHECKING:
    from sonarsim.missions.result import MissionResult


def _line_figures(folder, result):
    imaging = []
    if result.imaging is not None:
        imaging = [
            plot_profile(folder / "fig8_profile.png", result),
            plot_mosaic(folder / "mosaic.png", result),
        ]
    return imaging + [
        plot_beam_pattern(folder / "fig3_beam_pattern.png", result.scenario.line_array()),
        plot_deployment(folder / "fig4_deployment.png", result),
        plot_controls(folder / "fig5_control_effort.png", result),
        plot_error(folder / "fig6_error.png", result),
        plot_coverage(folder / "fig7_coverage.png", result),
        plot_summary(folder / "summary.png", result),
    ]


def _planar_figures(folder, result):
    surface = result.surface
    return [
        plot_planar_mission(
            folder / "survey.png",
            surface,
            result.history,
            result.true_coverage,
            result.c_star,
            collision_distance=result.scenario.fleet.min_separation,
            time_lower_bound=result.time_lower_bound,
            georeference=result.scenario.georeference,
        ),  # fmt: skip
        plot_planar_products(
            folder / "products.png",
            surface,
            result.gridded,
            result.mosaic,
            elevation_on(surface),
            georeference=result.scenario.georeference,
        ),  # fmt: skip
    ]


FIGURES = {"line": _line_figures, "plane": _planar_figures}
"""The mission kind -> the function that writes its figures into a folder."""


def write_figures(folder: str | os.PathLike, result: MissionResult) -> list[Path]:
    """Write every figure of ``result`` as PNG files into ``folder``.

    Parameters
    ----------
    folder : str or os.PathLike
        An existing folder.
    result : MissionResult
        A line or a planar mission's result (sonarsim.run_mission, or read back with
        sonarsim.open_run: the figures of a saved run are drawn again from it).

    Returns
    -------
    list of Path
        The figures written.
    """
    return FIGURES[result.kind](Path(folder), result)
