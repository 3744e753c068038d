"""The paper's sensor model for coverage: the beam pattern's power BP^2 (paper §4)."""

import math

import numpy as np
from numpy.typing import ArrayLike

from sonarsim._kernels.beam_pattern import beam_coverage_rate
from sonarsim.acoustics.array import LineArray
from sonarsim.checks import writeable_output
from sonarsim.errors import SonarsimInputError


def checked_sensor_arguments(
    vehicle_x: ArrayLike,
    point_x: ArrayLike,
    point_z: ArrayLike,
    out_rate: np.ndarray,
    out_rate_gradient: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The arguments of every SensorModel.evaluate, checked before a kernel touches them.

    ``vehicle_x``, ``point_x`` and ``point_z`` must be finite 1-D arrays, the last two of one
    length; the outputs C-contiguous float64 of shape (n_vehicles, n_points). Returns the three
    inputs as contiguous float64 arrays, or raises a SonarsimInputError naming what is wrong
    (a kernel given 3 z values for 5 points would read past the array).
    """
    arrays = []
    for name, values in (("vehicle_x", vehicle_x), ("point_x", point_x), ("point_z", point_z)):
        array = np.ascontiguousarray(values, dtype=np.float64)
        if array.ndim != 1:
            raise SonarsimInputError(f"{name} must be 1-D, got shape {array.shape}")
        if not np.all(np.isfinite(array)):
            raise SonarsimInputError(f"{name} contains NaN or infinite values")
        arrays.append(array)
    vehicle_x, point_x, point_z = arrays
    if point_z.shape != point_x.shape:
        raise SonarsimInputError(
            f"point_z has {point_z.shape[0]} values for {point_x.shape[0]} points (point_x)"
        )
    expected = (vehicle_x.shape[0], point_x.shape[0])
    writeable_output("out_rate", out_rate, expected)
    writeable_output("out_rate_gradient", out_rate_gradient, expected)
    return vehicle_x, point_x, point_z


class BeamPatternSensor:
    """Coverage rate S_i(q~) = BP^2(beta_i(q~)) of a vehicle on the line z = line_height.

    Implements dyncov.SensorModel. Units: S in 1/s (so P = integral of S dt is dimensionless
    "samples", C* = 6000 in the paper); the peak rate is Ns^2.

    Parameters
    ----------
    array : LineArray
        The receive array (its element count, pitch, frequency and sound speed).
    line_height : float
        z of the vehicles' line, m.
    steering_angle : float
        The beam's steering theta, rad (0, the default: straight down, as for coverage in
        the paper).
    """

    def __init__(self, array: LineArray, *, line_height: float, steering_angle: float = 0.0):
        if not isinstance(array, LineArray):
            raise SonarsimInputError(f"array must be a LineArray, got {type(array).__name__}")
        if not math.isfinite(line_height):
            raise SonarsimInputError(f"line_height = {line_height!r}: must be finite (m)")
        self.array = array
        self.line_height = float(line_height)
        self.steering_angle = float(steering_angle)
        self.peak_rate = float(array.n_elements) ** 2

    def evaluate(
        self,
        vehicle_x: ArrayLike,
        point_x: ArrayLike,
        point_z: ArrayLike,
        *,
        out_rate: np.ndarray,
        out_rate_gradient: np.ndarray,
    ) -> None:
        """Write S_ij = BP^2 and dS_ij/dx_i; see dyncov.SensorModel.evaluate.

        Parameters
        ----------
        vehicle_x : array_like, shape (n_vehicles,)
            Positions on the vehicles' line, m.
        point_x : array_like, shape (n_points,)
            x of the domain points, m.
        point_z : array_like, shape (n_points,)
            z of the domain points, m, below the vehicles' line.
        out_rate : ndarray, shape (n_vehicles, n_points)
            float64, written: S_ij, 1/s.
        out_rate_gradient : ndarray, shape (n_vehicles, n_points)
            float64, written: dS_ij/dx_i, 1/s/m.
        """
        vehicle_x, point_x, point_z = checked_sensor_arguments(
            vehicle_x, point_x, point_z, out_rate, out_rate_gradient
        )
        if np.any(point_z >= self.line_height):
            raise SonarsimInputError(
                f"domain points must lie below the vehicles' line z = {self.line_height} m"
            )
        vehicle_z = np.full(vehicle_x.shape[0], self.line_height)
        beam_coverage_rate(
            vehicle_x,
            vehicle_z,
            point_x,
            point_z,
            math.sin(self.steering_angle),
            self.array.half_phase,
            self.array.n_elements,
            out_rate,
            out_rate_gradient,
        )
