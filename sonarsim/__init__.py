"""sonarsim: signal-level sonar simulation and the coverage missions of AUV fleets.

Kernels are compiled by Numba on first use and cached on disk.
"""

from importlib.metadata import PackageNotFoundError, version

from sonarsim.acoustics.acquisition import Acquisition
from sonarsim.acoustics.array import LineArray, beam_pattern, beam_pattern_derivative
from sonarsim.acoustics.beamforming import delay_and_sum
from sonarsim.acoustics.detection import Triplets, detect, envelope, envelope_peaks
from sonarsim.acoustics.echoes import synthesize_echoes
from sonarsim.acoustics.gpu import gpu_status
from sonarsim.acoustics.pulse import ToneBurst
from sonarsim.coverage.beam_pattern import BeamPatternSensor
from sonarsim.errors import ScenarioError, SonarsimInputError
from sonarsim.missions.line import MissionResult, run_mission
from sonarsim.ping.chain import Ping, PingConfig, ping
from sonarsim.products.profile import Profile, grid_profile
from sonarsim.scenario.line import Scenario
from sonarsim.scenario.load import load_scenario, parse_scenario
from sonarsim.seabed.scatterers import seabed_scatterers

_LAZY = {
    "RunFileError": "sonarsim.io.line",
    "open_run": "sonarsim.io.line",
    "read_run": "sonarsim.io.line",
    "write_run": "sonarsim.io.line",
    "read_index": "sonarsim.io.sweep_index",
    "open_sweep": "sonarsim.io.sweep_index",
    "run_sweep": "sonarsim.sweep",
    "PlanarScenario": "sonarsim.scenario.plane",
    "run_planar_survey": "sonarsim.missions.plane",
}


def __getattr__(name):
    """Import the HDF5 module (h5py) only when a run file is read or written, and the plane's
    modules only when a planar scenario or survey is used."""
    if name in _LAZY:
        from importlib import import_module

        return getattr(import_module(_LAZY[name]), name)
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
