"""Coverage rate of a Mills cross over a seabed surface (docs/model.md §6), and its gradient.

A vehicle at q = (q_x, q_y) on the plane z = z_line, heading psi: h = (cos psi, sin psi, 0)
along track, a = (-sin psi, cos psi, 0) across track. For a seabed point p, r = p - q (with
r_z = p_z - z_line < 0) and rho = |r|:

    sin beta  = (r . a) / rho   (arrival angle from the receive array's broadside plane)
    sin alpha = (r . h) / rho   (angle from the across-track vertical plane)
    R = BP_rx(beta)^2 * (BP_tx(alpha) / N_tx)^2   for |sin beta| <= sin beta_max, else 0,

BP by eq. 3 for each array (beam_pattern.array_factor), the receiver steered to theta. A
windowed sensor keeps R only in the cross of the two main-lobe bands (Arrays: |sin alpha| <=
window_transmit or |sin beta - sin theta| <= window_receive, and |sin alpha| <= window_along);
with the windows at 2 (off) every point passes. With psi
held, R depends on r only, so dR/dq = -dR/dr (horizontal components), with
d(sin beta)/dr = (a - sin beta r / rho) / rho and d(sin alpha)/dr = (h - sin alpha r / rho) / rho.
"""

import math
from typing import NamedTuple

from numba import njit, prange

from sonarsim._kernels._jit import JIT_OPTIONS
from sonarsim._kernels.beam_pattern import array_factor


class Arrays(NamedTuple):
    """The two patterns' constants: the receiver's steering sin theta, half phases
    omega d / (2 c) and element counts, sin beta_max of the swath, and the window's half
    widths in sin alpha (transmit band), sin beta - sin theta (receive band) and its along-track
    limit in sin alpha (2.0: no window)."""

    sin_theta: float
    receive_half_phase: float
    receive_elements: int
    transmit_half_phase: float
    transmit_elements: int
    sin_swath: float
    window_transmit: float
    window_receive: float
    window_along: float


@njit(inline="always", **JIT_OPTIONS)
def in_window(sin_alpha, sin_beta, arrays):
    """Whether a direction lies in the sensor's window (always, for windows at 2)."""
    if abs(sin_alpha) > arrays.window_along:
        return False
    return (
        abs(sin_alpha) <= arrays.window_transmit
        or abs(sin_beta - arrays.sin_theta) <= arrays.window_receive
    )


@njit(inline="always", **JIT_OPTIONS)
def pair_rate(rx, ry, rz, c, s, arrays):
    """(R, dR/dq_x, dR/dq_y) for the offset r = p - q and heading (cos psi, sin psi) = (c, s)."""
    rho = math.sqrt(rx * rx + ry * ry + rz * rz)
    sin_beta = (-s * rx + c * ry) / rho
    if abs(sin_beta) > arrays.sin_swath:
        return 0.0, 0.0, 0.0
    sin_alpha = (c * rx + s * ry) / rho
    if not in_window(sin_alpha, sin_beta, arrays):
        return 0.0, 0.0, 0.0
    receive_phase = arrays.receive_half_phase
    transmit_phase = arrays.transmit_half_phase
    receive, dreceive = array_factor(
        receive_phase * (sin_beta - arrays.sin_theta), arrays.receive_elements
    )
    transmit, dtransmit = array_factor(transmit_phase * sin_alpha, arrays.transmit_elements)
    transmit /= arrays.transmit_elements
    dtransmit /= arrays.transmit_elements
    rate = receive * receive * transmit * transmit
    # dR/d(sin beta) and dR/d(sin alpha)
    by_beta = 2.0 * receive * dreceive * receive_phase * transmit * transmit
    by_alpha = 2.0 * receive * receive * transmit * dtransmit * transmit_phase
    # dR/dr through both direction cosines; dR/dq = -dR/dr
    dbeta_x = (-s - sin_beta * rx / rho) / rho
    dbeta_y = (c - sin_beta * ry / rho) / rho
    dalpha_x = (c - sin_alpha * rx / rho) / rho
    dalpha_y = (s - sin_alpha * ry / rho) / rho
    return (
        rate,
        -(by_beta * dbeta_x + by_alpha * dalpha_x),
        -(by_beta * dbeta_y + by_alpha * dalpha_y),
    )


@njit(parallel=True, **JIT_OPTIONS)
def mills_cross_rate(vehicle_xy, heading, line_height, point_xyz, arrays, out_rate, out_gradient):
    """out_rate[i, j] = R of vehicle i at point j; out_gradient[i, :, j] = (dR/dq_x, dR/dq_y)."""
    n_points = point_xyz.shape[0]
    for ij in prange(vehicle_xy.shape[0] * n_points):
        i = ij // n_points
        j = ij - i * n_points
        out_rate[i, j], out_gradient[i, 0, j], out_gradient[i, 1, j] = pair_rate(
            point_xyz[j, 0] - vehicle_xy[i, 0],
            point_xyz[j, 1] - vehicle_xy[i, 1],
            point_xyz[j, 2] - line_height,
            math.cos(heading[i]),
            math.sin(heading[i]),
            arrays,
        )


@njit(parallel=True, **JIT_OPTIONS)
def mills_cross_dose(track_xy, track_heading, dt, line_height, point_xyz, arrays, out_coverage):
    """out_coverage[j] += dt sum_k sum_i R(track_xy[k, i], track_heading[k, i]; point j): the
    forward-Euler coverage of recorded tracks, steps k in order for every point."""
    n_steps, n_vehicles = track_heading.shape
    for j in prange(point_xyz.shape[0]):
        total = 0.0
        for k in range(n_steps):
            step = 0.0
            for i in range(n_vehicles):
                rate, _, _ = pair_rate(
                    point_xyz[j, 0] - track_xy[k, i, 0],
                    point_xyz[j, 1] - track_xy[k, i, 1],
                    point_xyz[j, 2] - line_height,
                    math.cos(track_heading[k, i]),
                    math.sin(track_heading[k, i]),
                    arrays,
                )
                step += rate
            total += dt * step
        out_coverage[j] += total


@njit(parallel=True, **JIT_OPTIONS)
def mills_cross_load(vehicle_xy, headings, line_height, point_xyz, weight, arrays, out_load):
    """out_load[i, k] = sum_j weight[j] R(vehicle_xy[i], headings[k]; point j): a weighted
    point set's total rate under every position and heading (points of zero weight skipped;
    the dual load of dyncov.dose.plane), without storing R."""
    n_headings = headings.shape[0]
    for ik in prange(vehicle_xy.shape[0] * n_headings):
        i = ik // n_headings
        k = ik - i * n_headings
        c = math.cos(headings[k])
        s = math.sin(headings[k])
        total = 0.0
        for j in range(point_xyz.shape[0]):
            if weight[j] == 0.0:
                continue
            rate, _, _ = pair_rate(
                point_xyz[j, 0] - vehicle_xy[i, 0],
                point_xyz[j, 1] - vehicle_xy[i, 1],
                point_xyz[j, 2] - line_height,
                c,
                s,
                arrays,
            )
            total += weight[j] * rate
        out_load[i, k] = total
