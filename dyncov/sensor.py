"""What dyncov needs from a sensor: a coverage rate per vehicle and domain point, and its slope.

dyncov knows nothing of acoustics. Any object with this interface can drive the controller;
sonarsim supplies the beam-pattern sensor of the paper.
"""

from typing import Protocol

import numpy as np


class SensorModel(Protocol):
    """A sensor model for effective coverage.

    Attributes
    ----------
    peak_rate : float
        The largest coverage rate one vehicle can deliver to one point (units of P per s).
        The footprint W_i of condition C1 is where the rate is at least a fraction of it.
    """

    peak_rate: float

    def evaluate(
        self,
        vehicle_x: np.ndarray,
        point_x: np.ndarray,
        point_z: np.ndarray,
        *,
        out_rate: np.ndarray,
        out_rate_gradient: np.ndarray,
    ) -> None:
        """Write the coverage rate S_ij and dS_ij/dx_i.

        Parameters
        ----------
        vehicle_x : ndarray, shape (n_vehicles,), m, positions on the vehicles' line
        point_x, point_z : ndarray, shape (n_points,), m, domain points
        out_rate : ndarray, shape (n_vehicles, n_points), float64, written: S_ij (P per s)
        out_rate_gradient : ndarray, shape (n_vehicles, n_points), float64, written:
            dS_ij/dx_i (P per s per m)
        """
        ...
