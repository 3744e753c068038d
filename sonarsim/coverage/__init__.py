"""The sensor models dyncov steers by (its SensorModel and PlanarSensorModel): the paper's
beam pattern BP^2 on the line, the imaging sensor that credits coverage on its own soundings,
the Mills cross on the plane; and the check of a planar mission's coverage on the full model."""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach(
    __name__,
    submod_attrs={
        "beam_pattern": ["BeamPatternSensor"],
        "check": ["CoverageCheck", "check_coverage"],
        "imaging": ["EstimateModel", "ImagingSensor"],
        "mills_cross": ["MillsCrossSensor", "headings_from_track"],
    },
)
