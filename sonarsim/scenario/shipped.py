"""The scenarios shipped with the package (sonarsim/scenario/shipped/, also data/scenarios/ in
a checkout), by name."""

import dataclasses
from pathlib import Path

from sonarsim.scenario.line import Scenario, parse_line_scenario

SHIPPED = Path(__file__).parent / "shipped"
"""The folder of the shipped scenario files."""
PAPER_SCENARIO = SHIPPED / "paper.toml"
"""The paper's mission (§5): the default scenario of ``sonarsim run``."""
EFFICIENT_SCENARIO = SHIPPED / "paper_efficient.toml"
"""The paper's scene steered by this project's coverage-front law."""


def shipped_scenario_path(name: str) -> Path | None:
    """The file of the shipped scenario ``name`` (e.g. "paper_efficient"), or None when no
    shipped scenario has that name.

    Parameters
    ----------
    name : str
        A shipped scenario's name, without folder or ``.toml`` (e.g. "paper_efficient").

    Returns
    -------
    Path or None
        The scenario file in SHIPPED, or None when no shipped scenario has that name (a name
        with a "/" or ending in ``.toml`` is none).
    """
    path = SHIPPED / f"{name}.toml"
    return path if "/" not in name and not name.endswith(".toml") and path.is_file() else None


def with_shipped_front_law(scenario: Scenario) -> Scenario:
    """``scenario`` steered by the coverage-front law as EFFICIENT_SCENARIO
    (paper_efficient.toml) ships it: its law, coverage margin and min_separation; every other
    key is kept.

    Parameters
    ----------
    scenario : Scenario
        A line scenario.

    Returns
    -------
    Scenario
        A copy with ``[control] law``, ``coverage_margin`` and ``min_separation`` (m) taken
        from paper_efficient.toml, re-validated.
    """
    shipped = parse_line_scenario(EFFICIENT_SCENARIO.read_text(encoding="utf-8")).control
    return scenario.replace(
        control=dataclasses.replace(
            scenario.control,
            law=shipped.law,
            coverage_margin=shipped.coverage_margin,
            min_separation=shipped.min_separation,
        )
    )
