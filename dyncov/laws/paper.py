"""The paper's controller (§4): the nominal law (7), the perturbation law (8), and the
switching controller that applies them under the supervisor (dyncov.laws.supervisor)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from dyncov.laws.supervisor import Supervisor
from dyncov.modes import NO_TARGET

if TYPE_CHECKING:
    from dyncov.config import ControllerConfig
    from dyncov.coverage import StepIntegrals


def nominal_control(gradient: ArrayLike, gain: float | np.ndarray) -> np.ndarray:
    """Nominal law (7): u_i = k_i * integral of h'(C* - P) BP_i dBP_i/dbeta dbeta/dq_i phi dq.

    Parameters
    ----------
    gradient : array_like, shape (n_vehicles,) on a line, (n_vehicles, 2) on the plane
        Integral of h'(C* - P) dS_i/dq_i phi over D with S_i = BP_i^2; since
        dS_i/dq_i = 2 BP_i dBP_i/dq_i, the integrand of (7) is half of it.
    gain : float or ndarray, shape (n_vehicles,)
        k_i, m/s per unit of the integral (ControllerConfig.nominal_gain).

    Returns
    -------
    ndarray, shaped as ``gradient``
        The nominal commands u_i, m/s (before saturation).
    """
    return gain * 0.5 * np.asarray(gradient, dtype=np.float64)


def perturbation_control(
    positions: ArrayLike, targets: ArrayLike, gain: float | np.ndarray
) -> np.ndarray:
    """Perturbation law (8): u_i = -k-bar_i (q_i - q*_i), m/s.

    Parameters
    ----------
    positions : array_like, shape (n_vehicles,) on a line or (n_vehicles, 2)
        The vehicles' positions q_i, m.
    targets : array_like, shaped as positions
        Their targets q*_i, m.
    gain : float or ndarray, shape (n_vehicles,)
        k-bar_i, 1/s (ControllerConfig.perturbation_gain).

    Returns
    -------
    ndarray, shaped as ``positions``
        The perturbation commands u_i, m/s (before saturation).
    """
    return -gain * (np.asarray(positions, dtype=np.float64) - np.asarray(targets, dtype=np.float64))


class SwitchingController:
    """The paper's controller: nominal law (7), perturbation law (8), switched by Supervisor.

    Parameters
    ----------
    n_vehicles : int
        Number of vehicles N.
    config : ControllerConfig
        The controller settings (nominal_gain, perturbation_gain, and the supervisor's).
    domain_x : ndarray, shape (n_points,) on a line, (n_points, 2) on the plane
        The domain points' positions, m (the targets are among them).
    """

    def __init__(self, n_vehicles: int, config: ControllerConfig, domain_x: np.ndarray):
        self.config = config
        self.domain_x = domain_x
        self.supervisor = Supervisor(n_vehicles, config)

    @property
    def modes(self) -> np.ndarray:
        """The supervisor's dyncov.Mode of each vehicle, shape (n_vehicles,), int8."""
        return self.supervisor.modes

    @property
    def targets(self) -> np.ndarray:
        """The supervisor's target index of each vehicle (or -1), shape (n_vehicles,)."""
        return self.supervisor.targets

    def command(
        self, positions: np.ndarray, integrals: StepIntegrals, coverage: np.ndarray
    ) -> np.ndarray:
        """Velocity commands (m/s, before saturation) from the step's integrals.

        The nominal law (7) for every vehicle, the perturbation law (8) towards its target
        for every vehicle the supervisor has given one.

        Parameters
        ----------
        positions : ndarray, shape (n_vehicles,) on a line, (n_vehicles, 2) on the plane
            The vehicles' positions q_i, m.
        integrals : StepIntegrals
            The step's integrals on P (gradient, open_in_footprint).
        coverage : ndarray, shape (n_points,)
            The current P (units of P).

        Returns
        -------
        ndarray, shaped as ``positions``
            The commands u_i, m/s, before saturation.
        """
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

    def stop(self) -> None:
        """e = 0: every vehicle stops (Supervisor.stop)."""
        self.supervisor.stop()
