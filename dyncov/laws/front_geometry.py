"""What the coverage-front law (dyncov.laws.front) reads off the line: a sector's open ground,
and the clip that keeps neighbours apart (the main lobe of a rate profile is
dyncov.dose.line.main_lobe)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike


def open_ground(is_open: np.ndarray, sector: ArrayLike) -> np.ndarray:
    """Indices of the open points of ``sector`` = (first, last) (empty if it has none).

    Parameters
    ----------
    is_open : ndarray of bool, shape (M,)
        The domain points that still need work.
    sector : array_like of int, shape (2,)
        (first, last): the sector's first and last domain index (last < first: empty).

    Returns
    -------
    ndarray, int64
        The indices, increasing, of the sector's open points.
    """
    first, last = sector
    if last < first:
        return np.empty(0, dtype=np.int64)
    return np.flatnonzero(is_open[first : last + 1]) + first


def keep_apart(
    positions: np.ndarray,
    command: ArrayLike,
    active: np.ndarray,
    min_separation: float,
    dt: float,
) -> tuple[np.ndarray, np.ndarray]:
    """(clipped commands, blocked): no active vehicle is commanded past the midpoint of its
    gap to a neighbour less min_separation / 2, so gaps never close below min_separation (m);
    ``blocked`` marks the vehicles held back to less than a tenth of their command.

    Parameters
    ----------
    positions : ndarray, shape (N,)
        The vehicles' positions on the line, m.
    command : array_like, shape (N,)
        Their commands, m/s.
    active : ndarray of bool, shape (N,)
        The vehicles still running (only they are kept apart).
    min_separation : float
        The least gap, m.
    dt : float
        The step the commands are held for, s.

    Returns
    -------
    command : ndarray, shape (N,)
        The clipped commands, float64, m/s.
    blocked : ndarray of bool, shape (N,)
        The vehicles held back to less than a tenth of their command.
    """
    command = np.array(command, dtype=np.float64)
    blocked = np.zeros(command.shape[0], dtype=bool)
    alive = np.flatnonzero(active)
    if alive.size < 2:
        return command, blocked
    half = 0.5 * min_separation
    order = alive[np.argsort(positions[alive], kind="stable")]
    q = positions[order]
    u = command[order]
    middle = 0.5 * (q[:-1] + q[1:])
    upper = np.append((middle - half - q[:-1]) / dt, np.inf)
    lower = np.insert((middle + half - q[1:]) / dt, 0, -np.inf)
    clipped = np.minimum(np.maximum(u, lower), upper)
    blocked[order] = np.abs(clipped) < 0.1 * np.abs(u)
    command[order] = clipped
    return command, blocked
