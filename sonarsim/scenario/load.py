"""Reading a scenario of either kind: the TOML file or text, its ``[seabed] kind``, and the
parser of that kind (the table SCENARIO_KINDS: nothing else switches on the kind's name)."""

from __future__ import annotations

import os
import tomllib
from pathlib import Path
from typing import TYPE_CHECKING

from sonarsim.errors import ScenarioError
from sonarsim.scenario.kinds import seabed_kind
from sonarsim.scenario.line import parse_line_tables
from sonarsim.scenario.plane import parse_planar_scenario
from sonarsim.scenario.shipped import PAPER_SCENARIO

if TYPE_CHECKING:
    from sonarsim.scenario.line import Scenario
    from sonarsim.scenario.plane import PlanarScenario


def _line(raw, text, *, name, base_dir, accept_renamed):
    return parse_line_tables(raw, name=name, base_dir=base_dir, accept_renamed=accept_renamed)


def _surface(raw, text, *, name, base_dir, accept_renamed):
    return parse_planar_scenario(raw, name=name, base_dir=base_dir, text=text)


SCENARIO_KINDS = {"line": _line, "surface": _surface}
"""``[seabed] kind`` -> the parser of that kind's tables (sonarsim.scenario.kinds)."""


def parse_scenario(
    text: str,
    *,
    name: str = "scenario",
    base_dir: str | os.PathLike | None = None,
    accept_renamed: bool = False,
) -> Scenario | PlanarScenario:
    """Validate TOML ``text`` into a scenario of the kind its ``[seabed] kind`` names.

    Parameters
    ----------
    text : str
        The scenario's TOML.
    name : str
        Its name when the text gives none (``name = "..."``).
    base_dir : str or Path or None
        Where a relative ``seabed.file`` is looked for (None: the working folder).
    accept_renamed : bool
        Read keys of earlier versions under their new names (a line scenario stored in an
        older run file); otherwise such a key is an error that names its new name.

    Returns
    -------
    Scenario or PlanarScenario
        A line scenario (``kind = "line"``, the default) or a planar survey
        (``kind = "surface"``).

    Raises
    ------
    ScenarioError
        Not TOML, an unknown table or key, or a bad value: the message names the key, the
        value and what would be valid.
    """
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(f"not valid TOML: {exc}") from None
    parse = SCENARIO_KINDS[seabed_kind(raw)]
    return parse(raw, text, name=name, base_dir=base_dir, accept_renamed=accept_renamed)


def load_scenario(path: str | os.PathLike | None = None) -> Scenario | PlanarScenario:
    """Load and validate a scenario file of either kind; ``None`` loads the paper's mission.

    Parameters
    ----------
    path : str or Path or None
        A TOML file; a relative ``seabed.file`` in it is looked for beside it.

    Returns
    -------
    Scenario or PlanarScenario
        As :func:`parse_scenario`, named after the file unless it names itself.

    Raises
    ------
    ScenarioError
        The file is missing or unreadable, is not TOML, holds no keys at all, or holds a bad
        or unknown value; the message starts with the file's name.
    """
    path = PAPER_SCENARIO if path is None else Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ScenarioError(f"cannot read scenario {str(path)!r}: {exc}") from None
    try:
        if not tomllib.loads(text):
            raise ScenarioError(
                "the file holds no keys, so it would run the paper's mission under the name "
                f'{path.stem!r}; to use every default on purpose write name = "..." in it'
            )
        return parse_scenario(text, name=path.stem, base_dir=path.parent)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(f"{path.name}: not valid TOML: {exc}") from None
    except ScenarioError as exc:
        raise ScenarioError(f"{path.name}: {exc}") from None
