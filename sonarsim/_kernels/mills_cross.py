"""Coverage rate of a Mills cross over a seabed surface (MODEL.md §6), and its gradient.

A vehicle at q = (q_x, q_y) on the plane z = z_line, heading psi: h = (cos psi, sin psi, 0)
along track, a = (-sin psi, cos psi, 0) across track. For a seabed point p, r = p - q (with
r_z = p_z - z_line < 0) and rho = |r|:

    sin beta  = (r . a) / rho   (arrival angle from the receive array's broadside plane)
    sin alpha = (r . h) / rho   (angle from the across-track vertical plane)
    R = BP_rx(beta)^2 * (BP_tx(alpha) / N_tx)^2   for |sin beta| <= sin beta_max, else 0,

BP by eq. 3 for each array (beam_pattern.array_factor), the receiver steered to theta. With psi
held, R depends on r only, so dR/dq = -dR/dr (horizontal components), with
d(sin beta)/dr = (a - sin beta r / rho) / rho and d(sin alpha)/dr = (h - sin alpha r / rho) / rho.
"""

import math

from numba import njit, prange

from ._jit import JIT_OPTIONS
from .beam_pattern import array_factor


@njit(parallel=True, **JIT_OPTIONS)
def mills_cross_rate(
    vehicle_xy,
    heading,
    line_height,
    point_xyz,
    sin_theta,
    receive_half_phase,
    receive_elements,
    transmit_half_phase,
    transmit_elements,
    sin_swath,
    out_rate,
    out_gradient,
):
    """out_rate[i, j] = R of vehicle i at point j; out_gradient[i, j] = (dR/dq_x, dR/dq_y)."""
    n_points = point_xyz.shape[0]
    for ij in prange(vehicle_xy.shape[0] * n_points):
        i = ij // n_points
        j = ij - i * n_points
        rx = point_xyz[j, 0] - vehicle_xy[i, 0]
        ry = point_xyz[j, 1] - vehicle_xy[i, 1]
        rz = point_xyz[j, 2] - line_height
        rho = math.sqrt(rx * rx + ry * ry + rz * rz)
        c = math.cos(heading[i])
        s = math.sin(heading[i])
        sin_beta = (-s * rx + c * ry) / rho
        if abs(sin_beta) > sin_swath:
            out_rate[i, j] = 0.0
            out_gradient[i, j, 0] = 0.0
            out_gradient[i, j, 1] = 0.0
            continue
        sin_alpha = (c * rx + s * ry) / rho
        receive, dreceive = array_factor(
            receive_half_phase * (sin_beta - sin_theta), receive_elements
        )
        transmit, dtransmit = array_factor(transmit_half_phase * sin_alpha, transmit_elements)
        transmit /= transmit_elements
        dtransmit /= transmit_elements
        out_rate[i, j] = receive * receive * transmit * transmit
        # dR/d(sin beta) and dR/d(sin alpha)
        by_beta = 2.0 * receive * dreceive * receive_half_phase * transmit * transmit
        by_alpha = 2.0 * receive * receive * transmit * dtransmit * transmit_half_phase
        # dR/dr_x, dR/dr_y through both direction cosines; dR/dq = -dR/dr
        dbeta_x = (-s - sin_beta * rx / rho) / rho
        dbeta_y = (c - sin_beta * ry / rho) / rho
        dalpha_x = (c - sin_alpha * rx / rho) / rho
        dalpha_y = (s - sin_alpha * ry / rho) / rho
        out_gradient[i, j, 0] = -(by_beta * dbeta_x + by_alpha * dalpha_x)
        out_gradient[i, j, 1] = -(by_beta * dbeta_y + by_alpha * dalpha_y)
