"""Beam pattern of a uniform line array (paper eq. 3) and the coverage rate it gives a fleet.

With psi = omega d (sin beta - sin theta) / (2 c), the unnormalised pattern is
BP = sin(Ns psi) / sin(psi). At psi = k pi the ratio is 0/0; within |psi - k pi| < SERIES_BAND
it is evaluated from its Taylor series, sign * Ns * (1 + c2 y^2 + c4 y^4), y = psi - k pi,
c2 = (1 - Ns^2)/6, c4 = (3 Ns^4 - 10 Ns^2 + 7)/360, whose truncation error there is below 1e-11
relative for Ns <= 100.
"""

import math

from numba import njit, prange

from sonarsim._kernels._jit import JIT_OPTIONS

SERIES_BAND = 1e-4


@njit(**JIT_OPTIONS)
def array_factor(psi, n_elements):
    """Return (sin(n psi)/sin(psi), its derivative with respect to psi)."""
    k = math.floor(psi / math.pi + 0.5)
    y = psi - k * math.pi
    if abs(y) < SERIES_BAND:
        return axis_series(y, k, n_elements)
    c = math.cos(psi)
    s = math.sin(psi)
    cn, sn = _rotate_power(c, s, n_elements)
    return sn / s, (n_elements * cn * s - sn * c) / (s * s)


@njit(inline="always", **JIT_OPTIONS)
def axis_series(y, k, n_elements):
    """(sin(n psi)/sin(psi), its derivative) near its 0/0 point psi = k pi from the series of
    the module docstring, y = psi - k pi (branch-free: also the vectorised kernels' series)."""
    half_turns = k * (n_elements - 1.0)
    sign = 1.0 - 2.0 * (half_turns - 2.0 * math.floor(0.5 * half_turns))  # (-1)^(k (n - 1))
    n2 = float(n_elements) * float(n_elements)
    c2 = (1.0 - n2) / 6.0
    c4 = (3.0 * n2 * n2 - 10.0 * n2 + 7.0) / 360.0
    y2 = y * y
    value = sign * n_elements * (1.0 + y2 * (c2 + c4 * y2))
    derivative = sign * n_elements * y * (2.0 * c2 + 4.0 * c4 * y2)
    return value, derivative


@njit(**JIT_OPTIONS)
def _rotate_power(c, s, n):
    """(cos n psi, sin n psi) from (cos psi, sin psi) by complex squaring: about log2(n)
    complex products instead of two more transcendental calls; rounding grows like n eps."""
    result_c, result_s = 1.0, 0.0
    base_c, base_s = c, s
    while n > 0:
        if n & 1:
            result_c, result_s = (
                result_c * base_c - result_s * base_s,
                result_c * base_s + result_s * base_c,
            )
        base_c, base_s = base_c * base_c - base_s * base_s, 2.0 * base_c * base_s
        n >>= 1
    return result_c, result_s


@njit(parallel=True, **JIT_OPTIONS)
def beam_pattern(beta, sin_theta, half_phase, n_elements, out_value, out_derivative):
    """BP(beta) and dBP/dbeta for every arrival angle beta (rad); half_phase = omega d / (2 c)."""
    for j in prange(beta.shape[0]):
        psi = half_phase * (math.sin(beta[j]) - sin_theta)
        value, dvalue_dpsi = array_factor(psi, n_elements)
        out_value[j] = value
        out_derivative[j] = dvalue_dpsi * half_phase * math.cos(beta[j])


@njit(parallel=True, **JIT_OPTIONS)
def beam_coverage_rate(
    vehicle_x,
    vehicle_z,
    point_x,
    point_z,
    sin_theta,
    half_phase,
    n_elements,
    out_rate,
    out_rate_gradient,
):
    """Coverage rate BP^2 of vehicle i at point j and its derivative with respect to x_i.

    beta_ij = arctan((x_j - x_i) / (z_i - z_j)) from the downward vertical, so
    sin beta = dx / r, cos beta = dz / r and d beta / d x_i = -dz / r^2.
    """
    n_vehicles = vehicle_x.shape[0]
    n_points = point_x.shape[0]
    for ij in prange(n_vehicles * n_points):
        i = ij // n_points
        j = ij - i * n_points
        out_rate[i, j], out_rate_gradient[i, j] = _rate_and_gradient(
            point_x[j] - vehicle_x[i], vehicle_z[i] - point_z[j], sin_theta, half_phase, n_elements
        )


@njit(parallel=True, **JIT_OPTIONS)
def least_beam_coverage_rate(
    vehicle_x,
    vehicle_z,
    point_x,
    deeper_z,
    shallower_z,
    sin_theta,
    half_phase,
    n_elements,
    out_rate,
    out_rate_gradient,
):
    """beam_coverage_rate on the seabed deeper_z and on shallower_z, keeping at each (i, j) the
    lesser rate and its gradient (the rate of a conservatively credited estimate)."""
    n_vehicles = vehicle_x.shape[0]
    n_points = point_x.shape[0]
    for ij in prange(n_vehicles * n_points):
        i = ij // n_points
        j = ij - i * n_points
        dx = point_x[j] - vehicle_x[i]
        args = (sin_theta, half_phase, n_elements)
        rate, gradient = _rate_and_gradient(dx, vehicle_z[i] - deeper_z[j], *args)
        other, other_gradient = _rate_and_gradient(dx, vehicle_z[i] - shallower_z[j], *args)
        if other < rate:
            rate, gradient = other, other_gradient
        out_rate[i, j] = rate
        out_rate_gradient[i, j] = gradient


@njit(**JIT_OPTIONS)
def _rate_and_gradient(dx, dz, sin_theta, half_phase, n_elements):
    """BP^2 at horizontal offset dx = x_j - x_i and depth below the array dz (m), and its
    derivative with respect to the vehicle's x_i."""
    r2 = dx * dx + dz * dz
    r = math.sqrt(r2)
    psi = half_phase * (dx / r - sin_theta)
    value, dvalue_dpsi = array_factor(psi, n_elements)
    dpsi_dx = -half_phase * (dz / r) * dz / r2
    return value * value, 2.0 * value * dvalue_dpsi * dpsi_dx


@njit(parallel=True, **JIT_OPTIONS)
def least_coverage_rate_table(
    vehicle_x, vehicle_z, point_x, deeper_z, shallower_z, sin_theta, half_phase, n_elements, out
):
    """out[i, j] = the lesser BP^2 of vehicle position i (at height vehicle_z) at point j on the
    seabed deeper_z[j] and on shallower_z[j] (the same array twice for a single depth): the
    rate table of a conservatively credited estimate, without gradients, in one pass."""
    n_points = point_x.shape[0]
    two_depths = deeper_z is not shallower_z
    for i in prange(vehicle_x.shape[0]):
        for j in range(n_points):
            dx = point_x[j] - vehicle_x[i]
            args = (sin_theta, half_phase, n_elements)
            least, _ = _rate_and_gradient(dx, vehicle_z - deeper_z[j], *args)
            if two_depths:
                other, _ = _rate_and_gradient(dx, vehicle_z - shallower_z[j], *args)
                least = min(least, other)
            out[i, j] = least
