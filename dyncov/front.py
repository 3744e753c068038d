"""The coverage-front law: an efficient feedback controller (this project's, not the paper's).

Every step it reads only the coverage P and the positions q_i (no precomputed plan):

1. Work. Point x still needs d(x) = C*(1 + margin) - P(x) while it is open (P < C*). A pass at
   speed v gives it D(x) / v (dyncov.dose), so sweeping over it costs tau(x) =
   max(d / D, 1 / u_max) seconds per metre; ground that is done costs 1 / u_max (transit).
2. Sectors. The line is cut into contiguous sectors, one per vehicle in the order of their
   positions, so that the latest finishing time max_i [t_i] is least, with
   t_i = (distance from q_i to the nearer end of the open points of its sector) / u_max
   + integral of tau over them (greedy cut for a trial time, bisection on it; recomputed
   every ``partition_interval``).
3. Legs. A vehicle that is sweeping keeps its direction while open ground of its sector lies
   beyond its main lobe ahead, or its main lobe still holds open points. Otherwise it plans a
   leg: from outside its open ground it sweeps into it; from inside, it first moves at u_max to
   the nearer end (until its whole main lobe is past that end, or the line ends there), then
   sweeps the open ground once from there (transit first: sweeping out and coming back would
   pass the main lobe twice over the ground round the starting point).
4. Speed: the front. With s_i the direction, v_1(q) the one-pass pace (dyncov.dose: a whole
   pass at v_1 gives every point C*) and R_s the dose still to come in this pass,

       v_i = min(u_max,  v_1(q_i) C* / max d(lead points),
                 min over trailing points x of R_s(q_i, x) / d(x)),

   lead points: the open points of its sector within LEAD_SPAN beyond the leading edge of its
   main lobe (the main lobe is the contiguous run of falling rate around the rate's maximum:
   sensor-agnostic); trailing points: the open points of its sector in the main lobe behind the
   beam's axis, except those whose limit is below TRAIL_FLOOR v_1 (points it passed without
   sweeping, left as gaps for a later leg). Ground that is done is crossed at u_max.
5. Separation: no vehicle is commanded past the midpoint of its gap to a neighbour less half
   of ``min_separation``, so gaps never close below it.
"""

import numpy as np

from .dose import PassDose, one_pass_speed
from .supervisor import NO_TARGET, Mode

BISECTION_STEPS = 40
LEAD_SPAN = 0.05
"""m beyond the main lobe's leading edge where the entering points' need is read."""
REACHED = 1e-6
"""m: a leg has ended when its end is this close."""
SCALE_CAP = 1.5
"""A sweep is never slower than the pace / SCALE_CAP."""
NEGLIGIBLE = 0.02
VISITED = 0.5
PACE_ITERATIONS = 8


def main_lobe(rate):
    """(first, axis, last): axis = argmax(rate), the beam's axis on the domain, and the first
    and last index of the contiguous run around it where the rate falls away from the maximum
    on both sides (up to the first local minimum: the first nulls)."""
    peak = int(np.argmax(rate))
    left = np.flatnonzero(np.diff(rate[: peak + 1]) <= 0)
    first = int(left[-1]) + 1 if left.size else 0
    right = np.flatnonzero(np.diff(rate[peak:]) >= 0)
    last = peak + int(right[0]) if right.size else rate.shape[0] - 1
    return first, peak, last


def sector_costs(start, position, x, cum_time, next_open, prev_open, speed):
    """Finishing time of a vehicle at ``position`` for every sector [x[start], x[b]],
    b = start .. M-1 (non-decreasing in b), s."""
    b = np.arange(start, x.shape[0])
    lo = next_open[start]
    if lo < 0:
        return np.zeros(b.shape[0])
    hi = prev_open[b]
    has = hi >= lo
    x_lo, x_hi = x[lo], x[np.maximum(hi, lo)]
    transit = np.where(
        position <= x_lo,
        x_lo - position,
        np.where(position >= x_hi, position - x_hi, np.minimum(position - x_lo, x_hi - position)),
    )
    work = cum_time[np.maximum(hi, lo)] - cum_time[lo]
    return np.where(has, transit / speed + work, 0.0)


def partition(positions, x, time_density, is_open, speed):
    """Sector ends (index of each vehicle's last point, vehicles in the order of ``positions``
    sorted) minimising the latest finishing time; see the module docstring, step 2.

    Returns
    -------
    order : ndarray, shape (N,), vehicle indices from left to right
    ends : ndarray, shape (N,), int: sector k is points ends[k-1]+1 .. ends[k]
    makespan : float, s
    """
    order = np.argsort(positions, kind="stable")
    m = x.shape[0]
    gaps = np.diff(x)
    cum_time = np.concatenate(
        ([0.0], np.cumsum(0.5 * (time_density[:-1] + time_density[1:]) * gaps))
    )
    index = np.arange(m)
    prev_open = np.maximum.accumulate(np.where(is_open, index, -1))
    following = np.where(is_open, index, m)
    next_open = np.minimum.accumulate(following[::-1])[::-1]
    next_open = np.where(next_open == m, -1, next_open)

    def cut(limit):
        ends = np.empty(order.shape[0], dtype=np.int64)
        start = 0
        for k, vehicle in enumerate(order):
            if start >= m:  # the vehicles to the left hold every point
                ends[k:] = m - 1
                return ends, True
            cost = sector_costs(start, positions[vehicle], x, cum_time, next_open, prev_open, speed)
            if k == order.shape[0] - 1:
                ends[k] = m - 1
                return ends, cost[-1] <= limit
            # reach = start - 1: this vehicle takes no point
            ends[k] = start + int(np.searchsorted(cost, limit, side="right")) - 1
            start = ends[k] + 1
        return ends, True

    low, high = 0.0, 0.0
    for vehicle in order:  # one vehicle doing everything is always feasible
        high = max(
            high, sector_costs(0, positions[vehicle], x, cum_time, next_open, prev_open, speed)[-1]
        )
    high = high + 1e-9
    best, _ = cut(high)
    for _ in range(BISECTION_STEPS):
        mid = 0.5 * (low + high)
        ends, feasible = cut(mid)
        if feasible:
            high, best = mid, ends
        else:
            low = mid
        if high - low < 1e-3:
            break
    return order, best, high


class FrontController:
    """The coverage-front law of the module docstring.

    Parameters
    ----------
    n_vehicles : int
    config : ControllerConfig (c_star, max_speed, coverage_margin, min_separation,
        partition_interval, time_step, line_start, line_end)
    domain : dyncov.Domain
    sensor : dyncov.SensorModel. A sensor whose rates change as it learns the seabed may have
        ``estimate_version`` (the pass-dose table is rebuilt when it changes) and
        ``coverage_model()``, a side-effect-free model of its current rates that the table is
        built from (evaluate itself may ping)
    """

    def __init__(self, n_vehicles, config, domain, sensor):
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
        self.fresh = np.zeros(n_vehicles, dtype=bool)
        self.blocked = np.zeros(n_vehicles, dtype=bool)
        self.visited = None
        self.sector = np.zeros((n_vehicles, 2), dtype=np.int64)
        self._version = object()
        self._dose = None
        self._steps_to_partition = 0
        self.active = np.ones(n_vehicles, dtype=bool)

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

    def fail(self, vehicle):
        """Vehicle ``vehicle`` has stopped for good: the others take over its sector."""
        self.active[vehicle] = False
        self.modes[vehicle] = Mode.FAILED
        self.scale[vehicle] = self.plan_scale[vehicle] = 0.0
        self._steps_to_partition = 0

    def command(self, positions, integrals, coverage):
        config = self.config
        dose = self._pass_dose()
        x = self.domain.x
        need = config.c_star * (1.0 + config.coverage_margin) - coverage
        is_open = (coverage < config.c_star) & self.needed
        if self._steps_to_partition <= 0:
            self._partition(positions, dose, need, is_open)
            self._steps_to_partition = max(
                1, int(round(config.partition_interval / config.time_step))
            )
        self._steps_to_partition -= 1
        if self.visited is None or self.visited.shape != dose.positions.shape:
            self.visited = np.zeros(dose.positions.shape[0])
        # the fraction of a pass at the pace that each grid position has received
        bins = np.clip(
            np.rint((positions - dose.positions[0]) / dose.step).astype(np.int64),
            0,
            dose.positions.shape[0] - 1,
        )
        alive = np.flatnonzero(self.active)
        np.add.at(
            self.visited,
            bins[alive],
            config.time_step * np.interp(positions[alive], dose.positions, dose.pace_speed)
            / dose.step,
        )
        command = np.zeros(positions.shape[0])
        for i in np.flatnonzero(self.active):
            command[i] = self._vehicle_command(i, positions, dose, need, is_open)
        return self._keep_apart(positions, command)

    def _partition(self, positions, dose, need, is_open):
        """Step 2 of the module docstring, twice: the second time with the dose that the
        crossings of the first partition (each vehicle's way at full speed to where its sweep
        starts) will deliver on the way taken off the need."""
        x = self.domain.x
        alive = np.flatnonzero(self.active)
        expected = need
        for _ in range(2):
            density = np.where(
                is_open,
                np.maximum(expected / self.config.c_star * dose.paced_density(x), 1.0 / self.speed),
                1.0 / self.speed,
            )
            order, ends, self.makespan = partition(
                positions[alive], x, density, is_open, self.speed
            )
            starts = np.concatenate(([0], ends[:-1] + 1))
            crossing = np.zeros(x.shape[0])
            for k, vehicle in enumerate(alive[order]):
                self.sector[vehicle] = (starts[k], ends[k])
                own = np.flatnonzero(is_open[starts[k] : ends[k] + 1]) + starts[k]
                if own.size:
                    q, lo, hi = positions[vehicle], x[own[0]], x[own[-1]]
                    goal = lo if q < lo else hi if q > hi else (lo if q - lo < hi - q else hi)
                    crossing += dose.between(q, goal) / self.speed
            expected = need - crossing

    def _vehicle_command(self, i, positions, dose, need, is_open):
        x = self.domain.x
        q = positions[i]
        first, last = self.sector[i]
        mine = np.zeros_like(is_open)
        if last >= first:
            mine[first : last + 1] = is_open[first : last + 1]
        open_index = np.flatnonzero(mine)
        if open_index.size == 0:
            self.modes[i] = Mode.STOPPED
            self.direction[i] = 0
            self.transit[i] = False
            self.scale[i] = self.plan_scale[i] = 0.0
            return 0.0
        lo, hi = x[open_index[0]], x[open_index[-1]]
        s = self.direction[i]
        if s != 0 and not self.transit[i]:
            self.leg_end[i] = self._sweep_end(i, q, s, lo, hi, dose)
        if s == 0 or self.blocked[i] or s * (self.leg_end[i] - q) <= REACHED:
            self._plan_leg(i, positions, lo, hi, dose, is_open)
            s = self.direction[i]
        end = self.leg_end[i]
        distance = s * (end - q)
        if self.transit[i]:
            self.modes[i] = Mode.TRANSIT
            self.scale[i] = 0.0
            # what it will give on the sweep back across its open ground
            self.plan_from[i], self.plan_to[i], self.plan_scale[i] = lo, hi, 1.0
            return s * min(self.speed, distance / self.config.time_step)
        self.modes[i] = Mode.SWEEP
        speed = self._front_speed(i, positions, s, end, dose, need, mine)
        self.plan_from[i], self.plan_to[i], self.plan_scale[i] = q, end, self.scale[i]
        return s * min(speed, distance / self.config.time_step)

    def _plan_leg(self, i, positions, lo, hi, dose, is_open):
        """Step 3 of the module docstring: the next leg of vehicle i, open ground [lo, hi]."""
        q = positions[i]
        s = self.direction[i]
        outside = False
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
        self.direction[i], self.transit[i], self.blocked[i] = s, transit, False
        if transit:  # outside: to the near end; inside: to the end ahead, then sweep back
            self.leg_end[i] = (lo if s > 0 else hi) if outside else (lo if s < 0 else hi)
        else:
            self.pass_start[i] = q
            ahead = self._visited_ahead(q, s, dose)
            self.fresh[i] = ahead.size > 0 and ahead[0] < VISITED
            self.leg_end[i] = self._sweep_end(i, q, s, lo, hi, dose)

    def _neighbour_heads_for(self, i, s, end, positions, is_open):
        """Whether the next vehicle beyond ``end`` (direction s) is inside its own open ground,
        nearer to ``end`` than vehicle i and has ``end``'s side as its nearer end: it will start
        its sweep there, and two sweeps starting back to back leave the ground between them
        short."""
        x = self.domain.x
        q = positions[i]
        beyond = np.flatnonzero(self.active & (s * (positions - end) > 0))
        if beyond.size == 0:
            return False
        j = beyond[np.argmin(np.abs(positions[beyond] - end))]
        first, last = self.sector[j]
        own = np.flatnonzero(is_open[first : last + 1]) + first if last >= first else []
        if len(own) == 0:
            return False
        lo_j, hi_j, q_j = x[own[0]], x[own[-1]], positions[j]
        if not (lo_j < q_j < hi_j):
            return False
        near_side = q_j - lo_j if s > 0 else hi_j - q_j
        far_side = hi_j - q_j if s > 0 else q_j - lo_j
        return near_side < far_side and abs(q_j - end) < abs(q - end)

    def _visited_ahead(self, q, s, dose):
        """The visited fractions of the grid positions strictly ahead of q in direction s."""
        j = int(round((q - dose.positions[0]) / dose.step))
        return self.visited[j + 1 :] if s > 0 else self.visited[:j][::-1]

    def _sweep_end(self, i, q, s, lo, hi, dose):
        """Where the sweep ends: the end of the open ground ahead, or, for a pass over fresh
        ground, the first position ahead that another pass has already visited."""
        end = hi if s > 0 else lo
        if self.fresh[i]:
            ahead = self._visited_ahead(q, s, dose)
            hit = np.flatnonzero(ahead >= VISITED)
            if hit.size:
                visited_at = q + s * (hit[0] + 1) * dose.step
                end = min(end, visited_at) if s > 0 else max(end, visited_at)
        return end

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
        """Clip commands so that no gap between neighbours closes below min_separation."""
        alive = np.flatnonzero(self.active)
        if alive.size < 2:
            return command
        dt = self.config.time_step
        half = 0.5 * self.config.min_separation
        order = alive[np.argsort(positions[alive], kind="stable")]
        q = positions[order]
        u = command[order]
        middle = 0.5 * (q[:-1] + q[1:])
        upper = np.append((middle - half - q[:-1]) / dt, np.inf)
        lower = np.insert((middle + half - q[1:]) / dt, 0, -np.inf)
        clipped = np.minimum(np.maximum(u, lower), upper)
        # a vehicle held back to a tenth of its command by a neighbour ends its leg
        self.blocked[order] = np.abs(clipped) < 0.1 * np.abs(u)
        command[order] = clipped
        return command

    def stop(self):
        self.modes[self.active] = Mode.STOPPED
