"""The planned lawnmowers, the baselines of the feedback laws, on the line and on the plane.

On the line (depth-matched, planned at t = 0): the line is cut into contiguous sectors by the
same least-makespan partition as the coverage-front law (dyncov.laws.front: equal work,
transit from the initial positions included, sweep directions chosen with the cut); each
vehicle transits at full speed to its sweep's start and sweeps the sector once to the other
end at the planned speed v(q), the speed profile at which a single pass over the whole line
gives every point at least C*: starting from v = D(q) / C* (D the dose of one pass per unit
inverse speed, dyncov.dose.line), v(q) is corrected by P(q) / C* a few times and finally
scaled so that min P = C* (by quadrature on the grid).

On the plane: the planned boustrophedon on the lane law's lanes (PlannedLawnmower), each lane
swept once at speeds per column fixed in advance by one linear programme
(dyncov.dose.lane_programme).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from dyncov.dose.lane_programme import lane_programme
from dyncov.dose.line import one_pass_speed
from dyncov.laws.lanes import LaneController
from dyncov.laws.sectors import partition
from dyncov.modes import NO_TARGET, Mode
from dyncov.motion import check_line_positions

if TYPE_CHECKING:
    from dyncov.config import ControllerConfig
    from dyncov.coverage import StepIntegrals
    from dyncov.domain import Domain
    from dyncov.motion import LineMotion, PlaneMotion
    from dyncov.sensor import PlanarSensorModel, SensorModel
    from dyncov.surface import SurfaceDomain

PROGRAMME_BUDGET = 3.0e6
"""Constraint entries (points x lanes x columns within the beam's reach) up to which the
planar lawnmower solves the lane-speed programme: a 12 m survey at 0.25 m cells holds 1.3e6
(6 s); a 20 m one, 9e6, did not finish in 15 minutes, and takes the lane-by-lane estimate."""
DEFAULT_TRANSIT_SPEED = 2.0
"""m/s, used for transit when the configuration is unsaturated."""
PROFILE_ITERATIONS = 50
"""Iterations of dyncov.dose.line.one_pass_speed for the lawnmower's plan: 8 left the profile
8 % above C* everywhere (it is scaled to the worst point); 50 measured 1.04 / 1.05 / 1.04 / 1.09x
the LP limit for N = 1 / 2 / 4 / 8 (seeds 0-4, median); 100-200 gave outliers (1.28-1.42x)."""


class LawnmowerController:
    """Transit to the sector start at full speed, then sweep at the planned speed v(q).

    Its arrays ``modes`` (dyncov.Mode, int8; LAWNMOWER until it stops) and ``targets``
    (always -1: NO_TARGET) have shape (n_vehicles,).

    Parameters
    ----------
    starts : ndarray, shape (n_vehicles,)
        Where each vehicle's sweep starts, m.
    ends : ndarray, shape (n_vehicles,)
        Where each vehicle's sweep ends, m.
    profile_x : ndarray, shape (J,)
        The grid q of the speed profile, m.
    profile_speed : ndarray, shape (J,)
        The planned speed v(q) on that grid, m/s.
    transit_speed : float
        The speed of the transit to the sweep's start, m/s.
    dt : float
        The forward-Euler step, s.
    """

    def __init__(
        self,
        starts: np.ndarray,
        ends: np.ndarray,
        profile_x: np.ndarray,
        profile_speed: np.ndarray,
        transit_speed: float,
        dt: float,
    ):
        self.starts = starts
        self.ends = ends
        self.profile_x = profile_x
        self.profile_speed = profile_speed
        self.transit_speed = transit_speed
        self.dt = dt
        n = starts.shape[0]
        self.modes = np.full(n, Mode.LAWNMOWER, dtype=np.int8)
        self.targets = np.full(n, NO_TARGET, dtype=np.int64)
        self.sweeping = np.zeros(n, dtype=bool)
        self.active = np.ones(n, dtype=bool)

    def fail(self, vehicle: int) -> None:
        """Vehicle ``vehicle`` has stopped for good; the plan of the others is kept.

        Parameters
        ----------
        vehicle : int
            Index of the lost vehicle.
        """
        self.active[vehicle] = False

    def command(
        self, positions: np.ndarray, integrals: StepIntegrals, coverage: np.ndarray
    ) -> np.ndarray:
        """Velocity commands of the plan: transit to the start, then sweep at v(q).

        A vehicle transits at ``transit_speed`` until it reaches its start, then sweeps
        towards its end at v(q) (1 / v interpolated linearly on the profile) and stops there.

        Parameters
        ----------
        positions : ndarray, shape (n_vehicles,)
            The vehicles' positions on the line, m.
        integrals : StepIntegrals
            The step's integrals (not read: the plan has no feedback).
        coverage : ndarray, shape (n_points,)
            The current P (not read).

        Returns
        -------
        ndarray, shape (n_vehicles,)
            The commands, m/s (zero for a lost vehicle).
        """
        gap = self.starts - positions
        self.sweeping |= np.abs(gap) < 1e-9
        transit = np.clip(gap / self.dt, -self.transit_speed, self.transit_speed)
        remaining = self.ends - positions
        # 1 / v interpolated linearly: a cell is crossed in the time the plan gives it
        speed = 1.0 / np.interp(positions, self.profile_x, 1.0 / self.profile_speed)
        sweep = np.where(
            np.abs(remaining) <= speed * self.dt, remaining / self.dt, np.sign(remaining) * speed
        )
        return np.where(self.active, np.where(self.sweeping, sweep, transit), 0.0)

    def stop(self) -> None:
        """e = 0: every vehicle stops."""
        self.modes[:] = Mode.STOPPED


def plan_lawnmower(
    domain: Domain,
    sensor: SensorModel,
    config: ControllerConfig,
    initial_positions: ArrayLike,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Sectors and sweep directions of the depth-matched lawnmower, and its speed profile.

    Parameters
    ----------
    domain : dyncov.Domain
        The seabed curve.
    sensor : dyncov.SensorModel
        The sensor model on the line.
    config : dyncov.ControllerConfig
        The controller settings (c_star, max_speed, line_start, line_end).
    initial_positions : array_like, shape (n_vehicles,)
        The vehicles' positions at t = 0, m, on [line_start, line_end].

    Returns
    -------
    starts : ndarray, shape (n_vehicles,)
        Where each vehicle's sweep starts, m (in the order of ``initial_positions``).
    ends : ndarray, shape (n_vehicles,)
        Where each vehicle's sweep ends, m (a vehicle without a sector: both its position).
    profile_x : ndarray, shape (J,)
        The grid q of the speed profile, m.
    profile_speed : ndarray, shape (J,)
        The planned speed v(q), m/s.
    """
    positions = check_line_positions(initial_positions, config)
    profile_x, profile_speed = one_pass_speed(domain, sensor, config, iterations=PROFILE_ITERATIONS)
    transit = config.max_speed if config.max_speed is not None else DEFAULT_TRANSIT_SPEED
    density = 1.0 / np.interp(domain.x, profile_x, profile_speed)  # s per m of sweep
    is_open = domain.weights > 0
    order, ends_index, directions, _ = partition(positions, domain.x, density, is_open, transit)
    starts_index = np.concatenate(([0], ends_index[:-1] + 1))
    starts = np.empty(positions.shape[0])
    ends = np.empty(positions.shape[0])
    for k, vehicle in enumerate(order):
        if ends_index[k] < starts_index[k]:  # no sector: stay put
            starts[vehicle] = ends[vehicle] = positions[vehicle]
            continue
        a, b = domain.x[starts_index[k]], domain.x[ends_index[k]]
        starts[vehicle], ends[vehicle] = (a, b) if directions[k] > 0 else (b, a)
    return starts, ends, profile_x, profile_speed


class PlannedLawnmower(LaneController):
    """The planned boustrophedon baseline on the lane law's lanes: each lane is swept across
    the whole workspace, [x_min, x_max] (a survey line runs past the area), once, at speeds
    fixed in advance per grid column by the lane-speed programme
    (dyncov.dose.lane_programme: the least total sweep time in which every point receives
    C*(1 + margin) from one sweep of every lane), with no feedback from P but one: a lane
    left with open points is swept again at its planned speed, as a survey re-runs a line
    with gaps. The lane law's spacing is narrowed to make the lane count a multiple of N,
    the lanes are cut into N contiguous blocks of as many lanes, one per vehicle in the order
    of their y, and the programme minimises the longest block's sweep time (without a
    multiple of N: the least total time, cut into blocks of equal planned time, each lane's
    sweep plus the step to the next lane at u_max).

    Where the programme would exceed PROGRAMME_BUDGET constraint entries (points x lanes x
    columns in reach: a 20 m survey at 0.25 m cells), the speeds are the single-lane
    estimate instead:

        v_l(x) = min(u_max, min over lane l's strip points p in column x of
                     sum_m [C(x_p - x_min, a_pm, H_p) - C(x_p - x_max, a_pm, H_p)]
                     / (C* (1 + margin))),

    (every lane assumed swept at lane l's speed there), and the blocks are the lane law's.

    It is built with the arguments of :class:`LaneController` (config.max_speed must be set).
    The solved programme is the attribute ``programme`` (None for the estimate).
    """

    def __init__(self, *args: Any, **kwargs: Any):
        n_vehicles = int(args[0] if args else kwargs["n_vehicles"])
        # as many lanes as a multiple of N, so that equal blocks hold whole lanes (11 lanes for
        # 2 vehicles left one 43 s lane over, 1.09x the makespan)
        super().__init__(*args, **{"lane_multiple": n_vehicles, **kwargs})
        target = self.config.c_star * (1.0 + self.config.coverage_margin)
        x_min, x_max = self.bounds[:2]
        depth = self.depth.reshape(self.domain.y.shape[0], self.domain.x.shape[0])
        self.programme = None
        if self._programme_size(depth) <= PROGRAMME_BUDGET:
            lanes = self.lane_y.shape[0]
            self.lane_block = None
            if lanes % n_vehicles == 0:  # equal blocks of whole lanes, their makespan least
                self.lane_block = np.arange(lanes) // (lanes // n_vehicles)
            self.programme = lane_programme(
                self.dose, self.lane_y, self.domain.x, self.domain.y, depth, target,
                self.config.max_speed, (x_min, x_max), blocks=self.lane_block,
            )  # fmt: skip
            return
        x = self.domain.x[None, :]
        self.planned_speed = []
        for rows, points in zip(self.lane_rows, self.lane_points, strict=True):
            depth = self.depth[points]
            total = np.zeros(points.shape)
            for y_m in self.lane_y:
                across = self.domain.y[rows][:, None] - y_m
                total += self.dose.cumulative(x - x_min, across, depth) - self.dose.cumulative(
                    x - x_max, across, depth
                )
            self.planned_speed.append(np.minimum(self.config.max_speed, total.min(axis=0) / target))

    def _programme_size(self, depth):
        """Constraint entries of the lane-speed programme: every grid point against the
        lanes within the table's across reach and the columns within its along reach."""
        deepest = float(depth.max())
        lanes = min(self.lane_y.size, 1 + 2 * self.dose.across[-1] * deepest / self.spacing)
        x = self.domain.x
        columns = min(x.size, 1 + 2 * self.dose.reach * deepest / float(np.min(np.diff(x))))
        return depth.size * lanes * columns

    def _blocks(self, positions, need, lane_open):
        if self.programme is None:
            return super()._blocks(positions, need, lane_open)
        alive = np.flatnonzero(~self.failed)
        order = alive[np.argsort(positions[alive, 1])]
        if self.lane_block is not None and order.size == np.unique(self.lane_block).size:
            return order[self.lane_block]  # the programme's blocks, in the order of y
        work = self.programme.lane_time + self.spacing / self.config.max_speed
        return self._equal_work_blocks(work, positions)

    def _take_lane(self, i, positions, lane_open, is_open):
        super()._take_lane(i, positions, lane_open, is_open)
        if self.lane[i] != NO_TARGET:  # the whole line, from one side of the workspace
            x_min, x_max = self.bounds[:2]
            forward = self.direction[i] > 0
            self.start[i], self.end[i] = (x_min, x_max) if forward else (x_max, x_min)

    def _lane_command(self, i, q, need, lane_open, lane_open_all):
        command = super()._lane_command(i, q, need, lane_open, lane_open_all)
        if self.modes[i] == Mode.SWEEP:
            self.modes[i] = Mode.LAWNMOWER
        return command

    def _front_speed(self, i, q, need, lane_open, lane_open_all):
        if self.programme is not None:
            return self.programme.step_speed(
                int(self.lane[i]), float(q[0]), self.direction[i], self.config.time_step
            )
        column = int(np.clip(np.searchsorted(self.domain.x, q[0]), 0, self.domain.x.size - 1))
        return float(self.planned_speed[self.lane[i]][column])


def line_lawnmower(
    motion: LineMotion, domain: Domain, sensor: SensorModel, config: ControllerConfig
) -> LawnmowerController:
    """The depth-matched lawnmower of a line mission, planned from ``motion``'s initial
    positions (a LawnmowerController).

    Parameters
    ----------
    motion : dyncov.motion.LineMotion
        The vehicles' kinematics (their initial positions).
    domain : dyncov.Domain
        The seabed curve.
    sensor : dyncov.SensorModel
        The sensor model on the line.
    config : dyncov.ControllerConfig
        The controller settings.

    Returns
    -------
    LawnmowerController
        The planned controller.
    """
    starts, ends, profile_x, profile_speed = plan_lawnmower(
        domain, sensor, config, motion.initial_positions
    )
    transit = config.max_speed if config.max_speed is not None else DEFAULT_TRANSIT_SPEED
    return LawnmowerController(starts, ends, profile_x, profile_speed, transit, config.time_step)


def planar_lawnmower(
    motion: PlaneMotion,
    domain: SurfaceDomain,
    sensor: PlanarSensorModel,
    config: ControllerConfig,
) -> PlannedLawnmower:
    """The planned boustrophedon of a planar mission on the lane law's lanes and blocks (a
    PlannedLawnmower).

    Parameters
    ----------
    motion : dyncov.motion.PlaneMotion
        The vehicles' kinematics (their initial positions, workspace and bounds).
    domain : dyncov.SurfaceDomain
        The surface to cover.
    sensor : dyncov.PlanarSensorModel
        The planar sensor model.
    config : dyncov.ControllerConfig
        The controller settings.

    Returns
    -------
    PlannedLawnmower
        The planned controller.
    """
    n_vehicles = motion.initial_positions.shape[0]
    distance = motion.workspace.collision_distance
    return PlannedLawnmower(n_vehicles, config, domain, sensor, distance, motion.bounds)
