"""The paper's controller (§4): the nominal law (7), the perturbation law (8), and the
switching controller that applies them under the supervisor (dyncov.laws.supervisor)."""

import numpy as np

from dyncov.laws.supervisor import Supervisor
from dyncov.modes import NO_TARGET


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


class SwitchingController:
    """The paper's controller: nominal law (7), perturbation law (8), switched by Supervisor.

    Parameters
    ----------
    n_vehicles : int
    config : ControllerConfig
    domain_x : ndarray, shape (n_points,) on a line, (n_points, 2) on the plane, m
    """

    def __init__(self, n_vehicles, config, domain_x):
        self.config = config
        self.domain_x = domain_x
        self.supervisor = Supervisor(n_vehicles, config)

    @property
    def modes(self):
        return self.supervisor.modes

    @property
    def targets(self):
        return self.supervisor.targets

    def command(self, positions, integrals, coverage):
        """Velocity commands (m/s, before saturation) from the step's integrals."""
        nominal = nominal_control(integrals.gradient, self.config.nominal_gain)
        targets = self.supervisor.update(
            positions, nominal, integrals.open_in_footprint, coverage, self.domain_x
        )
        has_target = targets != NO_TARGET
        command = nominal.copy()
        if np.any(has_target):
            command[has_target] = perturbation_control(
                positions[has_target],
                self.domain_x[targets[has_target]],
                self.config.perturbation_gain,
            )
        return command

    def stop(self):
        self.supervisor.stop()
