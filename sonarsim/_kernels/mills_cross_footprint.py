"""The windowed Mills cross's rate on a grid, point by point only where it can be non-zero.

A windowed sensor (mills_cross.in_window) gives R > 0 only in the cross of two bands through
the vehicle: the transmit band |sin alpha| <= w_t (across track, to the swath's edge) and the
receive band |sin beta - sin theta| <= w_r (along track, to |sin alpha| <= w_a). With
rho^2 = o^2 + a^2 + H^2 (o along track, a across, H the deepest point's depth), a point of a
band with |sin alpha| <= A and |sin beta| <= B has rho <= H / sqrt(1 - A^2 - B^2), so each
band lies in the rectangle |o| <= A rho_max, |a| <= B rho_max of the vehicle's frame. Every
grid row meets each rectangle in one interval of x; the cells of those (at most two) intervals
are tested and the ones inside the window stored in compressed rows, vehicle after vehicle:

    offsets (N + 1,), index (nnz,) of the grid point (row-major, y then x),
    rate (nnz,), gradient (2, nnz): dR/dq_x, dR/dq_y.

A first pass counts each vehicle's cells, a second writes them (both parallel over vehicles).
"""

import math

import numpy as np
from numba import njit, prange

from sonarsim._kernels._jit import JIT_OPTIONS
from sonarsim._kernels.mills_cross import in_window, pair_rate

FAR = 1e30
"""Half size of a band whose directions reach the horizon (no finite rectangle holds it)."""


@njit(**JIT_OPTIONS)
def band_rectangles(arrays, deepest):
    """(2, 2) half sizes (along, across) of the two bands' rectangles, m (FAR: unbounded)."""
    out = np.empty((2, 2))
    sin_b = min(arrays.sin_swath, abs(arrays.sin_theta) + arrays.window_receive)
    bands = (
        (min(arrays.window_transmit, arrays.window_along), arrays.sin_swath),
        (min(arrays.window_along, 1.0), sin_b),
    )
    for k in range(2):
        along, across = bands[k]
        room = 1.0 - along * along - across * across
        rho_max = deepest / math.sqrt(room) if room > 1e-12 else FAR
        out[k, 0] = min(FAR, along * rho_max)
        out[k, 1] = min(FAR, across * rho_max)
    return out


@njit(inline="always", **JIT_OPTIONS)
def _row_interval(dy, c, s, half_along, half_across):
    """[lo, hi] of dx = x - q_x with |c dx + s dy| <= half_along and |-s dx + c dy| <=
    half_across on the row at dy = y - q_y (lo > hi: the row misses the rectangle)."""
    lo, hi = -np.inf, np.inf
    if abs(c) > 1e-12:
        a, b = (-half_along - s * dy) / c, (half_along - s * dy) / c
        lo, hi = max(lo, min(a, b)), min(hi, max(a, b))
    elif abs(s * dy) > half_along:
        return 1.0, -1.0
    if abs(s) > 1e-12:
        a, b = (c * dy - half_across) / s, (c * dy + half_across) / s
        lo, hi = max(lo, min(a, b)), min(hi, max(a, b))
    elif abs(c * dy) > half_across:
        return 1.0, -1.0
    return lo, hi


@njit(inline="always", **JIT_OPTIONS)
def _columns(grid_x, qx, lo, hi):
    """Column range [first, stop) of grid_x within [q_x + lo, q_x + hi]."""
    if lo > hi:
        return 0, 0
    first = np.searchsorted(grid_x, qx + lo)
    stop = np.searchsorted(grid_x, qx + hi, side="right")
    return first, stop


@njit(**JIT_OPTIONS)
def _walk(
    i, vehicle_xy, heading, line_height, grid_x, grid_y, grid_z, arrays, rectangles, offset,
    fill, out_index, out_rate, out_gradient,
):  # fmt: skip
    """Visit vehicle i's candidate cells; count those in the window, and if ``fill`` write
    them from ``offset`` on. Returns the count."""
    qx, qy = vehicle_xy[i, 0], vehicle_xy[i, 1]
    c, s = math.cos(heading[i]), math.sin(heading[i])
    reach_y = 0.0
    for k in range(2):
        reach_y = max(reach_y, rectangles[k, 0] * abs(s) + rectangles[k, 1] * abs(c))
    row_first = np.searchsorted(grid_y, qy - reach_y)
    row_stop = np.searchsorted(grid_y, qy + reach_y, side="right")
    nx = grid_x.shape[0]
    count = 0
    for row in range(row_first, row_stop):
        dy = grid_y[row] - qy
        lo0, hi0 = _row_interval(dy, c, s, rectangles[0, 0], rectangles[0, 1])
        lo1, hi1 = _row_interval(dy, c, s, rectangles[1, 0], rectangles[1, 1])
        a0, a1 = _columns(grid_x, qx, lo0, hi0)
        b0, b1 = _columns(grid_x, qx, lo1, hi1)
        if a0 >= a1:
            a0, a1 = b0, b1
            b0, b1 = 0, 0
        elif b0 < b1 and b0 <= a1 and a0 <= b1:  # overlapping: one range
            a0, a1 = min(a0, b0), max(a1, b1)
            b0, b1 = 0, 0
        for first, stop in ((a0, a1), (b0, b1)):
            for col in range(first, stop):
                rx = grid_x[col] - qx
                rz = grid_z[row, col] - line_height
                rho = math.sqrt(rx * rx + dy * dy + rz * rz)
                sin_beta = (-s * rx + c * dy) / rho
                sin_alpha = (c * rx + s * dy) / rho
                if abs(sin_beta) > arrays.sin_swath or not in_window(sin_alpha, sin_beta, arrays):
                    continue
                if fill:
                    k = offset + count
                    out_index[k] = row * nx + col
                    out_rate[k], out_gradient[0, k], out_gradient[1, k] = pair_rate(
                        rx, dy, rz, c, s, arrays
                    )
                count += 1
    return count


@njit(parallel=True, **JIT_OPTIONS)
def footprint_counts(
    vehicle_xy, heading, line_height, grid_x, grid_y, grid_z, arrays, rectangles, out_counts
):
    """out_counts[i] = number of grid points in vehicle i's window."""
    empty_index = np.empty(0, dtype=np.int64)
    empty_rate = np.empty(0)
    empty_gradient = np.empty((2, 0))
    for i in prange(vehicle_xy.shape[0]):
        out_counts[i] = _walk(
            i, vehicle_xy, heading, line_height, grid_x, grid_y, grid_z, arrays, rectangles, 0,
            False, empty_index, empty_rate, empty_gradient,
        )  # fmt: skip


@njit(parallel=True, **JIT_OPTIONS)
def footprint_fill(
    vehicle_xy, heading, line_height, grid_x, grid_y, grid_z, arrays, rectangles, offsets,
    out_index, out_rate, out_gradient,
):  # fmt: skip
    """Write every vehicle's window cells from offsets[i] on (offsets from footprint_counts)."""
    for i in prange(vehicle_xy.shape[0]):
        _walk(
            i, vehicle_xy, heading, line_height, grid_x, grid_y, grid_z, arrays, rectangles,
            offsets[i], True, out_index, out_rate, out_gradient,
        )  # fmt: skip
