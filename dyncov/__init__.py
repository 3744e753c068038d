"""dyncov: dynamic (effective) coverage control of vehicle fleets.

Sensor-agnostic: a sensor model gives each vehicle's coverage rate on the domain points and
its derivative with respect to the vehicle's position (see :class:`dyncov.SensorModel`).
"""

from .baselines import coverage_time_lower_bound, delivery_rate, simulate_lawnmower
from .config import ControllerConfig
from .coverage import CoverageAccumulator, StepIntegrals
from .domain import Domain, trapezoid_weights
from .errors import DyncovInputError, InputError
from .fleet import CoverageHistory, SwitchingController, run_fleet, simulate_coverage
from .laws import nominal_control, perturbation_control, saturate
from .sensor import SensorModel
from .supervisor import Mode, Supervisor
from .testing import normalised_error, penalty, penalty_derivative

__all__ = [
    "ControllerConfig",
    "CoverageAccumulator",
    "CoverageHistory",
    "Domain",
    "DyncovInputError",
    "InputError",
    "Mode",
    "SensorModel",
    "StepIntegrals",
    "Supervisor",
    "SwitchingController",
    "coverage_time_lower_bound",
    "delivery_rate",
    "nominal_control",
    "normalised_error",
    "penalty",
    "penalty_derivative",
    "perturbation_control",
    "run_fleet",
    "saturate",
    "simulate_coverage",
    "simulate_lawnmower",
    "trapezoid_weights",
]
