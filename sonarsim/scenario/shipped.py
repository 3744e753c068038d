"""The scenarios shipped with the package (sonarsim/scenario/shipped/, also data/scenarios/ in
a checkout), by name."""

import dataclasses
import tomllib
from dataclasses import dataclass
from pathlib import Path

from sonarsim.scenario.kinds import seabed_kind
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


@dataclass(frozen=True)
class ShippedScenario:
    """One shipped scenario, as ``sonarsim list`` shows it.

    Attributes
    ----------
    name : str
        Its name (``sonarsim run NAME`` runs it).
    path : Path
        Its file.
    kind : str
        Its ``[seabed] kind``: "line" or "surface".
    summary : str
        The first sentence of the comment that opens the file.
    """

    name: str
    path: Path
    kind: str
    summary: str


def shipped_scenarios() -> list[ShippedScenario]:
    """Every shipped scenario, by name.

    Returns
    -------
    list of ShippedScenario
        The files of SHIPPED in name order, each with its kind and the first sentence of its
        opening comment.
    """
    found = []
    for path in sorted(SHIPPED.glob("*.toml")):
        text = path.read_text(encoding="utf-8")
        comment = []
        for line in text.splitlines():
            if not line.startswith("#"):
                break
            comment.append(line.lstrip("#").strip())
        sentence = " ".join(comment).split(". ")[0].rstrip(".")
        found.append(ShippedScenario(path.stem, path, seabed_kind(tomllib.loads(text)), sentence))
    return found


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
