"""sonarsim: signal-level sonar simulation and the coverage missions of AUV fleets.

Kernels are compiled by Numba on first use and cached on disk.
"""

from importlib.metadata import PackageNotFoundError, version

from .acquisition import Acquisition
from .array import LineArray, beam_pattern, beam_pattern_derivative
from .beamforming import delay_and_sum
from .detection import Triplets, detect, envelope, envelope_peaks
from .echoes import synthesize_echoes
from .errors import ScenarioError, SonarsimInputError
from .gpu import gpu_status
from .imaging import Ping, PingConfig, ping
from .mission import MissionResult, run_mission
from .profile import Profile, grid_profile
from .pulse import ToneBurst
from .scenario import Scenario, load_scenario, parse_scenario
from .seabed import seabed_scatterers
from .sensor import BeamPatternSensor

_LAZY = {
    "RunFileError": "storage",
    "open_run": "storage",
    "read_run": "storage",
    "write_run": "storage",
    "read_index": "sweep_index",
    "open_sweep": "sweep_index",
    "run_sweep": "sweep",
    "load_any_scenario": "scenario_planar",
    "PlanarScenario": "scenario_planar",
    "run_planar_survey": "planar_mission",
}


def __getattr__(name):
    """Import the HDF5 module (h5py) only when a run file is read or written, and the plane's
    modules only when a planar scenario or survey is used."""
    if name in _LAZY:
        from importlib import import_module

        return getattr(import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


try:
    __version__ = version("sonarsim")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0+unknown"

__all__ = [
    "Acquisition",
    "BeamPatternSensor",
    "LineArray",
    "MissionResult",
    "Ping",
    "PingConfig",
    "Profile",
    "ToneBurst",
    "Triplets",
    "delay_and_sum",
    "detect",
    "envelope",
    "envelope_peaks",
    "gpu_status",
    "grid_profile",
    "ping",
    "seabed_scatterers",
    "synthesize_echoes",
    "RunFileError",
    "Scenario",
    "ScenarioError",
    "SonarsimInputError",
    "beam_pattern",
    "beam_pattern_derivative",
    "load_scenario",
    "load_any_scenario",
    "PlanarScenario",
    "run_planar_survey",
    "open_run",
    "open_sweep",
    "read_index",
    "run_sweep",
    "parse_scenario",
    "read_run",
    "run_mission",
    "write_run",
]
