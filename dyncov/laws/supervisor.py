"""The switching supervisor of paper §4: which law each vehicle follows, and its target.

Transitions, per vehicle and step (docs/model.md §3):
- NOMINAL -> PERTURBATION when condition C1 holds (no uncovered point in the footprint W_i)
  or the nominal command is slower than ``stall_speed``; a target q*_i is chosen then.
- PERTURBATION: the target is re-selected as soon as it becomes covered (a stale target
  would park the vehicle forever); back to NOMINAL once W_i holds uncovered points again
  and the nominal command is at least ``stall_speed``.
- every vehicle STOPPED (u = 0) once e = 0.

"fleet_aware" (this project's variant, not the paper's) adds one rule against bunching: a
vehicle within claim_radius of a NOMINAL vehicle that has more uncovered points in its
footprint (ties: the lower index leads) counts as stalled, as long as some uncovered point lies
outside every other vehicle's claim; its target is then chosen among the unclaimed points.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from dyncov.modes import NO_TARGET, Mode

if TYPE_CHECKING:
    from dyncov.config import ControllerConfig


def distance(points: ArrayLike, centres: ArrayLike, planar: bool) -> np.ndarray:
    """``|points - centres|`` (broadcast), m: along the line, or on the plane (``planar``: the
    last axis of both holds (x, y)).

    Parameters
    ----------
    points : array_like
        Positions, m: on the line, or (x, y) on the last axis.
    centres : array_like
        Positions, m, broadcast against ``points``.
    planar : bool
        Whether the last axis of both holds (x, y).

    Returns
    -------
    ndarray
        The distances, m, of the broadcast shape (less the last axis on the plane).
    """
    offset = np.asarray(points) - np.asarray(centres)
    return np.hypot(offset[..., 0], offset[..., 1]) if planar else np.abs(offset)


def nearest_uncovered(
    position: float | np.ndarray,
    open_x: np.ndarray,
    open_index: np.ndarray,
    excluded: np.ndarray | None = None,
) -> int:
    """Index of the uncovered point nearest to ``position`` (on the line, or on the plane).

    Parameters
    ----------
    position : float, or ndarray, shape (2,)
        The vehicle's position, m.
    open_x : ndarray, shape (n_open,) or (n_open, 2)
        Positions of the uncovered points, m.
    open_index : ndarray, shape (n_open,), int
        Their domain indices.
    excluded : ndarray of bool, shape (n_open,), or None
        Points not to choose (ignored when every point is excluded); None: none.

    Returns
    -------
    int
        The domain index of the nearest uncovered point that is not excluded.
    """
    distance_to = distance(open_x, position, open_x.ndim == 2)
    if excluded is not None and not np.all(excluded):
        distance_to = np.where(excluded, np.inf, distance_to)
    return int(open_index[np.argmin(distance_to)])


class Supervisor:
    """Keeps each vehicle's mode and target between steps.

    Its arrays ``modes`` (dyncov.Mode, int8) and ``targets`` (domain indices, or -1:
    NO_TARGET) have shape (n_vehicles,); every vehicle starts NOMINAL without a target.

    Parameters
    ----------
    n_vehicles : int
        Number of vehicles N.
    config : ControllerConfig
        The controller settings (stall_speed, target_selection, claim_radius, c_star).
    """

    def __init__(self, n_vehicles: int, config: ControllerConfig):
        self.config = config
        self.modes = np.full(n_vehicles, Mode.NOMINAL, dtype=np.int8)
        self.targets = np.full(n_vehicles, NO_TARGET, dtype=np.int64)

    def update(
        self,
        positions: np.ndarray,
        nominal: np.ndarray,
        open_in_footprint: np.ndarray,
        coverage: np.ndarray,
        domain_x: np.ndarray,
    ) -> np.ndarray:
        """Switch modes and pick targets; return the target index of each vehicle (or -1).

        Parameters
        ----------
        positions : ndarray, shape (n_vehicles,) on a line, (n_vehicles, 2) on the plane
            The vehicles' positions q_i, m.
        nominal : ndarray, shaped as positions
            The unsaturated nominal commands, m/s.
        open_in_footprint : ndarray, shape (n_vehicles,), int
            The number of uncovered points in each W_i.
        coverage : ndarray, shape (n_points,)
            The current P (units of P).
        domain_x : ndarray, shape (n_points,) or (n_points, 2)
            The points' positions, m.

        Returns
        -------
        ndarray, shape (n_vehicles,), int64
            The target index of each vehicle, or -1 (NO_TARGET); the array ``targets``
            itself.
        """
        cfg = self.config
        slow = distance(nominal, 0.0, domain_x.ndim == 2) < cfg.stall_speed
        has_open = open_in_footprint > 0
        was_nominal = self.modes == Mode.NOMINAL
        crowded = np.zeros_like(has_open)
        if cfg.target_selection == "fleet_aware" and positions.shape[0] > 1:
            crowded = self._crowded(positions, open_in_footprint, was_nominal, coverage, domain_x)
        self.modes[~was_nominal & has_open & ~slow & ~crowded] = Mode.NOMINAL
        self.modes[was_nominal & (~has_open | slow | crowded)] = Mode.PERTURBATION
        perturbed = self.modes == Mode.PERTURBATION
        self.targets[~perturbed] = NO_TARGET
        stale = perturbed & (
            (self.targets == NO_TARGET) | (coverage[np.maximum(self.targets, 0)] >= cfg.c_star)
        )
        if np.any(stale):
            self._select_targets(np.flatnonzero(stale), positions, coverage, domain_x)
        return self.targets

    def _select_targets(self, vehicles, positions, coverage, domain_x):
        open_index = np.flatnonzero(coverage < self.config.c_star)
        if open_index.size == 0:
            self.targets[vehicles] = NO_TARGET
            return
        open_x = domain_x[open_index]
        for i in vehicles:
            excluded = None
            if self.config.target_selection == "fleet_aware":
                excluded = self._claimed(i, positions, open_x, domain_x)
            self.targets[i] = nearest_uncovered(positions[i], open_x, open_index, excluded)

    def _crowded(self, positions, open_in_footprint, was_nominal, coverage, domain_x):
        """Vehicles that should yield to a nearby nominal vehicle with priority."""
        n = positions.shape[0]
        index = np.arange(n)
        planar = domain_x.ndim == 2
        near = distance(positions[:, None], positions[None, :], planar) < self.config.claim_radius
        leads = (open_in_footprint[None, :] > open_in_footprint[:, None]) | (
            (open_in_footprint[None, :] == open_in_footprint[:, None])
            & (index[None, :] < index[:, None])
        )
        yields = np.any(
            near & leads & was_nominal[None, :] & (index[None, :] != index[:, None]), axis=1
        )
        if not np.any(yields):
            return yields
        open_x = domain_x[coverage < self.config.c_star]
        for i in np.flatnonzero(yields):
            claimed = self._claimed(i, positions, open_x, domain_x)
            yields[i] = claimed is not None and not np.all(claimed)
        return yields

    def _claimed(self, vehicle, positions, open_x, domain_x):
        """Uncovered points within claim_radius of another vehicle's position or target."""
        others = np.arange(positions.shape[0]) != vehicle
        claims = [positions[others]]
        other_targets = self.targets[others]
        claims.append(domain_x[other_targets[other_targets != NO_TARGET]])
        centres = np.concatenate(claims)
        if centres.size == 0:
            return None
        nearest = distance(open_x[:, None], centres[None, :], open_x.ndim == 2).min(axis=1)
        return nearest <= self.config.claim_radius

    def stop(self) -> None:
        """e = 0: every vehicle stops."""
        self.modes[:] = Mode.STOPPED
        self.targets[:] = NO_TARGET
