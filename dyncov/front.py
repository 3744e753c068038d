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
TURN_HYSTERESIS = 1.0
"""m: a vehicle on its way to the nearer end of its open ground turns round only when the other
end is nearer by this much (the sectors move a little at every re-partition)."""
TRAIL_FLOOR = 0.7
"""A point behind the beam's axis limits the speed only while finishing it allows at least this
fraction of the one-pass pace; a point that would hold the vehicle slower (one it passed
without sweeping it, such as those behind its starting position) is left as a gap for a later
pass instead of being finished by crawling."""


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
            self._pace = one_pass_speed(self.domain, model, self.config, dose=self._dose)
            self._version = version
        return self._dose

    def fail(self, vehicle):
        """Vehicle ``vehicle`` has stopped for good: the others take over its sector."""
        self.active[vehicle] = False
        self.modes[vehicle] = Mode.FAILED
        self._steps_to_partition = 0

    def command(self, positions, integrals, coverage):
        config = self.config
        dose = self._pass_dose()
        x = self.domain.x
        need = config.c_star * (1.0 + config.coverage_margin) - coverage
        is_open = (coverage < config.c_star) & self.needed
        if self._steps_to_partition <= 0:
            total = np.maximum(dose.total, 1e-300)
            density = np.where(
                is_open, np.maximum(need / total, 1.0 / self.speed), 1.0 / self.speed
            )
            alive = np.flatnonzero(self.active)
            order, ends, _ = partition(positions[alive], x, density, is_open, self.speed)
            starts = np.concatenate(([0], ends[:-1] + 1))
            for k, vehicle in enumerate(alive[order]):
                self.sector[vehicle] = (starts[k], ends[k])
            self._steps_to_partition = max(
                1, int(round(config.partition_interval / config.time_step))
            )
        self._steps_to_partition -= 1
        command = np.zeros(positions.shape[0])
        for i in np.flatnonzero(self.active):
            command[i] = self._vehicle_command(i, positions[i], dose, need, is_open)
        return self._keep_apart(positions, command)

    def _vehicle_command(self, i, q, dose, need, is_open):
        x = self.domain.x
        first, last = self.sector[i]
        mine = np.zeros_like(is_open)
        if last >= first:
            mine[first : last + 1] = is_open[first : last + 1]
        open_index = np.flatnonzero(mine)
        if open_index.size == 0:
            self.modes[i] = Mode.STOPPED
            self.direction[i] = 0
            self.transit[i] = False
            return 0.0
        lobe_first, axis, lobe_last = main_lobe(dose.rate_at(q))
        lo, hi = open_index[0], open_index[-1]
        in_lobe = (open_index >= lobe_first) & (open_index <= lobe_last)
        s = self.direction[i]
        sweeping = s != 0 and not self.transit[i]
        ahead = (s > 0 and hi > lobe_last) or (s < 0 and lo < lobe_first)
        pushing_end = (s > 0 and q >= self.config.line_end - 1e-9) or (
            s < 0 and q <= self.config.line_start + 1e-9
        )  # a sweep that has reached the line's end dwells no longer: plan the next leg
        if not (sweeping and not pushing_end and (ahead or np.any(in_lobe))):
            # plan a leg: from outside the open ground, sweep into it; from inside, first go
            # to the nearer end (until the whole beam is past it, or the line ends) at full
            # speed, then sweep the open ground once from there
            at_line_end = q <= self.config.line_start + 1e-9 or q >= self.config.line_end - 1e-9
            if lobe_last <= lo or (at_line_end and q < x[hi] and lobe_first <= lo):
                s, transit = 1, False
            elif lobe_first >= hi or (at_line_end and q > x[lo] and lobe_last >= hi):
                s, transit = -1, False
            else:
                to_lo, to_hi = q - x[lo], x[hi] - q
                if not (self.transit[i] and s != 0 and abs(to_lo - to_hi) < TURN_HYSTERESIS):
                    s = -1 if to_lo < to_hi else 1
                transit = True
            self.transit[i] = transit
        self.direction[i] = s
        if self.transit[i]:
            self.modes[i] = Mode.TRANSIT
            return s * self.speed
        self.modes[i] = Mode.SWEEP
        return s * self._front_speed(q, s, dose, need, mine, lobe_first, axis, lobe_last)

    def _front_speed(self, q, s, dose, need, mine, lobe_first, axis, lobe_last):
        """Step 4 of the module docstring: the lead and trail limits of the front's speed."""
        x = self.domain.x
        speed = self.speed
        pace = float(np.interp(q, *self._pace))  # one whole pass at this pace gives C*
        edge = x[lobe_last] if s > 0 else x[lobe_first]
        beyond = s * (x - edge)
        lead = np.flatnonzero(mine & (beyond > 0) & (beyond <= LEAD_SPAN))
        if lead.size:  # the points about to enter: a pass at this speed gives them their need
            speed = min(speed, pace * self.config.c_star / float(np.max(need[lead])))
        index = np.arange(lobe_first, lobe_last + 1)
        trail = index[mine[lobe_first : lobe_last + 1] & (s * (index - axis) <= 0)]
        if trail.size:  # the points leaving: what is still to come must cover their need
            limits = dose.remaining(q, s, trail) / need[trail]
            keep = limits >= TRAIL_FLOOR * pace
            if np.any(keep):
                speed = min(speed, float(np.min(limits[keep])))
        return max(speed, 0.0)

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
        command[order] = np.minimum(np.maximum(u, lower), upper)
        return command

    def stop(self):
        self.modes[self.active] = Mode.STOPPED
