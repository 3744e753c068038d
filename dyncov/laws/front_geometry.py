"""What the coverage-front law (dyncov.laws.front) reads off the line: the main lobe of a rate
profile, a sector's open ground, and the clip that keeps neighbours apart."""

import numpy as np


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


def open_ground(is_open, sector):
    """Indices of the open points of ``sector`` = (first, last) (empty if it has none)."""
    first, last = sector
    if last < first:
        return np.empty(0, dtype=np.int64)
    return np.flatnonzero(is_open[first : last + 1]) + first


def keep_apart(positions, command, active, min_separation, dt):
    """(clipped commands, blocked): no active vehicle is commanded past the midpoint of its
    gap to a neighbour less min_separation / 2, so gaps never close below min_separation (m);
    ``blocked`` marks the vehicles held back to less than a tenth of their command."""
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
