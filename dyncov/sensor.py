"""What dyncov needs from a sensor: a coverage rate per vehicle and domain point, and its slope.

dyncov knows nothing of acoustics. Any object with this interface can drive the controller;
sonarsim supplies the beam-pattern sensor of the paper.
"""

from typing import Protocol

import numpy as np


class SensorModel(Protocol):
    """A sensor model for effective coverage.

    A protocol: any object with the attribute and the method below drives the controller on
    a line (dyncov.motion.LineMotion).

    Notes
    -----
    Besides :meth:`evaluate`, a sensor model has the attribute

    ``peak_rate`` : float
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
        vehicle_x : ndarray, shape (n_vehicles,)
            The vehicles' positions on their line, m.
        point_x : ndarray, shape (n_points,)
            The domain points' x, m.
        point_z : ndarray, shape (n_points,)
            The domain points' z, m.
        out_rate : ndarray, shape (n_vehicles, n_points), float64
            Written: S_ij, P per s.
        out_rate_gradient : ndarray, shape (n_vehicles, n_points), float64
            Written: dS_ij/dx_i, P per s per m.
        """
        ...


class PlanarSensorModel(Protocol):
    """A sensor model for vehicles on the plane (dyncov.motion.PlaneMotion).

    A protocol: any object with the attributes and the method below drives the controller on
    the plane.

    Notes
    -----
    Besides :meth:`evaluate`, a planar sensor model has the attributes

    ``peak_rate`` : float
        The largest coverage rate one vehicle gives one point, P per s.
    ``line_height`` : float
        z of the vehicles' plane, m.
    """

    peak_rate: float
    line_height: float

    def evaluate(
        self,
        vehicle_xy: np.ndarray,
        heading: np.ndarray,
        point_xyz: np.ndarray,
        *,
        out_rate: np.ndarray,
        out_gradient: np.ndarray,
    ) -> None:
        """Write the rate R_ij and dR_ij/dq_i (heading held).

        Parameters
        ----------
        vehicle_xy : ndarray, shape (N, 2)
            The vehicles' positions q_i on the plane, m.
        heading : ndarray, shape (N,)
            The vehicles' headings, rad, from the x axis towards y.
        point_xyz : ndarray, shape (M, 3)
            Seabed points below the plane, m.
        out_rate : ndarray, shape (N, M), float64
            Written: R, P per s.
        out_gradient : ndarray, shape (N, 2, M), float64
            Written: dR/dq_x and dR/dq_y, P per s per m.
        """
        ...
