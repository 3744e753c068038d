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
