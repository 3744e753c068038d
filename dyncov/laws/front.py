"""The coverage-front law: an efficient feedback controller (this project's, not the paper's).

Every step it reads only the coverage P and the positions q_i (no precomputed plan; the
sectors and legs below are recomputed from them).

1. Pace. From the sensor model (dyncov.dose.line): v_p(q), the one-pass pace, rescaled so that one
   pass over the whole line at v_p gives the median point C*, and the pass-dose table
   B_+(q, x) = integral from q to line_end of S(q', x) / v_p(q') dq'. A pass at the pace over
   the positions a..b gives x the dose B(a..b; x) = |B_+(a, x) - B_+(b, x)|; a pass at
   v_p / alpha gives alpha times that. B_full(x) = B(line_start..line_end; x).
2. Sectors. Point x needs d(x) = C*(1 + margin) - P(x) while it is open (P < C*). Sweeping
   position q in direction s costs tau_s(q) s per metre, the time density of a lone sweep of
   step 4's speed rule over the whole line from d, simulated (dyncov.laws.front_plan). The
   line is cut into contiguous sectors, one per vehicle in the order of their positions, each
   with a sweep direction s_i, so that the latest finishing time max_i t_i is least,
   t_i = (distance from q_i to its sweep's start) / u_max + integral of tau_{s_i} over the
   sector's open points + seam costs (dyncov.laws.sectors: neighbours sweeping opposite ways
   cannot both visit their seam, min_separation apart, and are charged for it; a dynamic
   programme over the directions inside a bisection on the time, refined so that slack ground
   goes to the vehicle that finishes it soonest). The cut is made twice, the second time with
   d less the dose the first cut's crossings at u_max will deliver on the way; it is
   recomputed when a vehicle fails or moves again after a stall and, no sooner than
   ``partition_interval`` after the last cut, as soon as some vehicle's sector has no open
   point left (a cut while every vehicle is still busy only moves the seams under passes that
   are half done).
3. Legs, over the open points [lo, hi] of the sector. A vehicle without a leg after a cut
   crosses at u_max to its sweep's start (lo or hi, as the cut chose) and sweeps from there.
   Later legs: from outside, cross at u_max to the near end; from an end, sweep across; from
   inside, cross at u_max to the nearer end, then sweep back (the other end if a vehicle is in
   the way, or if the next vehicle beyond will start its own sweep there: it is already
   crossing towards that end, or it is inside its open ground, nearer to that end and has it
   as its nearer end; two sweeps starting back to back leave the ground between them short).
   A crossing held back by a neighbour ends where it is, unless that neighbour is itself
   crossing away. A sweep ends at the end of the open ground; a sweep held back by a neighbour
   (two sweeps meeting at a seam) goes on dwelling there for up to BLOCKED_WAIT s, delivering
   to the seam's points, before it ends.
4. Speed of a sweep that began at a and ends at e, at q:

       v_i = min(u_max, v_p(q) / alpha_i),
       alpha_i = max over the points x it answers for of
                 [d(x) - sum_{j != i} alpha_j B(plan_j; x)] / B(q..e; x),

   the least speed at which what is still to come in this pass (at the pace times alpha)
   meets each point's need, with the partners' planned dose predicted: plan_j is the sweep
   j is on (q_j..e_j at its alpha_j) or, while it crosses, the sweep that follows (its open
   ground at the scale the cut charged there: the mean over it of v_p (tau_+ + tau_-) / 2).
   The points: the sector's open points in the main lobe (the
   contiguous run of falling rate around the rate's maximum: sensor-agnostic) or within
   LEAD_SPAN beyond its leading edge, whose dose comes mostly from this pass
   (B(a..e; x) >= B_full(x) / 2) and not nearly all already (B(q..e; x) >= NEGLIGIBLE B_full);
   a point that would need alpha > SCALE_CAP (one the pass has left behind) is left for a
   later pass instead of being finished by crawling. Ground that is done is crossed at u_max.
5. Separation: no vehicle is commanded past the midpoint of its gap to a neighbour less half
   of ``min_separation``, so gaps never close below it.
6. Faults. A lost vehicle leaves the line: the survivors are cut again at once. A stalled
   vehicle stays where it is and still senses, but it sweeps nothing and nobody can pass it:
   while it stalls the line is cut at it, the open points left of it shared among the working
   vehicles on its left and those right of it among those on its right (a side with no
   working vehicle waits for it); when it moves again it takes a sector in a fresh cut.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from dyncov.dose.line import PassDose, main_lobe, one_pass_speed
from dyncov.laws.front_geometry import keep_apart, open_ground
from dyncov.laws.front_plan import sweep_time_density
from dyncov.laws.sectors import partition
from dyncov.modes import NO_TARGET, Mode

if TYPE_CHECKING:
    from dyncov.config import ControllerConfig
    from dyncov.coverage import StepIntegrals
    from dyncov.domain import Domain
    from dyncov.sensor import SensorModel

BLOCKED_WAIT = 1.0
"""s: a sweep held back by a neighbour keeps dwelling at the seam this long before it ends (a
crossing held back ends at once)."""
LEAD_SPAN = 0.05
"""m beyond the main lobe's leading edge where the entering points' need is read."""
REACHED = 1e-6
"""m: a leg has ended when its end is this close."""
SCALE_CAP = 1.1
"""A point that this pass could only finish at more than SCALE_CAP times the pace's dwell is
left for a later pass; the cut's simulated sweeps (dyncov.laws.front_plan) leave it too. With them,
N = 8 seeds 0-4, margin 0.01: 1.1 gave a median of 14.54 s, 1.15 14.57 s, 1.2 14.58 s,
1.5 14.63 s, 1.08 14.62 s; 1.05 and below leave so much for later passes that the cut is
wrong by a second (15.9-18.0 s); margin 0.005 with 1.1 (paper_efficient.toml): 14.50 s.
Before the simulated sweeps, 1.2 was best (1.0 / 1.1 worse)."""
NEGLIGIBLE = 0.02
"""A point whose dose still to come in this pass is below this fraction of B_full does not set
the speed (its ratio would be noise)."""
PACE_ITERATIONS = 8
"""Iterations of dyncov.dose.line.one_pass_speed for the pace (more iterations flatten B_full but
give the pace ripples; 8 measured best: N = 2 median 1.025x the LP limit, 40 gave 1.03-1.07x)."""


class FrontController:
    """The coverage-front law of the module docstring.

    Its arrays ``modes`` (dyncov.Mode, int8; SWEEP at first) and ``targets`` (always -1:
    NO_TARGET) have shape (n_vehicles,).

    Parameters
    ----------
    n_vehicles : int
        Number of vehicles N.
    config : ControllerConfig
        The controller settings read: c_star, max_speed, coverage_margin, min_separation,
        partition_interval, time_step, line_start, line_end.
    domain : dyncov.Domain
        The seabed curve; its points of positive weight are the ones to cover.
    sensor : dyncov.SensorModel
        The sensor model. A sensor whose rates change as it learns the seabed may have
        ``estimate_version`` (the pass-dose table is rebuilt when it changes) and
        ``coverage_model()``, a side-effect-free model of its current rates that the table is
        built from (evaluate itself may ping).
    """

    def __init__(
        self, n_vehicles: int, config: ControllerConfig, domain: Domain, sensor: SensorModel
    ):
        self.config = config
        self.domain = domain
        self.sensor = sensor
        self.speed = config.max_speed if config.max_speed is not None else 2.0
        self.needed = domain.weights > 0
        self.modes = np.full(n_vehicles, Mode.SWEEP, dtype=np.int8)
        self.targets = np.full(n_vehicles, NO_TARGET, dtype=np.int64)
        self.direction = np.zeros(n_vehicles, dtype=np.int64)
        self.transit = np.zeros(n_vehicles, dtype=bool)
        self.leg_end = np.zeros(n_vehicles)
        self.scale = np.zeros(n_vehicles)
        self.plan_from = np.zeros(n_vehicles)
        self.plan_to = np.zeros(n_vehicles)
        self.plan_scale = np.zeros(n_vehicles)
        self.pass_start = np.zeros(n_vehicles)
        self.blocked = np.zeros(n_vehicles, dtype=bool)
        self.held = np.zeros(n_vehicles)  # s a sweep has been held back by a neighbour
        self.makespan = float("nan")  # s, the latest finishing time the last cut predicted
        self.sector = np.zeros((n_vehicles, 2), dtype=np.int64)
        self.preferred = np.zeros(n_vehicles, dtype=np.int64)  # the last cut's sweep direction
        self.cut_scale = np.ones(domain.x.shape[0])  # the last cut's expected sweep scale
        self._version = object()
        self._dose = None
        self._steps_to_partition = 0
        self.active = np.ones(n_vehicles, dtype=bool)
        self.stalled = np.zeros(n_vehicles, dtype=bool)

    def _pass_dose(self):
        version = getattr(self.sensor, "estimate_version", None)
        if self._dose is None or version != self._version:
            model = (
                self.sensor.coverage_model()
                if hasattr(self.sensor, "coverage_model")
                else self.sensor
            )
            self._dose = PassDose(self.domain, model, self.config.line_start, self.config.line_end)
            _, pace = one_pass_speed(
                self.domain, model, self.config, dose=self._dose, iterations=PACE_ITERATIONS
            )
            self._dose.pace(pace, self.config.c_star, self.needed)
            self._version = version
        return self._dose

    def fail(self, vehicle: int) -> None:
        """Vehicle ``vehicle`` has stopped for good: the others take over its sector.

        The sectors are cut again at the next command, busy or not, and every leg starts
        afresh from that cut, in its direction (a leg kept from the old cut sweeps on the way
        it was going; N = 4 / 8, a vehicle lost at 5 s, seeds 10-12: 1.15-1.26x / 1.21-1.42x
        the remaining-work limit with the legs kept, 1.11-1.14x / 1.21-1.28x afresh, and
        1.11-1.19x / 1.21-1.28x afresh only where the cut's direction differs).

        Parameters
        ----------
        vehicle : int
            Index of the lost vehicle.
        """
        self.active[vehicle] = False
        self.modes[vehicle] = Mode.FAILED
        self.scale[vehicle] = self.plan_scale[vehicle] = 0.0
        self.sector[vehicle] = (0, -1)
        self.direction[:] = 0
        self.transit[:] = False
        self._cut_now()

    def stall(self, vehicle: int) -> None:
        """Vehicle ``vehicle`` holds still until :meth:`resume` (step 6).

        It stays an obstacle (nobody passes it) and its dose still counts through P. No cut
        is forced (a stall may be short, and a cut reverses sweeps): the next cut, when some
        vehicle runs out of work, is made on each side of it and shares its open ground.
        Measured on N = 2 / 4 / 8 with a 10 / 5 / 3 s stall from 2 s, seeds 10-12 (times the
        remaining-work limit): a cut at the stall and at the resume with every leg afresh
        1.08-1.10x / 1.12-1.15x / 1.22-1.23x; no cut forced at either 1.08-1.12x (N = 2) and
        1.19-1.20x (N = 8); the cut at the resume only, legs kept, 1.06-1.10x / 1.09-1.12x /
        1.15-1.20x (this law); the same with every leg afresh 1.15-1.20x (N = 4) and
        1.21-1.30x (N = 8).

        Parameters
        ----------
        vehicle : int
            Index of the stalled vehicle.
        """
        self.stalled[vehicle] = True
        self.scale[vehicle] = self.plan_scale[vehicle] = 0.0

    def resume(self, vehicle: int) -> None:
        """Vehicle ``vehicle`` moves again: the sectors are cut again at the next command
        with it among the working vehicles (the others keep their legs; its own starts afresh).

        Parameters
        ----------
        vehicle : int
            Index of the vehicle whose stall ended.
        """
        self.stalled[vehicle] = False
        self.direction[vehicle] = 0
        self.transit[vehicle] = False
        self._cut_now()

    def _cut_now(self):
        """The sectors are cut again at the next command, busy or not."""
        self._steps_to_partition = 0
        self.makespan = float("nan")

    def command(
        self, positions: np.ndarray, integrals: StepIntegrals, coverage: np.ndarray
    ) -> np.ndarray:
        """Velocity commands of the coverage-front law (steps 1-5 of the module docstring).

        Parameters
        ----------
        positions : ndarray, shape (n_vehicles,)
            The vehicles' positions q_i on the line, m.
        integrals : StepIntegrals
            The step's integrals (not read: the law reads only P and the positions).
        coverage : ndarray, shape (n_points,)
            The current P (units of P).

        Returns
        -------
        ndarray, shape (n_vehicles,)
            The commands, m/s (zero for a lost vehicle), clipped so that neighbours keep
            min_separation.
        """
        config = self.config
        dose = self._pass_dose()
        need = config.c_star * (1.0 + config.coverage_margin) - coverage
        is_open = (coverage < config.c_star) & self.needed
        working = np.flatnonzero(self.active & ~self.stalled)
        if self._steps_to_partition <= 0 and np.isfinite(self.makespan):
            # every vehicle still has work: keep the seams
            if all(open_ground(is_open, self.sector[i]).size for i in working):
                self._steps_to_partition = 1
        if self._steps_to_partition <= 0:
            self._partition(positions, dose, need, is_open)
            self._steps_to_partition = max(
                1, int(round(config.partition_interval / config.time_step))
            )
        self._steps_to_partition -= 1
        command = np.zeros(positions.shape[0])
        for i in working:
            command[i] = self._vehicle_command(i, positions, dose, need, is_open)
        return self._keep_apart(positions, command)

    def _partition(self, positions, dose, need, is_open):
        """Step 2 of the module docstring, twice: the second time with the dose that the
        crossings of the first partition (each vehicle's way at full speed to where its sweep
        starts) will deliver on the way taken off the need. With stalled vehicles, each
        stretch between them is cut among the working vehicles in it (step 6)."""
        x = self.domain.x
        expected = need
        self.sector[self.stalled] = (0, -1)
        for _ in range(2):
            # what sweeping costs per metre, in each direction (dyncov.laws.front_plan)
            on_grid = sweep_time_density(
                dose,
                expected,
                is_open,
                self.speed,
                lead_span=LEAD_SPAN,
                negligible=NEGLIGIBLE,
                scale_cap=SCALE_CAP,
            )
            density = np.array([np.interp(x, dose.positions, row) for row in on_grid])
            self.makespan = 0.0
            crossing = np.zeros(x.shape[0])
            for vehicles, first, last in self._stretches(positions):
                span = slice(first, last + 1)
                order, ends, directions, makespan = partition(
                    positions[vehicles],
                    x[span],
                    density[:, span],
                    is_open[span],
                    self.speed,
                    separation=self.config.min_separation,
                )
                self.makespan = max(self.makespan, makespan)
                starts = np.concatenate(([0], ends[:-1] + 1)) + first
                for k, vehicle in enumerate(vehicles[order]):
                    self.sector[vehicle] = (starts[k], ends[k] + first)
                    self.preferred[vehicle] = directions[k]
                    own = open_ground(is_open, self.sector[vehicle])
                    if own.size:
                        goal = x[own[0]] if directions[k] > 0 else x[own[-1]]
                        crossing += dose.between(positions[vehicle], goal) / self.speed
            expected = need - crossing
        # the dwell scale the cut expects a sweep to go at, for the crossings' predictions
        self.cut_scale = density.mean(axis=0) * np.interp(x, dose.positions, dose.pace_speed)

    def _stretches(self, positions):
        """(working vehicles, first, last domain index) of each stretch of the line between
        stalled vehicles that has a working vehicle in it; a point exactly at a stalled
        vehicle's position belongs to the stretch on its right."""
        x = self.domain.x
        walls = np.sort(positions[self.active & self.stalled])
        working = np.flatnonzero(self.active & ~self.stalled)
        bounds = np.concatenate(([-np.inf], walls, [np.inf]))
        stretches = []
        for low, high in zip(bounds[:-1], bounds[1:], strict=True):
            vehicles = working[(positions[working] >= low) & (positions[working] < high)]
            points = np.flatnonzero((x >= low) & (x < high))
            if vehicles.size and points.size:
                stretches.append((vehicles, int(points[0]), int(points[-1])))
        return stretches

    def _vehicle_command(self, i, positions, dose, need, is_open):
        x = self.domain.x
        q = positions[i]
        open_index = open_ground(is_open, self.sector[i])
        mine = np.zeros_like(is_open)
        mine[open_index] = True
        if open_index.size == 0:
            self.modes[i] = Mode.STOPPED
            self.direction[i] = 0
            self.transit[i] = False
            self.scale[i] = self.plan_scale[i] = 0.0
            return 0.0
        lo, hi = x[open_index[0]], x[open_index[-1]]
        s = self.direction[i]
        if s != 0 and not self.transit[i]:
            self.leg_end[i] = hi if s > 0 else lo
        blocked = self.blocked[i] and not (self.transit[i] and self._way_clears(i, positions))
        if blocked and not self.transit[i]:  # a sweep held back at a seam dwells a while
            self.held[i] += self.config.time_step
            blocked = self.held[i] > BLOCKED_WAIT
        else:
            self.held[i] = 0.0
        if s == 0 or blocked or s * (self.leg_end[i] - q) <= REACHED:
            self._plan_leg(i, positions, lo, hi, is_open)
            s = self.direction[i]
        end = self.leg_end[i]
        distance = s * (end - q)
        if self.transit[i]:
            self.modes[i] = Mode.TRANSIT
            self.scale[i] = 0.0
            # what it will give on the sweep across its open ground, at the cut's scale
            self.plan_from[i], self.plan_to[i] = lo, hi
            self.plan_scale[i] = float(np.mean(self.cut_scale[open_index]))
            return s * min(self.speed, distance / self.config.time_step)
        self.modes[i] = Mode.SWEEP
        speed = self._front_speed(i, positions, s, end, dose, need, mine)
        self.plan_from[i], self.plan_to[i], self.plan_scale[i] = q, end, self.scale[i]
        return s * min(speed, distance / self.config.time_step)

    def _plan_leg(self, i, positions, lo, hi, is_open):
        """Step 3 of the module docstring: the next leg of vehicle i, open ground [lo, hi]."""
        q = positions[i]
        s = self.direction[i]
        outside = False
        preferred, self.preferred[i] = self.preferred[i], 0
        if s == 0 and preferred != 0:  # a fresh leg: the cut's direction, from its start
            start = lo if preferred > 0 else hi
            if abs(q - start) <= REACHED:
                s, transit = preferred, False
            else:
                s, transit = (1 if start > q else -1), True
            self._set_leg(i, q, s, transit, start if transit else (hi if s > 0 else lo))
            return
        if abs(q - lo) <= REACHED or (q <= lo and lo == hi):
            s, transit = 1, False
        elif abs(q - hi) <= REACHED:
            s, transit = -1, False
        elif q < lo or q > hi:  # outside: at full speed to the near end
            s, transit, outside = (1 if q < lo else -1), True, True
        elif self.transit[i] and s != 0:  # a crossing stopped short by a neighbour: sweep back
            s, transit = -s, False
        else:  # inside: to the nearer end at full speed (unless a vehicle is in the way)
            s = -1 if q - lo < hi - q else 1
            others = positions[self.active & (np.arange(positions.shape[0]) != i)]
            end = lo if s < 0 else hi
            if np.any((s * (others - q) > 0) & (s * (others - end) < 0)):
                s = -s
            elif self._neighbour_heads_for(i, s, end, positions, is_open):
                s = -s
            transit = True
        if transit:  # outside: to the near end; inside: to the end ahead, then sweep back
            end = (lo if s > 0 else hi) if outside else (lo if s < 0 else hi)
        else:
            end = hi if s > 0 else lo
        self._set_leg(i, q, s, transit, end)

    def _set_leg(self, i, q, s, transit, end):
        self.direction[i], self.transit[i], self.blocked[i] = s, transit, False
        self.leg_end[i] = end
        if not transit:
            self.pass_start[i] = q

    def _way_clears(self, i, positions):
        """Whether the neighbour that holds back vehicle i's crossing is itself crossing away
        from it (the way clears within a fraction of a second: keep going)."""
        s = self.direction[i]
        ahead = np.flatnonzero(self.active & (s * (positions - positions[i]) > 0))
        if ahead.size == 0:
            return False
        j = ahead[np.argmin(np.abs(positions[ahead] - positions[i]))]
        return bool(self.transit[j] and self.direction[j] == s)

    def _neighbour_heads_for(self, i, s, end, positions, is_open):
        """Whether the next vehicle beyond ``end`` (direction s) will start its sweep there: it
        is already crossing towards it, or it is inside its own open ground, nearer to ``end``
        than vehicle i and has ``end``'s side as its nearer end (two sweeps starting back to
        back leave the ground between them short)."""
        x = self.domain.x
        q = positions[i]
        beyond = np.flatnonzero(self.active & (s * (positions - end) > 0))
        if beyond.size == 0:
            return False
        j = beyond[np.argmin(np.abs(positions[beyond] - end))]
        if self.transit[j] and self.direction[j] == -s:
            return True
        own = open_ground(is_open, self.sector[j])
        if own.size == 0:
            return False
        lo_j, hi_j, q_j = x[own[0]], x[own[-1]], positions[j]
        if not (lo_j < q_j < hi_j):
            return False
        near_side = q_j - lo_j if s > 0 else hi_j - q_j
        far_side = hi_j - q_j if s > 0 else q_j - lo_j
        return near_side < far_side and abs(q_j - end) < abs(q - end)

    def _front_speed(self, i, positions, s, end, dose, need, mine):
        """Step 4 of the module docstring."""
        q = positions[i]
        lobe_first, _, lobe_last = main_lobe(dose.rate_at(q))
        x = self.domain.x
        pace = dose.pace_at(q)
        edge = x[lobe_last] if s > 0 else x[lobe_first]
        window = np.arange(lobe_first, lobe_last + 1)
        lead = np.flatnonzero((s * (x - edge) > 0) & (s * (x - edge) <= LEAD_SPAN))
        window = np.concatenate((window, lead))
        window = window[mine[window]]
        scale = 0.0
        if window.size:
            total = dose.paced_total[window]
            # the points this pass answers for: most of their dose comes from its span
            span = dose.paced_between(self.pass_start[i], end, window)
            coming = dose.paced_between(q, end, window)
            answers = (span >= 0.5 * total) & (coming >= NEGLIGIBLE * total)
            window, coming = window[answers], coming[answers]
        if window.size:
            others = np.zeros(window.shape[0])
            for j in np.flatnonzero(self.plan_scale > 0):
                if j != i:
                    others += self.plan_scale[j] * dose.paced_between(
                        self.plan_from[j], self.plan_to[j], window
                    )
            ratio = (need[window] - others) / coming
            usable = ratio <= SCALE_CAP  # the others are left for a later pass
            if np.any(usable):
                scale = max(float(np.max(ratio[usable])), 0.0)
        speed = self.speed if scale <= 0 else min(self.speed, pace / scale)
        self.scale[i] = pace / speed
        return speed

    def _keep_apart(self, positions, command):
        """Step 5: clip the commands (see front_geometry.keep_apart); a vehicle held back to a
        tenth of its command by a neighbour ends its leg."""
        command, self.blocked = keep_apart(
            positions, command, self.active, self.config.min_separation, self.config.time_step
        )
        return command

    def stop(self) -> None:
        """e = 0: every vehicle still active stops."""
        self.modes[self.active] = Mode.STOPPED
