"""The control laws by name: one table from a law's name to where it runs and how its controller
is built (as sonarsim's ping modes are a table). Nothing else in dyncov switches on a law's
name: ControllerConfig checks ``law`` against this table, the fleet loop builds the law's
controller from it, and sonarsim's scenario tables take their choices from it.

A controller is any object with ``command(positions, integrals, coverage) -> ndarray`` (m/s,
before saturation), ``stop()``, and arrays ``modes`` and ``targets`` of shape (n_vehicles,);
``fail(vehicle)`` where it re-plans for a lost vehicle (dyncov.fleet.run_fleet). To add a
law: write its controller in this folder and add a row here.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from dyncov.laws.front import FrontController
from dyncov.laws.lanes import LaneController
from dyncov.laws.lawnmower import line_lawnmower, planar_lawnmower
from dyncov.laws.paper import SwitchingController

KINDS = ("line", "plane")
"""Where vehicles move: on a line over a dyncov.Domain, or on the plane over a
dyncov.SurfaceDomain (dyncov.motion)."""


@dataclass(frozen=True)
class Law:
    """One row of the table.

    Attributes
    ----------
    name : str
        The law's name (``ControllerConfig.law``, ``[control] law``).
    kinds : tuple of str
        Where it runs: "line", "plane" or both (KINDS).
    summary : str
        One line for people: what it is and whose it is.
    build : callable
        ``build(motion, domain, sensor, config)`` -> the controller, for a LineMotion or a
        PlaneMotion (dyncov.motion) of one of ``kinds``.
    """

    name: str
    kinds: tuple[str, ...]
    summary: str
    build: Callable[..., Any]


def _paper(motion, domain, sensor, config):
    points = domain.x if motion.kind == "line" else domain.xy
    return SwitchingController(motion.initial_positions.shape[0], config, points)


def _front(motion, domain, sensor, config):
    return FrontController(motion.initial_positions.shape[0], config, domain, sensor)


def _lanes(motion, domain, sensor, config):
    return LaneController(
        motion.initial_positions.shape[0], config, domain, sensor,
        motion.workspace.collision_distance, motion.bounds,
    )  # fmt: skip


LAW_TABLE = {
    law.name: law
    for law in (
        Law(
            "paper",
            ("line", "plane"),
            "the paper's laws (7) and (8), switched by the supervisor (§4)",
            _paper,
        ),
        Law(
            "front",
            ("line",),
            "this project's coverage-front law, not the paper's (dyncov.laws.front)",
            _front,
        ),
        Law(
            "lanes",
            ("plane",),
            "the front law carried to the plane: lanes, blocks, paced sweeps (dyncov.laws.lanes)",
            _lanes,
        ),
    )
}
LAWS = tuple(LAW_TABLE)
"""Every law's name."""
LAWNMOWERS = {"line": line_lawnmower, "plane": planar_lawnmower}
"""The planned baseline of each kind (dyncov.laws.lawnmower), built as a law is."""


def laws_for(kind: str) -> tuple[str, ...]:
    """The names of the laws that run on ``kind`` ("line" or "plane"), in table order.

    Parameters
    ----------
    kind : {"line", "plane"}
        Where the vehicles move (KINDS).

    Returns
    -------
    tuple of str
        The laws' names (LAW_TABLE's keys) whose ``kinds`` hold ``kind``.
    """
    return tuple(name for name, law in LAW_TABLE.items() if kind in law.kinds)
