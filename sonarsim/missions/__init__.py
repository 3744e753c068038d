"""Missions: a scenario simulated to its result, on the line (``line``) or the plane
(``plane``), through one entry point (``run_mission``). A mission returns a result and never
writes a file or draws (sonarsim.workflow does both)."""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach(
    __name__,
    submod_attrs={
        "imaging": ["ImagingOutcome"],
        "line": ["SEPARATION_AFTER", "minimum_separation"],
        "progress": ["MissionProgress"],
        "result": ["LineMissionResult", "MissionResult", "PlanarMissionResult"],
        "run": ["MISSION_KINDS", "STRATEGIES", "run_mission"],
    },
)
