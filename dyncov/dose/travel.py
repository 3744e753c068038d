"""The travel-aware limit of a line mission: the dwell-time LP (dyncov.dose.line) with each
vehicle's reach, for fleets that start far from their work (a clustered deployment, or a
fault's survivors far from the ground left).

T_LP lets every vehicle dwell anywhere at once. Cut the time after t0 into K slots of h
seconds, and let tau_ijk >= 0 be the time vehicle i spends at grid position q_j during slot
k, allowed only where q_j is within its reach by the slot's end,

    |q_j - p_i| <= u_max (k + 1) h + spacing / 2

(p_i its position at t0; half a grid spacing because a vehicle between grid points is counted
at the nearest). Then

    sum_j tau_ijk <= h                                  each vehicle, each slot,
    sum_ijk tau_ijk S(q_j, x) >= need(x)                every point.

A mission that has covered by t0 + K h gives a feasible point (its vehicles' time at each
position, binned), so with K* the least K whose programme is feasible, T - t0 > (K* - 1) h.
In slot K* the vehicles have at most T - t0 - (K* - 1) h each; the least such share s* gives

    T >= T_travel = t0 + (K* - 1) h + s*.

Travel within a vehicle's reach is free, and vehicles may pass one another: the programme
relaxes every mission, so T_travel is a lower bound; summed over vehicles its capacities hold
the LP's whole dwell, so T_travel >= t0 + T_LP. The slot length trades tightness (the reach is
counted at a slot's end: up to h of travel is forgiven) against the programme's size (N K J
variables).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike
from scipy import sparse
from scipy.optimize import linprog

from dyncov.dose.line import dose_programme, least_dwell
from dyncov.errors import DyncovInputError

if TYPE_CHECKING:
    from dyncov.config import ControllerConfig
    from dyncov.domain import Domain
    from dyncov.sensor import SensorModel

SLOTS_AT_THE_LP = 20
"""Default slot length: the transit-free limit T_LP cut into this many slots."""
MAX_SLOTS = 2000
"""The search for K* gives up beyond this many slots."""


@dataclass(frozen=True)
class TravelLimit:
    """The travel-aware limit of the module docstring.

    Attributes
    ----------
    time : float
        T_travel, s (absolute: it includes ``start_time``).
    lp_time : float
        start_time + T_LP of the same need (travel free), s.
    start_time : float
        t0, s.
    slot : float
        The slot length h, s.
    slots : int
        K*, the least number of slots whose programme is feasible.
    """

    time: float
    lp_time: float
    start_time: float
    slot: float
    slots: int


def travel_aware_limit(
    domain: Domain,
    sensor: SensorModel,
    config: ControllerConfig,
    start_positions: ArrayLike,
    *,
    start_time: float = 0.0,
    delivered: ArrayLike | None = None,
    slot: float | None = None,
    position_spacing: float | None = None,
    max_constraints: int = 800,
) -> TravelLimit:
    """The least time in which vehicles starting at ``start_positions`` can deliver what C*
    still needs (module docstring).

    Parameters
    ----------
    domain : dyncov.Domain
        The seabed curve; its points of positive weight are the constraints.
    sensor : dyncov.SensorModel
        The sensor model on the line.
    config : dyncov.ControllerConfig
        The controller settings read: c_star, max_speed (not None), line_start, line_end.
    start_positions : array_like, shape (N,)
        The vehicles' positions at ``start_time``, m (finite).
    start_time : float
        t0, s (>= 0; e.g. a failure time, with ``delivered`` the dose by then).
    delivered : array_like, shape (M,), or None
        Dose already delivered at each domain point (units of P); None: nothing.
    slot : float or None
        The slot length h, s (> 0; None: T_LP / SLOTS_AT_THE_LP).
    position_spacing : float or None
        Grid of the dwell positions, m (None: as dwell_time_limit).
    max_constraints : int
        The points are subsampled to at most about this many.

    Returns
    -------
    TravelLimit
        T_travel beside start_time + T_LP.
    """
    start = np.asarray(start_positions, dtype=np.float64).reshape(-1)
    if start.size == 0 or not np.all(np.isfinite(start)):
        raise DyncovInputError(
            f"start_positions: must be one finite position per vehicle, got {start.tolist()}"
        )
    if config.max_speed is None:
        raise DyncovInputError("max_speed = None: a travel-aware limit needs a speed limit")
    if not (np.isfinite(start_time) and start_time >= 0):
        raise DyncovInputError(f"start_time = {start_time!r}: must be finite and >= 0")
    if slot is not None and not (np.isfinite(slot) and slot > 0):
        raise DyncovInputError(f"slot = {slot!r}: must be a finite time > 0 (s)")
    programme = dose_programme(
        domain,
        sensor,
        config,
        position_spacing=position_spacing,
        max_constraints=max_constraints,
        delivered=delivered,
    )
    n_vehicles = start.size
    if programme.need.size == 0:
        return TravelLimit(start_time, start_time, start_time, slot or 0.0, 0)
    lp_time = least_dwell(programme)[0] / n_vehicles
    h = float(slot) if slot is not None else lp_time / SLOTS_AT_THE_LP
    spacing = programme.positions[1] - programme.positions[0]

    def last_share(k_slots):
        """s* of the programme with ``k_slots`` slots, or None where it is infeasible."""
        return _last_slot_share(programme, start, config.max_speed, spacing, h, k_slots)

    low = max(1, int(np.ceil(lp_time / h - 1e-9)))  # fewer slots cannot hold the LP's dwell
    infeasible, feasible, share, step = low - 1, None, None, 1
    k = low
    while feasible is None:
        if k > MAX_SLOTS:
            raise DyncovInputError(
                f"slot = {h:g} s: no plan within {MAX_SLOTS} slots (a longer slot)"
            )
        answer = last_share(k)
        if answer is None:
            infeasible, k, step = k, k + step, 2 * step
        else:
            feasible, share = k, answer
    while feasible - infeasible > 1:
        middle = (feasible + infeasible) // 2
        answer = last_share(middle)
        if answer is None:
            infeasible = middle
        else:
            feasible, share = middle, answer
    time = start_time + (feasible - 1) * h + share
    return TravelLimit(
        time=max(time, start_time + lp_time),
        lp_time=start_time + lp_time,
        start_time=start_time,
        slot=h,
        slots=feasible,
    )


def _last_slot_share(programme, start, max_speed, spacing, h, k_slots):
    """The least share s of the last slot with which ``k_slots`` slots deliver the need."""
    positions = programme.positions
    n_positions, n_vehicles = positions.shape[0], start.shape[0]
    reach = max_speed * h * np.arange(1, k_slots + 1) + 0.5 * spacing  # (K,)
    allowed = np.abs(positions[None, None, :] - start[:, None, None]) <= reach[None, :, None]
    vehicle_slot, position = np.nonzero(allowed.reshape(n_vehicles * k_slots, n_positions))
    n_tau = vehicle_slot.shape[0]
    # variables: tau (n_tau), z_j = total dwell at q_j (J), s (1)
    s_col = n_tau + n_positions
    n_var = s_col + 1
    capacity = sparse.csr_matrix(
        (np.ones(n_tau), (vehicle_slot, np.arange(n_tau))), shape=(n_vehicles * k_slots, n_var)
    )
    last = np.arange(n_vehicles) * k_slots + (k_slots - 1)
    capacity = capacity + sparse.csr_matrix(
        (-np.ones(n_vehicles), (last, np.full(n_vehicles, s_col))), shape=capacity.shape
    )
    capacity_bound = np.full(n_vehicles * k_slots, h)
    capacity_bound[last] = 0.0
    # each point's row divided by its need (right-hand side 1): HiGHS meets rates of order
    # 1e2 against needs of order 1e4 otherwise, and can end without a status
    scaled = programme.rates / programme.need[None, :]
    coverage = sparse.hstack(
        [
            sparse.csr_matrix((programme.need.shape[0], n_tau)),
            sparse.csr_matrix(-scaled.T),
            sparse.csr_matrix((programme.need.shape[0], 1)),
        ]
    )
    totals = sparse.hstack(
        [
            sparse.csr_matrix(
                (-np.ones(n_tau), (position, np.arange(n_tau))), shape=(n_positions, n_tau)
            ),
            sparse.identity(n_positions, format="csr"),
            sparse.csr_matrix((n_positions, 1)),
        ]
    )
    cost = np.zeros(n_var)
    cost[s_col] = 1.0
    bounds = np.zeros((n_var, 2))
    bounds[:, 1] = np.inf
    bounds[s_col, 1] = h
    solution = linprog(
        cost,
        A_ub=sparse.vstack([capacity, coverage], format="csr"),
        b_ub=np.concatenate([capacity_bound, -np.ones(programme.need.shape[0])]),
        A_eq=totals.tocsr(),
        b_eq=np.zeros(n_positions),
        bounds=bounds,
        method="highs",
    )
    if solution.status == 2:  # infeasible
        return None
    if solution.status != 0:
        raise DyncovInputError(f"the travel-aware programme failed: {solution.message}")
    return float(solution.x[s_col])
