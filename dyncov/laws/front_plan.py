"""What a sweep of the coverage-front law (dyncov.laws.front) costs per metre of line: the time
density its cut of the sectors charges, from a lone sweep of the law's own speed rule
simulated over the whole line, once per direction.

On the pass-dose grid q_0 < ... < q_{J-1} (dyncov.dose.line.PassDose, with its pace v_p and paced
tables), a sweep in direction s starts at one end of the line with the dose every point still
needs, d_0(x) = need(x), and at each grid position q_j in turn takes

    alpha_j = max(0, max over x in W_j of d_j(x) / B_s(q_j; x)),  only ratios <= scale_cap,
    v_j = min(max_speed, v_p(q_j) / alpha_j)          (max_speed where alpha_j = 0),
    d_{j+s}(x) = d_j(x) - (alpha_j + alpha_{j+s}) / 2 * B(q_j..q_{j+s}; x),

the speed rule of the law's step 4 with no partners: W_j is the open points of q_j's main lobe
and of ``lead_span`` beyond its leading edge whose dose still to come in the pass,
B_+(q_j; x) = B(q_j..line_end; x) or B_-(q_j; x) = B(line_start..q_j; x), is at least
``negligible`` B_full(x). At the pass's last position nothing more is to come, and a sweep
that was answering points keeps its last alpha there (the pace's dwell is longest at the
line's ends). The density is
1 / v_j, s per m, at least 1 / max_speed.

Why simulate rather than charge each position the largest need-to-pass ratio in its lobe (the
cut before 2026-12-21): the law answers a point's need with the dose still to come from the
whole beam, sidelobes included, and a wide lobe over the deep apex does not set the speed by
its worst point; at the shallow ends the narrow lobe does. The lobe maximum over-charged the
deep sectors and under-charged the ends (vehicles finished 0.2-0.3 s early or late against a
14.5 s cut for N = 8); the two directions differ at the ends, where a sweep towards the end
meets the pace's longest dwell last.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from dyncov._kernels.sweep_density import sweep_density

if TYPE_CHECKING:
    from dyncov.dose.line import PassDose

DIRECTIONS = (1, -1)


def sweep_time_density(
    dose: PassDose,
    need: ArrayLike,
    is_open: ArrayLike,
    max_speed: float,
    *,
    lead_span: float,
    negligible: float,
    scale_cap: float,
) -> np.ndarray:
    """(2, J) s per m on ``dose.positions``: the module docstring's density for sweeps in
    direction +1 (row 0) and -1 (row 1).

    Parameters
    ----------
    dose : dyncov.dose.line.PassDose
        The pass-dose tables, with its pace adopted (PassDose.pace).
    need : array_like, shape (M,)
        The dose each domain point still needs, P.
    is_open : array_like of bool, shape (M,)
        The points that still need work.
    max_speed : float
        The speed limit, m/s.
    lead_span : float
        How far beyond the main lobe's leading edge the entering points count, m (see
        dyncov.laws.front).
    negligible : float
        Fraction of B_full below which a point's dose still to come does not set the speed
        (see dyncov.laws.front).
    scale_cap : float
        Largest dwell scale a point may ask for; beyond it the point is left for a later
        pass (see dyncov.laws.front).

    Returns
    -------
    ndarray, shape (2, J)
        The time density, s per m, at least 1 / max_speed: row 0 for sweeps in direction
        +1, row 1 for -1.
    """
    x = dose.point_x
    lobes = dose.main_lobes()
    first = lobes[:, 0]
    last = lobes[:, 1]
    lead_last = np.searchsorted(x, x[last] + lead_span, side="right") - 1
    lead_first = np.searchsorted(x, x[first] - lead_span, side="left")
    need = np.ascontiguousarray(need, dtype=np.float64)
    is_open = np.ascontiguousarray(is_open, dtype=np.bool_)
    density = np.empty((2, dose.positions.shape[0]))
    for row, direction in enumerate(DIRECTIONS):
        window_first = first if direction > 0 else lead_first
        window_last = lead_last if direction > 0 else last
        sweep_density(
            dose.paced_ahead,
            dose.paced_total,
            dose.pace_speed,
            np.ascontiguousarray(window_first, dtype=np.int64),
            np.ascontiguousarray(window_last, dtype=np.int64),
            is_open,
            need,
            direction,
            float(max_speed),
            float(negligible),
            float(scale_cap),
            density[row],
        )
    return density  # at least 1 / max_speed: the kernel's speeds are capped at max_speed
