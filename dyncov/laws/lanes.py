"""The lane law: the coverage-front law of dyncov.laws.front carried to the plane (this project's,
not the paper's). Every step it reads only the coverage P and the positions q_i.

1. Lanes. Straight lanes along x cross the surface, on both edges y_min and y_max and evenly
   between them, at most s apart. D(a, H) is the dose of a whole pass at across-lane offset
   a and depth H per unit inverse speed (dyncov.dose.lanes); lanes s apart swept one after the
   other at one speed cover s min_a sum_k D(a - k s, H) per unit inverse speed, at most the
   integral of D over a. The spacing s is the widest that loses at most SPACING_LOSS of that
   at the shallowest depth H_min (where the beam is narrowest). Lane l answers for its strip
   |y - y_l| <= s/2; point p needs d(p) = C*(1 + margin) - P(p) while it is open (P < C*),
   and a lane is open while its strip holds an open point.
2. Blocks. At the first step the lanes are cut into N contiguous blocks of equal work, one
   per vehicle in the order of their y. A lane's work is the integral along it of the largest
   d(p) / sum_m D(a_pm, H_p) over its strip (the time its pass takes if every lane is swept
   once at one speed), plus its overshoot of one reach at each end.
3. Legs. A vehicle without a lane takes the next open lane of its block in its progression
   (the direction in which it goes through its block, +y for every block or -y for every
   block, whichever has the nearer farthest start), else the first open lane of its block in
   that direction (starting a progression), else the
   nearest open lane that no vehicle holds within ``collision_distance`` (it helps, with no
   progression); none: it waits. It crosses at u_max to one reach before the end of the
   lane's open points nearer to it, and sweeps to one reach past the other end (the reach:
   the least along-lane offset at which a point ahead still has all but LOBE_LOSS of its
   pass to come, at the deepest point). A vehicle that the collision filter holds for
   STUCK_TIME gives its lane up and does not take it again for as long.
4. Speed of a sweep, at along-lane position q, heading e (+-1), ending at x_e:

       v = min(u_max, min over the lane's open strip points p near the vehicle
               (-reach <= o <= 2 reach) of [C(o, a, H) - C(o_end, a, H) + F(p)] / d(p)),

   o = e (x_p - q), o_end = e (x_p - x_e), C the pass's cumulative dose (dyncov.dose.lanes),
   F(p) the sum of D(a_pm, H_p) over the open lanes m that a progression (this vehicle's or
   a neighbour's) will still reach, as if swept at this speed (the steady state): the least
   speed at which what is still to come meets each point's need. At a constant speed that
   bound does not change as the vehicle moves, so the binding point is met exactly. Points
   whose dose to come is below NEGLIGIBLE of a pass, or that could only be met below
   1 / SCALE_CAP of a fresh pass's speed (left behind), do not count. Across the lane
   u_y = (y_l - q_y) / LANE_TIME; the fleet loop saturates the command to u_max.
5. Avoidance is the fleet loop's collision filter (dyncov.collision).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from dyncov.dose.lanes import LaneDose
from dyncov.errors import DyncovInputError
from dyncov.modes import NO_TARGET, Mode

if TYPE_CHECKING:
    from dyncov.config import ControllerConfig
    from dyncov.coverage import StepIntegrals
    from dyncov.sensor import PlanarSensorModel
    from dyncov.surface import SurfaceDomain

STUCK_TIME = 2.0
"""s: a vehicle with a lane that has not moved this long gives it up (and does not take it
again for as long)."""
LANE_TIME = 0.5
"""s: time constant of the across-lane correction."""
ACROSS_REACH = 0.5
"""Across-lane offsets up to this times the depth are tabulated and predicted."""
LOBE_LOSS = 0.1
"""Fraction of a pass's dose given up at each end of a sweep (sets the sweep's reach)."""
NEGLIGIBLE = 0.02
"""A point whose dose still to come in this pass is below this fraction of its whole pass
does not set the speed (its ratio would be noise)."""
SCALE_CAP = 1.2
"""A point that this pass could only finish at a speed below 1 / SCALE_CAP of a fresh pass's
(P = 0) is left for a later pass rather than finished by crawling."""
SPACING_TRIALS = 96
"""Lane spacings tried, between 0.01 and 0.2 times the shallowest depth, when choosing s."""
SPACING_LOSS = 0.01
"""The steady state of the chosen lane spacing covers at least 1 - SPACING_LOSS of the area a
pass's whole dose could (step 1)."""


class LaneController:
    """The lane law on a SurfaceDomain; see the module docstring.

    Its arrays ``modes`` (dyncov.Mode, int8; TRANSIT at first) and ``targets`` (each
    vehicle's lane index, or -1: NO_TARGET) have shape (n_vehicles,).

    Parameters
    ----------
    n_vehicles : int
        Number of vehicles N.
    config : ControllerConfig
        The controller settings read: c_star, coverage_margin, max_speed (which must be
        set), time_step.
    domain : dyncov.SurfaceDomain
        The surface to cover.
    sensor : dyncov.PlanarSensorModel
        The planar sensor model (``evaluate``, ``line_height``).
    collision_distance : float
        d_min of the fleet, m (lanes are not shared closer than it).
    bounds : sequence of 4 float
        (x_min, x_max, y_min, y_max), m: where the vehicles may go (sweeps are clipped).
    spacing : float or None
        The lane spacing s, m, > 0 (None: chosen as in step 1).
    lane_multiple : int
        With ``spacing`` None, the spacing is narrowed so that the lane count is a multiple
        of this (as long as it stays no finer than the surface's rows; default 1).
    """

    def __init__(
        self,
        n_vehicles: int,
        config: ControllerConfig,
        domain: SurfaceDomain,
        sensor: PlanarSensorModel,
        collision_distance: float,
        bounds: Sequence[float],
        spacing: float | None = None,
        lane_multiple: int = 1,
    ):
        if config.max_speed is None:
            raise DyncovInputError('law = "lanes" needs a speed limit: max_speed must be set')
        self.config = config
        self.domain = domain
        depth = sensor.line_height - domain.z
        self.depth = depth.ravel()
        self.dose = LaneDose(sensor, ACROSS_REACH)
        self.across_reach = ACROSS_REACH * float(depth.max())  # m
        # no finer than the grid's rows: a lane between two rows would answer for no point
        row_step = float(np.min(np.diff(domain.y))) if domain.y.shape[0] > 1 else 0.0
        if spacing is None:
            self.spacing = max(self._spacing(float(depth.min())), row_step)
        else:
            self.spacing = float(spacing)
            if not (np.isfinite(self.spacing) and self.spacing > 0):
                raise DyncovInputError(f"spacing = {spacing!r}: must be > 0 m")
            if self.spacing < row_step:
                raise DyncovInputError(
                    f"spacing = {spacing!r}: finer than the surface's rows ({row_step:g} m "
                    "apart): lanes between rows would answer for no point"
                )
        self.reach = self._lobe_reach(float(depth.max()))
        self.collision_distance = float(collision_distance)
        self.bounds = tuple(bounds)
        x_min, x_max, y_min, y_max = domain.bounds
        # lanes on both edges and between them at most s apart: an edge point lies under a
        # lane (the surface's edge has no lanes beyond it to share its dose)
        n_gaps = max(1, int(np.ceil((y_max - y_min) / self.spacing - 1e-9)))
        lanes = n_gaps + 1
        if spacing is None and y_max > y_min and lanes % lane_multiple:
            narrowed = (y_max - y_min) / (lanes + (-lanes) % lane_multiple - 1)
            if narrowed >= row_step:
                self.spacing = narrowed
                n_gaps = int(round((y_max - y_min) / narrowed))
        self.lane_y = np.linspace(y_min, y_max, n_gaps + 1) if y_max > y_min else np.array([y_min])
        half = 0.5 * (y_max - y_min) / n_gaps
        rows = [
            np.flatnonzero(np.abs(domain.y - y) <= half + 1e-9 * max(1.0, abs(y)))
            for y in self.lane_y
        ]
        self.lane_rows = rows
        nx = domain.x.shape[0]
        self.lane_points = [(r[:, None] * nx + np.arange(nx)[None, :]) for r in rows]
        self.lane_full = [
            self.dose.full(domain.y[r][:, None] - y, self.depth[p])
            for r, y, p in zip(rows, self.lane_y, self.lane_points, strict=True)
        ]
        # every lane swept once at one speed gives p the dose sum_m D(a_pm, H_p) per unit
        # inverse speed: the blocks' work estimate
        self.lane_total = [
            sum(self.dose.full(domain.y[r][:, None] - y_m, self.depth[p]) for y_m in self.lane_y)
            for r, p in zip(rows, self.lane_points, strict=True)
        ]
        self.block = None
        self.lane = np.full(n_vehicles, NO_TARGET, dtype=np.int64)
        self.direction = np.zeros(n_vehicles)
        self.start = np.zeros(n_vehicles)
        self.swept = np.zeros(self.lane_y.shape[0], dtype=bool)  # swept to its end once
        self.progress = np.zeros(n_vehicles, dtype=np.int64)  # +-1: the block's lane order
        self.clock = 0.0
        self.last_position = None
        self.stuck_since = np.zeros(n_vehicles)
        self.blocked_until = np.full(n_vehicles, -np.inf)
        self.end = np.zeros(n_vehicles)
        self.sweeping = np.zeros(n_vehicles, dtype=bool)
        self.failed = np.zeros(n_vehicles, dtype=bool)
        self.modes = np.full(n_vehicles, Mode.TRANSIT, dtype=np.int8)
        self.targets = np.full(n_vehicles, NO_TARGET, dtype=np.int64)

    def _spacing(self, shallowest):
        """The widest spacing whose steady state loses at most SPACING_LOSS: lanes at s swept
        one after the other at one speed v give p the dose sum_k D(a_p - k s) / v, so the
        least of that sum over a, times s, is the area covered per unit inverse speed; its
        ceiling (s -> 0) is the integral of D over a."""
        across = self.dose.across * shallowest
        full = self.dose.full(across, shallowest)
        ceiling = 2.0 * np.sum(0.5 * (full[1:] + full[:-1]) * np.diff(across))
        best = None
        for spacing in np.linspace(0.01, 0.2, SPACING_TRIALS) * shallowest:
            k = np.arange(-int(across[-1] / spacing), int(across[-1] / spacing) + 1)
            offsets = np.linspace(0.0, spacing / 2, 11)
            total = self.dose.full(offsets[:, None] - k[None, :] * spacing, shallowest).sum(axis=1)
            if spacing * total.min() >= (1.0 - SPACING_LOSS) * ceiling:
                best = spacing
        return float(best if best is not None else 0.01 * shallowest)

    def _lobe_reach(self, deepest):
        """The least along-lane offset o at which a point ahead still has all but LOBE_LOSS
        of its pass to come, C(o) >= (1 - LOBE_LOSS) D, under the track at the deepest point
        (the widest beam): a sweep starts and ends this far beyond the open points."""
        along = deepest * self.dose.along[self.dose.along >= 0]
        cumulative = self.dose.cumulative(along, 0.0, deepest)
        full = self.dose.full(0.0, deepest)
        return float(along[np.argmax(cumulative >= (1.0 - LOBE_LOSS) * full)])

    # ----------------------------------------------------------------------------------
    def fail(self, vehicle: int) -> None:
        """Vehicle ``vehicle`` has stopped for good: it gives its lane up.

        Parameters
        ----------
        vehicle : int
            Index of the lost vehicle.
        """
        self.failed[vehicle] = True
        self.lane[vehicle] = NO_TARGET
        self.sweeping[vehicle] = False

    def stop(self) -> None:
        """e = 0: every vehicle stops and holds no lane."""
        self.modes[:] = Mode.STOPPED
        self.targets[:] = NO_TARGET

    def command(
        self, positions: np.ndarray, integrals: StepIntegrals, coverage: np.ndarray
    ) -> np.ndarray:
        """(N, 2) velocity commands, m/s.

        Steps 2-4 of the module docstring: the blocks at the first call, then each vehicle's
        lane and its transit or sweep command.

        Parameters
        ----------
        positions : ndarray, shape (N, 2)
            The vehicles' positions q_i, m.
        integrals : StepIntegrals
            The step's integrals (not read: the law reads only P and the positions).
        coverage : ndarray, shape (M,)
            The current P at every grid point (units of P).

        Returns
        -------
        ndarray, shape (N, 2)
            The commands, m/s (zero for a lost vehicle or one without a lane), before
            saturation.
        """
        cfg = self.config
        need = cfg.c_star * (1.0 + cfg.coverage_margin) - coverage
        is_open = coverage < cfg.c_star
        lane_open = [is_open[p] for p in self.lane_points]
        any_open = np.array([np.any(o) for o in lane_open])
        if self.block is None:
            self.block = self._blocks(positions, need, lane_open)
            self.heading_up = self._common_progression(positions, lane_open)
        command = np.zeros_like(positions)
        stuck = self._stuck(positions)
        for i in np.argsort(positions[:, 1]):
            if self.failed[i]:
                continue
            lane = self.lane[i]
            if stuck[i]:  # held by the collision filter for STUCK_TIME: give the lane up
                self.blocked_until[i] = self.clock + STUCK_TIME
                self.stuck_since[i] = self.clock
            finished = lane != NO_TARGET and self._past_end(i, positions)
            if finished:
                self.swept[lane] = True
            if lane == NO_TARGET or stuck[i] or finished or not np.any(lane_open[lane]):
                self._take_lane(i, positions, lane_open, any_open)
                lane = self.lane[i]
            if lane == NO_TARGET:
                self.modes[i] = Mode.STOPPED
                continue
            command[i] = self._lane_command(i, positions[i], need, lane_open[lane], any_open)
        self.targets[:] = self.lane
        self.clock += self.config.time_step
        return command

    def _stuck(self, positions):
        """Vehicles with a lane that have not moved for STUCK_TIME (the collision filter holds
        them: another vehicle is in the way)."""
        moved = (
            np.ones(positions.shape[0], dtype=bool)
            if self.last_position is None
            else np.any(positions != self.last_position, axis=1)
        )
        self.last_position = positions.copy()
        idle = (self.lane == NO_TARGET) | moved
        self.stuck_since[idle] = self.clock
        return self.clock - self.stuck_since >= STUCK_TIME

    def _blocks(self, positions, need, lane_open):
        """Contiguous blocks of lanes of equal work, one per vehicle in the order of y."""
        dx = np.gradient(self.domain.x)
        work = []
        for p, o, total in zip(self.lane_points, lane_open, self.lane_total, strict=True):
            dwell = np.max(np.where(o, np.maximum(need[p], 0) / total, 0.0), axis=0)
            # the sweep's overshoot, one reach beyond each end, at the end columns' dwell
            work.append(np.sum(dwell * dx) + self.reach * (dwell[0] + dwell[-1]))
        return self._equal_work_blocks(np.array(work), positions)

    def _equal_work_blocks(self, work, positions):
        """Each lane's vehicle: contiguous blocks of lanes of equal ``work``, one per vehicle
        still alive, in the order of their y."""
        alive = np.flatnonzero(~self.failed)
        order = alive[np.argsort(positions[alive, 1])]
        cumulative = np.cumsum(work) / max(work.sum(), 1e-300)
        share = np.minimum(np.floor(cumulative * order.size - 1e-9), order.size - 1)
        return order[np.maximum(share, 0).astype(np.int64)].astype(np.int64)

    def _common_progression(self, positions, lane_open):
        """Whether every block is gone through towards +y (else -y): the direction whose
        farthest start (a block's first lane) is nearest. All blocks going one way, a block's
        first lane has the previous block's last lanes still to come beside it (step 4)."""
        farthest = {}
        for up in (True, False):
            farthest[up] = 0.0
            for i in np.flatnonzero(~self.failed):
                lanes = np.flatnonzero(self.block == i)
                if lanes.size:
                    start = lanes[0] if up else lanes[-1]
                    distance = self._distance_to(positions[i], start, lane_open[start])
                    farthest[up] = max(farthest[up], distance)
        return farthest[True] <= farthest[False]

    def _open_extent(self, lane, lane_open):
        columns = np.flatnonzero(np.any(lane_open, axis=0))
        return self.domain.x[columns[0]], self.domain.x[columns[-1]]

    def _take_lane(self, i, positions, lane_open, is_open):
        """Next lane of vehicle i (step 3): the next open lane of its block in its
        progression, else its block's first open lane in the common direction (a progression
        starts there), else the nearest open lane nobody holds within collision_distance."""
        previous = self.lane[i]
        self.lane[i] = NO_TARGET
        self.sweeping[i] = False
        q = positions[i]
        # a lane swept once keeps open points that the lanes after it will finish (step 4
        # counts on them): it is swept again only once no open lane is left unswept
        fresh = is_open & ~self.swept
        open_lanes = np.flatnonzero(fresh if np.any(fresh) else is_open)
        if open_lanes.size == 0:
            return
        held = {int(self.lane[j]) for j in range(self.lane.shape[0]) if self.lane[j] >= 0}
        blocked = self.blocked_until[i] > self.clock
        usable = [
            lane
            for lane in open_lanes
            if lane not in held
            and not (blocked and lane == previous)
            and not self._crowded(i, lane, positions)
        ]
        own = [lane for lane in usable if self.block[lane] == i]
        choice = None
        if own and previous != NO_TARGET and self.progress[i] != 0:
            ahead = [lane for lane in own if (lane - previous) * self.progress[i] > 0]
            if ahead:
                choice = min(ahead, key=lambda lane: abs(lane - previous))
        if choice is None and own:
            # a progression starts at the block's first open lane in the common direction and
            # goes through all of them
            choice = min(own) if self.heading_up else max(own)
            self.progress[i] = 1 if self.heading_up else -1
        if choice is None:
            if not usable:
                return  # every open lane is held, or swept within collision_distance: wait
            choice = min(usable, key=lambda lane: self._distance_to(q, lane, lane_open[lane]))
            self.progress[i] = 0  # helping: no lanes of its own to predict
        lo, hi = self._open_extent(choice, lane_open[choice])
        direction = 1.0 if abs(lo - q[0]) <= abs(hi - q[0]) else -1.0
        start, finish = (lo, hi) if direction > 0 else (hi, lo)
        x_min, x_max = self.bounds[:2]
        self.lane[i] = choice
        self.direction[i] = direction
        self.start[i] = np.clip(start - direction * self.reach, x_min, x_max)
        self.end[i] = np.clip(finish + direction * self.reach, x_min, x_max)

    def _distance_to(self, q, lane, lane_open):
        lo, hi = self._open_extent(lane, lane_open)
        return min(np.hypot(end - q[0], self.lane_y[lane] - q[1]) for end in (lo, hi))

    def _crowded(self, i, lane, positions):
        """Whether another vehicle sweeps or holds a lane within collision_distance."""
        for j in range(self.lane.shape[0]):
            if j == i or self.failed[j] or self.lane[j] == NO_TARGET:
                continue
            if abs(self.lane_y[self.lane[j]] - self.lane_y[lane]) < self.collision_distance:
                return True
        return False

    def _past_end(self, i, positions):
        return self.sweeping[i] and self.direction[i] * (positions[i, 0] - self.end[i]) >= -1e-9

    def _lane_command(self, i, q, need, lane_open, lane_open_all):
        lane = self.lane[i]
        y_lane = self.lane_y[lane]
        u_max = self.config.max_speed
        if not self.sweeping[i]:
            target = np.array([self.start[i], y_lane])
            offset = target - q
            distance = np.hypot(offset[0], offset[1])
            if distance <= u_max * self.config.time_step:
                self.sweeping[i] = True
            else:
                self.modes[i] = Mode.TRANSIT
                return offset / distance * u_max
        self.modes[i] = Mode.SWEEP
        direction = self.direction[i]
        speed = self._front_speed(i, q, need, lane_open, lane_open_all)
        across = (y_lane - q[1]) / LANE_TIME
        return np.array([direction * speed, across])

    def _future_dose(self, i, lane, across, depth, lane_open_all):
        """Dose per unit inverse speed that the lanes some vehicle's progression will still
        reach give these points (across: offsets from lane ``lane``): the open lanes of
        vehicle i's block ahead of it, and the open lanes of another vehicle's block ahead of
        that vehicle; each assumed swept at this lane's speed, as in the steady state."""
        reach = self.across_reach + self.spacing
        nearby = np.flatnonzero(np.abs(self.lane_y - self.lane_y[lane]) <= reach)
        shifts = []
        for other in nearby:
            if other == lane or not lane_open_all[other] or self.swept[other]:
                continue
            j = self.block[other]
            if self.failed[j] or self.progress[j] == 0:
                continue
            current = lane if j == i else self.lane[j]
            if current == NO_TARGET or self.block[current] != j:
                continue
            if self.progress[j] * (other - current) > 0:
                shifts.append(self.lane_y[other] - self.lane_y[lane])
        if not shifts:
            return np.zeros(across.shape)
        shifts = np.array(shifts).reshape((-1,) + (1,) * across.ndim)
        return self.dose.full(across[None] - shifts, depth[None]).sum(axis=0)

    def _front_speed(self, i, q, need, lane_open, lane_open_all):
        lane = self.lane[i]
        direction = self.direction[i]
        points = self.lane_points[lane]
        x = self.domain.x
        ahead = direction * (x - q[0])
        columns = np.flatnonzero((ahead >= -self.reach) & (ahead <= 2 * self.reach))
        u_max = self.config.max_speed
        if columns.size == 0:
            return u_max
        p = points[:, columns]
        mask = lane_open[:, columns] & (need[p] > 0)
        if not np.any(mask):
            return u_max
        rows = self.lane_rows[lane]
        across = (self.domain.y[rows][:, None] - self.lane_y[lane]) * np.ones((1, columns.size))
        depth = self.depth[p]
        to_come = self.dose.cumulative(ahead[columns][None, :], across, depth) - (
            self.dose.cumulative(direction * (x[columns] - self.end[i])[None, :], across, depth)
        )
        full = self.lane_full[lane][:, columns]
        mask &= to_come >= NEGLIGIBLE * full
        future = self._future_dose(i, lane, across, depth, lane_open_all)
        ratio = (to_come + future) / np.maximum(need[p], 1e-300)
        # a point this pass has left behind (it could only be finished by crawling) is left
        # for a later pass: its ratio is far below that of a fresh pass over it
        fresh = (full + future) / (self.config.c_star * (1.0 + self.config.coverage_margin))
        mask &= ratio * SCALE_CAP >= fresh
        return float(min(u_max, np.min(ratio, where=mask, initial=np.inf)))
