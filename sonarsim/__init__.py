"""sonarsim: signal-level sonar simulation and the coverage missions of AUV fleets.

The workflow names are here: load a scenario, run its mission, write and open run files, run
and open sweeps, or do all of ``sonarsim run`` at once (``run``). The building blocks are in
the subpackages: ``acoustics`` (array, pulse, echoes, beamforming, detection), ``seabed``,
``ping``, ``products``, ``coverage`` (the sensor models), ``scenario``, ``missions``, ``io``,
``plots`` and ``testing`` (the kernels' NumPy twins). Every module loads on first use; kernels
are compiled by Numba on first call and cached on disk.
"""

import lazy_loader as _lazy

from sonarsim._version import __version__ as __version__

__getattr__, __dir__, __all__ = _lazy.attach(
    __name__,
    submodules=[
        "acoustics",
        "coverage",
        "errors",
        "io",
        "missions",
        "ping",
        "plots",
        "products",
        "scenario",
        "seabed",
        "sweep",
        "testing",
        "workflow",
    ],
    submod_attrs={
        "errors": ["RunFileError", "ScenarioError", "SonarsimInputError", "SweepSpecError"],
        "io.runfile": ["open_run", "write_run"],
        "io.sweep_index": ["open_sweep", "read_index"],
        "missions.result": ["LineMissionResult", "MissionResult", "PlanarMissionResult"],
        "missions.run": ["run_mission"],
        "scenario.line": ["Scenario"],
        "scenario.load": ["load_scenario", "parse_scenario"],
        "scenario.plane": ["PlanarScenario"],
        "sweep": ["run_sweep"],
        "workflow": ["RunReport", "run"],
    },
)
