"""dyncov: dynamic (effective) coverage control of vehicle fleets.

Sensor-agnostic: a sensor model gives each vehicle's coverage rate on the domain points and
its derivative with respect to the vehicle's position (see :class:`dyncov.SensorModel`, and
:class:`dyncov.PlanarSensorModel` for vehicles on the plane over a dyncov.SurfaceDomain).
"""

from .baselines import coverage_time_lower_bound, delivery_rate, simulate_lawnmower
from .config import ControllerConfig
from .coverage import CoverageAccumulator, StepIntegrals
from .domain import Domain, trapezoid_weights
from .errors import DyncovInputError, InputError
from .fleet import CoverageHistory, SwitchingController, run_fleet, simulate_coverage
from .laws import nominal_control, perturbation_control, saturate
from .motion import PlaneWorkspace
from .plane_bound import planar_dwell_time_limit
from .sensor import PlanarSensorModel, SensorModel
from .supervisor import Mode, Supervisor
from .surface import SurfaceDomain
from .testing import normalised_error, penalty, penalty_derivative

__all__ = [
    "ControllerConfig",
    "CoverageAccumulator",
    "CoverageHistory",
    "Domain",
    "DyncovInputError",
    "InputError",
    "Mode",
    "PlanarSensorModel",
    "PlaneWorkspace",
    "SensorModel",
    "StepIntegrals",
    "Supervisor",
    "SurfaceDomain",
    "SwitchingController",
    "coverage_time_lower_bound",
    "delivery_rate",
    "nominal_control",
    "normalised_error",
    "penalty",
    "penalty_derivative",
    "perturbation_control",
    "planar_dwell_time_limit",
    "run_fleet",
    "saturate",
    "simulate_coverage",
    "simulate_lawnmower",
    "trapezoid_weights",
]
