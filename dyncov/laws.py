"""The control laws of paper §4: nominal (7), perturbation (8), and speed saturation."""

import numpy as np


def nominal_control(gradient, gain):
    """Nominal law (7): u_i = k_i * integral of h'(C* - P) BP_i dBP_i/dbeta dbeta/dq_i phi dq.

    Parameters
    ----------
    gradient : ndarray, shape (n_vehicles,) on a line, (n_vehicles, 2) on the plane
        Integral of h'(C* - P) dS_i/dq_i phi over D with S_i = BP_i^2; since
        dS_i/dq_i = 2 BP_i dBP_i/dq_i, the integrand of (7) is half of it.
    gain : float or ndarray, k_i

    Returns
    -------
    ndarray, shaped as ``gradient``, m/s (before saturation)
    """
    return gain * 0.5 * np.asarray(gradient, dtype=np.float64)


def perturbation_control(positions, targets, gain):
    """Perturbation law (8): u_i = -k-bar_i (q_i - q*_i), m/s.

    Parameters
    ----------
    positions, targets : ndarray, shape (n_vehicles,) on a line or (n_vehicles, 2), m
    gain : float or ndarray, k-bar_i, 1/s
    """
    return -gain * (np.asarray(positions, dtype=np.float64) - np.asarray(targets, dtype=np.float64))


def saturate(control, max_speed):
    """Limit each command to |u_i| <= max_speed (m/s); None leaves it unsaturated.

    On a line (shape (n_vehicles,)) each command is clipped; on the plane (shape
    (n_vehicles, 2)) a command faster than max_speed is scaled down along its own direction.
    Either way u_i keeps its direction, so the descent argument of the nominal law holds
    (u_i . g_i keeps its sign).
    """
    control = np.asarray(control, dtype=np.float64)
    if max_speed is None:
        return control
    if control.ndim == 1:
        return np.clip(control, -max_speed, max_speed)
    speed = np.hypot(control[:, 0], control[:, 1])
    scale = np.where(speed > max_speed, max_speed / np.maximum(speed, 1e-300), 1.0)
    return control * scale[:, None]
