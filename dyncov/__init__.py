"""dyncov: dynamic (effective) coverage control of vehicle fleets.

Sensor-agnostic: a sensor model gives each vehicle's coverage rate on the domain points and
its derivative with respect to the vehicle's position (see :class:`dyncov.SensorModel`, and
:class:`dyncov.PlanarSensorModel` for vehicles on the plane over a dyncov.SurfaceDomain).
The laws are a table (``dyncov.laws``), the limits and doses of a mission ``dyncov.dose``,
the naive twins of the kernels ``dyncov.testing``.
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach(
    __name__,
    submodules=["dose", "laws", "testing"],
    submod_attrs={
        "config": ["ControllerConfig"],
        "coverage": ["CoverageAccumulator", "Footprints", "StepIntegrals"],
        "domain": ["Domain", "trapezoid_weights"],
        "errors": ["DyncovInputError", "InputError"],
        "fleet": ["CoverageHistory", "run_fleet", "simulate_coverage", "simulate_lawnmower"],
        "modes": ["NO_TARGET", "Mode"],
        "motion": ["PlaneWorkspace"],
        "sensor": ["PlanarSensorModel", "SensorModel"],
        "surface": ["SurfaceDomain"],
    },
)
