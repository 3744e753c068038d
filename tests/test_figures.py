"""Figures that read right: a collapsed fleet is said so, a large fleet is one family of
artists (not one per vehicle), and the largest fleet a scenario accepts is drawn."""

import dataclasses

import numpy as np
import pytest

import sonarsim
from sonarsim import ScenarioError, parse_scenario
from sonarsim.plots import draw_controls, draw_deployment, draw_positions, write_figures
from sonarsim.plots.style import FAMILY_ABOVE, figure_and_axes, vehicle_colours
from sonarsim.scenario.line_tables import MAX_VEHICLES


def short_paper(n_vehicles, **control):
    scenario = sonarsim.load_scenario(None)
    return scenario.replace(
        fleet=dataclasses.replace(scenario.fleet, n_vehicles=n_vehicles),
        control=dataclasses.replace(scenario.control, **control),
        simulation=dataclasses.replace(scenario.simulation, duration=3.0),
    )


def test_a_fleet_above_the_limit_is_refused():
    with pytest.raises(ScenarioError, match="fleet.n_vehicles"):
        parse_scenario(f"[fleet]\nn_vehicles = {MAX_VEHICLES + 1}\n")
    with pytest.raises(ScenarioError, match="simulation.duration.*4 GB"):
        parse_scenario(f"[fleet]\nn_vehicles = {MAX_VEHICLES}\n[simulation]\nduration = 20000.0\n")


def test_the_largest_fleet_is_drawn_as_one_family(tmp_path):
    result = sonarsim.run_mission(short_paper(MAX_VEHICLES), seed=3)
    assert result.positions.shape[1] == MAX_VEHICLES
    paths = write_figures(tmp_path, result)
    assert all(path.stat().st_size > 5000 for path in paths)
    for draw in (draw_deployment, draw_controls, draw_positions):
        figure, ax = figure_and_axes()
        draw(ax, result)
        artists = len(ax.lines) + len(ax.collections) + len(ax.patches)
        assert artists < 10, f"{draw.__name__}: {artists} artists for {MAX_VEHICLES} vehicles"


def test_ten_vehicles_have_ten_distinct_colours():
    colours = [tuple(c) for c in vehicle_colours(FAMILY_ABOVE)]
    assert len(set(colours)) == FAMILY_ABOVE
    many = [tuple(c) for c in vehicle_colours(FAMILY_ABOVE + 1)]
    assert len(set(many)) == FAMILY_ABOVE + 1


def test_a_collapsed_fleet_is_said_so_on_thefigure_and_axes():
    """Two vehicles a micrometre apart (as the paper's laws leave them): the traces are nested
    (different widths) and the figure says they lie on one another."""
    result = sonarsim.run_mission(short_paper(2), seed=0)
    on_one_another = np.column_stack([result.positions[:, 0], result.positions[:, 0] + 1e-6])
    collapsed = dataclasses.replace(
        result,
        history=dataclasses.replace(result.history, positions=on_one_another),
        min_separation=1e-6,
    )
    figure, ax = figure_and_axes()
    draw_positions(ax, collapsed)
    assert any("collapsed" in text.get_text() for text in ax.texts)
    widths = [line.get_linewidth() for line in ax.lines[:2]]
    assert widths[0] > 2 * widths[1]
    figure, ax = figure_and_axes()
    draw_positions(ax, result)  # 3 s in, the real vehicles are metres apart: no note
    assert not ax.texts


def test_the_collapse_note_gives_the_gap_in_the_reports_unit():
    result = sonarsim.run_mission(short_paper(2), seed=0)
    collapsed = dataclasses.replace(result, min_separation=6.92e-11)
    figure, ax = figure_and_axes()
    draw_positions(ax, collapsed)
    (note,) = [text.get_text() for text in ax.texts]
    assert "6.92e-11 m apart" in note  # as `sonarsim run` prints it, not in mm


def test_legends_stand_off_the_data_and_the_perturbation_law_is_not_a_line_width():
    from sonarsim.plots import draw_coverage, draw_error

    result = sonarsim.run_mission(short_paper(2), seed=0)
    for draw in (draw_deployment, draw_error, draw_coverage):
        figure, ax = figure_and_axes()
        draw(ax, result)
        anchor = ax.get_legend().get_bbox_to_anchor().transformed(ax.transAxes.inverted())
        assert anchor.x0 >= 1.0, f"{draw.__name__}: its legend lies over the data"
    figure, ax = figure_and_axes()
    draw_positions(ax, result)
    if "perturbation" in ax.get_title():
        assert "thick" not in ax.get_title() and ax.collections  # bars beneath, not widths


def test_fig7_shows_a_deficit_below_c_star_that_its_log_axis_hides():
    """A deficit of 0.5 % at a few points is invisible on the log axis; the linear close-up
    marks exactly those points."""
    from sonarsim.plots import draw_coverage

    result = sonarsim.run_mission(short_paper(2), seed=0)
    final = np.full(result.domain_x.shape, 1.2 * result.c_star)
    final[[100, 101, 102]] = 0.995 * result.c_star
    short = dataclasses.replace(result, history=dataclasses.replace(result.history, coverage=final))
    figure, ax = figure_and_axes()
    draw_coverage(ax, short)
    (inset,) = ax.child_axes
    marked = [line for line in inset.lines if line.get_marker() == "o"]
    np.testing.assert_array_equal(marked[0].get_xdata(), result.domain_x[[100, 101, 102]])
    assert inset.get_yscale() == "linear" and "3 points below C*" in inset.get_title()
    low, high = inset.get_ylim()
    assert low < 0.995 < 1.0 < high < 1.05


def test_the_planar_strip_has_axes_a_colourbar_and_map_coordinates():
    from dyncov import CoverageHistory, SurfaceDomain
    from sonarsim.plots import planar_mission_figure
    from sonarsim.seabed import Georeference

    axis = np.linspace(-5.0, 5.0, 21)
    surface = SurfaceDomain(axis, axis, np.zeros((21, 21)))
    steps = 50
    positions = np.zeros((steps, 1, 2))
    positions[:, 0, 0] = np.linspace(-4.0, 4.0, steps)
    history = CoverageHistory(
        time=np.arange(steps) * 0.1, error=np.linspace(1, 0, steps), positions=positions,
        controls=np.zeros_like(positions), modes=np.zeros((steps, 1), np.int8),
        targets=np.full((steps, 1), -1), coverage=np.full(surface.size, 1.0),
        snapshot_time=np.array([0.0, 2.0, 4.9]), snapshots=np.ones((3, surface.size)),
        time_to_cover=4.9, headings=np.zeros((steps, 1)), separation=np.full(steps, np.inf),
    )  # fmt: skip
    place = Georeference((500_000.0, 4_100_000.0), "EPSG:32633")
    figure = planar_mission_figure(surface, history, history.coverage, 1.0, georeference=place)
    labels = [ax.get_xlabel() for ax in figure.axes] + [ax.get_ylabel() for ax in figure.axes]
    assert "credited P / C*" in labels  # the strip's colourbar
    strip = [ax for ax in figure.axes if ax.get_title().startswith("credited at t")]
    assert strip and all(ax.get_xlabel() == "x, m" for ax in strip)
    seabed = [ax for ax in figure.axes if ax.get_title().startswith("Seabed")][0]
    assert any("easting" in child.get_xlabel() for child in seabed.child_axes)
    local = planar_mission_figure(surface, history, history.coverage, 1.0)  # no CRS: none
    seabed = [ax for ax in local.axes if ax.get_title().startswith("Seabed")][0]
    assert not seabed.child_axes
