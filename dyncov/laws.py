"""The control laws of paper §4: nominal (7), perturbation (8), and speed saturation."""

import numpy as np


def nominal_control(gradient, gain):
    """Nominal law (7): u_i = k_i * integral of h'(C* - P) BP_i dBP_i/dbeta dbeta/dq_i phi dq.

    Parameters
    ----------
    gradient : ndarray, shape (n_vehicles,)
        Integral of h'(C* - P) dS_i/dq_i phi over D with S_i = BP_i^2; since
        dS_i/dq_i = 2 BP_i dBP_i/dq_i, the integrand of (7) is half of it.
    gain : float or ndarray, k_i

    Returns
    -------
    ndarray, shape (n_vehicles,), m/s (before saturation)
    """
    return gain * 0.5 * np.asarray(gradient, dtype=np.float64)


def perturbation_control(positions, targets, gain):
    """Perturbation law (8): u_i = -k-bar_i (q_i - q*_i), m/s.

    Parameters
    ----------
    positions, targets : ndarray, shape (n_vehicles,), m
    gain : float or ndarray, k-bar_i, 1/s
    """
    return -gain * (np.asarray(positions, dtype=np.float64) - np.asarray(targets, dtype=np.float64))


def saturate(control, max_speed):
    """Clip each command to |u_i| <= max_speed (m/s); None leaves it unsaturated.

    Clipping keeps every component's sign, so the descent argument of the nominal law holds.
    """
    if max_speed is None:
        return np.asarray(control, dtype=np.float64)
    return np.clip(control, -max_speed, max_speed)
