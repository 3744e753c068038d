"""One entry point for a mission of either kind: ``run_mission(scenario)``, dispatched on the
scenario's kind by the table MISSION_KINDS."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from sonarsim.errors import SonarsimInputError
from sonarsim.missions.line import run_line_mission
from sonarsim.missions.plane import run_planar_mission
from sonarsim.missions.progress import as_progress
from sonarsim.missions.result import MissionResult
from sonarsim.scenario.line import Scenario
from sonarsim.scenario.plane import PlanarScenario

if TYPE_CHECKING:
    from sonarsim.missions.progress import MissionProgress

STRATEGIES = ("controller", "lawnmower")
"""controller: the scenario's ``[control] law`` (dyncov.laws.table); lawnmower: the planned
baseline of the scenario's kind (dyncov.laws.lawnmower)."""
MISSION_KINDS = {"line": run_line_mission, "plane": run_planar_mission}
"""The scenario's kind -> the function that simulates it."""


def run_mission(
    scenario: Scenario | PlanarScenario,
    *,
    seed: int = 0,
    strategy: str = "controller",
    progress: Callable[[float, float], object] | MissionProgress | None = None,
) -> MissionResult:
    """Simulate a coverage mission, on a line or on the plane.

    Parameters
    ----------
    scenario : Scenario or PlanarScenario
        From sonarsim.load_scenario or parse_scenario.
    seed : int
        >= 0: draws the initial positions when the scenario does not fix them, the speckle
        and the noise.
    strategy : {"controller", "lawnmower"}
        The scenario's feedback law, or the planned baseline.
    progress : callable or MissionProgress or None
        A callable ``(time_s, error)`` called every few hundred steps of the coverage loop,
        or an object with ``coverage(time_s, error)`` and ``stage(name, done, total)``
        (sonarsim.missions.progress), or None.

    Returns
    -------
    MissionResult
        A LineMissionResult or a PlanarMissionResult, with the same core fields.

    Raises
    ------
    SonarsimInputError
        Not a scenario, a negative or non-integer seed, or an unknown strategy.
    """
    if not isinstance(scenario, (Scenario, PlanarScenario)):
        raise SonarsimInputError(
            "scenario must be a Scenario or a PlanarScenario (see sonarsim.load_scenario), "
            f"got {type(scenario).__name__}"
        )
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise SonarsimInputError(f"seed = {seed!r}: must be an integer >= 0")
    if strategy not in STRATEGIES:
        raise SonarsimInputError(f"strategy = {strategy!r}: must be one of {', '.join(STRATEGIES)}")
    simulate = MISSION_KINDS[scenario.kind]
    return simulate(scenario, seed=int(seed), strategy=strategy, progress=as_progress(progress))
