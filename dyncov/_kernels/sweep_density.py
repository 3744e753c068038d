"""A lone sweep of the coverage-front speed law over the whole line, simulated on the pass-dose
grid (dyncov.laws.front_plan has the equations). The recurrence runs from one grid position to the
next (each position's speed depends on the dose the positions before it gave), so the loop
over positions is serial; it is O(J M) per direction, about 6 ms for J = M = 2001."""

from numba import njit

from dyncov._kernels._jit import JIT_OPTIONS


@njit(**JIT_OPTIONS)
def sweep_density(
    paced_ahead,
    paced_total,
    pace_speed,
    window_first,
    window_last,
    is_open,
    need,
    direction,
    max_speed,
    negligible,
    scale_cap,
    out_density,
):
    """Write the sweep's time density (s per m) at every grid position into ``out_density``.

    paced_ahead (J, M): dose a pass at the pace gives point k from position j to the line's
    end; paced_total (M,): the whole pass; pace_speed (J,): v_p, m/s; window_first /
    window_last (J,): the points position j's speed answers for (main lobe and lead, inclusive
    index bounds); is_open (M,) bool; need (M,): the dose each point still needs; direction
    +1 or -1; max_speed m/s; negligible, scale_cap: see dyncov.laws.front."""
    n_positions, n_points = paced_ahead.shape
    remaining = need.copy()
    previous = -1
    previous_answered = False  # whether the previous position had points to answer
    for step in range(n_positions):
        j = step if direction > 0 else n_positions - 1 - step
        scale = 0.0
        for k in range(window_first[j], window_last[j] + 1):
            if not is_open[k]:
                continue
            if direction > 0:
                coming = paced_ahead[j, k]
            else:
                coming = paced_total[k] - paced_ahead[j, k]
            if coming < negligible * paced_total[k]:
                continue
            ratio = remaining[k] / coming
            if ratio <= scale_cap and ratio > scale:
                scale = ratio
        answered = scale > 0.0
        if step == n_positions - 1 and previous_answered:
            # the pass ends here, nothing more is to come: it goes on at the last scale
            scale = out_density[previous] * pace_speed[previous]
        if scale <= 0.0:
            speed = max_speed
        else:
            speed = min(max_speed, pace_speed[j] / scale)
        out_density[j] = 1.0 / speed
        if previous >= 0:
            low = previous if direction > 0 else j
            high = j if direction > 0 else previous
            alpha = 0.5 * (
                out_density[previous] * pace_speed[previous] + out_density[j] * pace_speed[j]
            )
            for k in range(n_points):
                remaining[k] -= alpha * (paced_ahead[low, k] - paced_ahead[high, k])
        previous = j
        previous_answered = answered
