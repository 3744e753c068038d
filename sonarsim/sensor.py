"""The paper's sensor model for coverage: the beam pattern's power BP^2 (paper §4)."""

import math

import numpy as np

from ._kernels.beam_pattern import beam_coverage_rate
from .array import LineArray
from .errors import SonarsimInputError


def check_rate_outputs(vehicle_x, point_x, out_rate, out_rate_gradient):
    """The output arrays of a SensorModel.evaluate: C-contiguous float64 of shape
    (n_vehicles, n_points), or a SonarsimInputError naming the one that is not."""
    expected = (vehicle_x.shape[0], point_x.shape[0])
    for name, out in (("out_rate", out_rate), ("out_rate_gradient", out_rate_gradient)):
        if out.shape != expected or out.dtype != np.float64 or not out.flags.c_contiguous:
            raise SonarsimInputError(
                f"{name} must be C-contiguous float64 of shape {expected}, "
                f"got {out.dtype} {out.shape}"
            )


class BeamPatternSensor:
    """Coverage rate S_i(q~) = BP^2(beta_i(q~)) of a vehicle on the line z = line_height.

    Implements dyncov.SensorModel. Units: S in 1/s (so P = integral of S dt is dimensionless
    "samples", C* = 6000 in the paper); the peak rate is Ns^2.

    Parameters
    ----------
    array : LineArray
    line_height : float, m, z of the vehicles' line
    steering_angle : float, rad, theta (0: straight down, as for coverage in the paper)
    """

    def __init__(self, array, *, line_height, steering_angle=0.0):
        if not isinstance(array, LineArray):
            raise SonarsimInputError(f"array must be a LineArray, got {type(array).__name__}")
        if not math.isfinite(line_height):
            raise SonarsimInputError(f"line_height = {line_height!r}: must be finite (m)")
        self.array = array
        self.line_height = float(line_height)
        self.steering_angle = float(steering_angle)
        self.peak_rate = float(array.n_elements) ** 2

    def evaluate(self, vehicle_x, point_x, point_z, *, out_rate, out_rate_gradient):
        """Write S_ij = BP^2 and dS_ij/dx_i; see dyncov.SensorModel.evaluate."""
        vehicle_x = np.ascontiguousarray(vehicle_x, dtype=np.float64)
        point_x = np.ascontiguousarray(point_x, dtype=np.float64)
        point_z = np.ascontiguousarray(point_z, dtype=np.float64)
        if np.any(point_z >= self.line_height):
            raise SonarsimInputError(
                f"domain points must lie below the vehicles' line z = {self.line_height} m"
            )
        check_rate_outputs(vehicle_x, point_x, out_rate, out_rate_gradient)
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
