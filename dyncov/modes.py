"""What each vehicle is doing during a step (dyncov.Mode, recorded per step and vehicle) and
the target index that means "none"; shared by every law and the fleet loop."""

from enum import IntEnum


class Mode(IntEnum):
    """The law a vehicle follows during a step (stored as int8 in results)."""

    NOMINAL = 0
    PERTURBATION = 1
    STOPPED = 2
    LAWNMOWER = 3
    SWEEP = 4  # the coverage-front law (dyncov.laws.front)
    FAILED = 5  # a vehicle lost at its failure time (ControllerConfig.failures)
    TRANSIT = 6  # the coverage-front law, on its way to the start of a sweep at full speed
    STALLED = 7  # a vehicle held still during a stall window (ControllerConfig.stalls)


NO_TARGET = -1
"""The target index of a vehicle without a perturbation target (CoverageHistory.targets)."""
