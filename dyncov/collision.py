"""Collision avoidance on the plane: a safety filter on the commanded velocities.

docs/model.md §6 asks for ||q_i - q_j|| >= d_min at all times, never violated. The filter works on
one forward-Euler step (q' = q + dt u, inside the workspace's rectangle) in two stages:

1. **Barrier** (a discrete control-barrier condition, as in Hussein & Stipanovic's avoidance
   terms but on velocities): for every pair with gap g = ||q_i - q_j|| - d_min and unit
   direction n from j to i, the closing speed s = -(u_i - u_j) . n may be at most
   ``BARRIER_RATE`` * g / dt; an excess is taken off both commands equally along n
   (u_i += excess/2 n, u_j -= excess/2 n). Sweeping the pairs a few times (Gauss-Seidel) lets
   vehicles slide past one another instead of stopping.
2. **Guarantee**: the stepped positions are checked; a vehicle in any pair closer than d_min
   is held where it is (u = 0) for this step, and the check repeats. Held vehicles keep their
   pairwise distances from the last step, which were >= d_min, so the loop ends (at the
   latest with every vehicle held) and no step ever ends below d_min.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

BARRIER_RATE = 0.5
"""Fraction of the gap above d_min a pair may close in one step."""

BARRIER_SWEEPS = 4
"""Gauss-Seidel sweeps over the close pairs in stage 1."""


def pairwise_distances(positions: np.ndarray) -> np.ndarray:
    """(N, N) m: ||q_i - q_j|| (inf on the diagonal).

    Parameters
    ----------
    positions : ndarray, shape (N, 2)
        The vehicles' positions q_i, m.

    Returns
    -------
    ndarray, shape (N, N)
        ||q_i - q_j||, m, inf on the diagonal.
    """
    offset = positions[:, None, :] - positions[None, :, :]
    distance = np.hypot(offset[..., 0], offset[..., 1])
    np.fill_diagonal(distance, np.inf)
    return distance


def min_separation(positions: np.ndarray) -> float:
    """Least pairwise distance of a (N, 2) fleet, m (inf for one vehicle).

    Parameters
    ----------
    positions : ndarray, shape (N, 2)
        The vehicles' positions q_i, m.

    Returns
    -------
    float
        min over i != j of ||q_i - q_j||, m; inf for one vehicle.
    """
    return float(pairwise_distances(positions).min()) if positions.shape[0] > 1 else np.inf


def safe_step(
    positions: np.ndarray,
    velocity: ArrayLike,
    dt: float,
    min_distance: float,
    bounds: Sequence[float],
    max_speed: float | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """The step the fleet takes: (new positions, applied velocities), both (N, 2).

    The applied velocity is (q' - q) / dt: the command after the barrier, the rectangle and
    any hold.

    Parameters
    ----------
    positions : ndarray, shape (N, 2)
        The vehicles' positions q, m, pairwise at least ``min_distance`` apart.
    velocity : array_like, shape (N, 2)
        The saturated commands u, m/s.
    dt : float
        The forward-Euler step, s.
    min_distance : float
        d_min, m (0 turns the filter off).
    bounds : sequence of 4 float
        (x_min, x_max, y_min, y_max), m: the rectangle positions are kept in.
    max_speed : float or None
        Speed limit, m/s: the barrier's corrections are saturated to it again (None: not).

    Returns
    -------
    stepped : ndarray, shape (N, 2)
        The new positions q', m.
    applied : ndarray, shape (N, 2)
        The applied velocities (q' - q) / dt, m/s.
    """
    x_min, x_max, y_min, y_max = bounds
    velocity = np.array(velocity, dtype=np.float64)
    n = positions.shape[0]
    if min_distance > 0 and n > 1:
        reach = min_distance + 2.0 * dt * np.hypot(velocity[:, 0], velocity[:, 1]).max()
        close_i, close_j = np.nonzero(np.triu(pairwise_distances(positions) < reach, 1))
        for _ in range(BARRIER_SWEEPS if close_i.size else 0):
            for i, j in zip(close_i, close_j, strict=True):
                offset = positions[i] - positions[j]
                gap = np.hypot(offset[0], offset[1])
                direction = offset / gap
                closing = -(velocity[i] - velocity[j]) @ direction
                excess = closing - BARRIER_RATE * (gap - min_distance) / dt
                if excess > 0:
                    velocity[i] += 0.5 * excess * direction
                    velocity[j] -= 0.5 * excess * direction
        if max_speed is not None:
            speed = np.hypot(velocity[:, 0], velocity[:, 1])
            fast = speed > max_speed
            velocity[fast] *= (max_speed / speed[fast])[:, None]
    stepped = positions + dt * velocity
    stepped[:, 0] = np.clip(stepped[:, 0], x_min, x_max)
    stepped[:, 1] = np.clip(stepped[:, 1], y_min, y_max)
    if min_distance > 0 and n > 1:
        held = np.zeros(n, dtype=bool)
        while True:
            too_close = np.any(pairwise_distances(stepped) < min_distance, axis=1) & ~held
            if not np.any(too_close):
                break
            held |= too_close
            stepped[held] = positions[held]
    applied = (stepped - positions) / dt
    return stepped, applied
