"""The paper's mission: scenario -> beam-pattern sensor -> dyncov controller -> result."""

import time
from dataclasses import dataclass

import numpy as np

from dyncov import CoverageHistory, simulate_coverage, simulate_lawnmower
from dyncov.dose import coverage_time_lower_bound
from dyncov.dose.line import dwell_time_limit
from sonarsim.errors import SonarsimInputError
from sonarsim.scenario.line import Scenario

STRATEGIES = ("controller", "lawnmower")


HISTORY_FIELDS = (
    "time",
    "error",
    "positions",
    "controls",
    "modes",
    "targets",
    "coverage",
    "snapshot_time",
    "snapshots",
    "time_to_cover",
)


@dataclass(frozen=True)
class MissionResult:
    """The outcome of :func:`run_mission`.

    Attributes
    ----------
    scenario : Scenario (C* is ``scenario.control.c_star``, also read as ``c_star``)
    seed : int
    strategy : str, "controller" (paper §4) or "lawnmower" (baseline)
    history : dyncov.CoverageHistory, the simulated mission; its fields are read through this
        object too: time (T,) s; error (T,) normalised e(t), e(0) = 1; positions, controls
        (T, N) m, m/s; modes (T, N) int8 dyncov.Mode (0 nominal, 1 perturbation, 2 stopped,
        3 lawnmower); targets (T, N) int domain index or -1; coverage (M,) P at time[-1];
        snapshot_time (S,) s and snapshots (S, M); time_to_cover s or None (first e = 0)
    domain_x, domain_z : ndarray, shape (M,), m: the seabed points
    time_lower_bound : float, s: the dwell-time limit T_LP (dyncov.dose.line): no controller of the
        surviving vehicles covers D sooner, travel ignored
    wall_time : float, s: how long the simulation took
    imaging : ImagingOutcome or None: soundings, profile and mosaic when [imaging] is enabled
    energy_bound : float, s: the looser bound C* l / (N max R) (dyncov.laws.lawnmower)
    min_separation : float, m: least gap between two vehicles after the first 10 s (NaN for
        one vehicle)
    """

    scenario: Scenario
    seed: int
    strategy: str
    history: CoverageHistory
    domain_x: np.ndarray
    domain_z: np.ndarray
    time_lower_bound: float
    wall_time: float
    imaging: "ImagingOutcome | None" = None  # noqa: F821 (sonarsim.missions.imaging, imported lazily)
    energy_bound: float = float("nan")
    min_separation: float = float("nan")

    def __getattr__(self, name):
        if name in HISTORY_FIELDS:  # one copy of the series: the CoverageHistory's
            return getattr(self.history, name)
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")

    @property
    def c_star(self):
        """C*, the required coverage (the scenario's control.c_star: stored once)."""
        return self.scenario.control.c_star

    @property
    def true_coverage(self):
        """P on the true seabed at time[-1], shape (M,): with imaging in the loop recomputed
        from the recorded positions with the beam pattern on the true seabed (the controller
        only knew its estimate); otherwise the controller's own P, which is on the true seabed."""
        return self.imaging.true_coverage if self.imaging is not None else self.coverage

    @property
    def true_min_coverage(self):
        """min over the seabed of the true P, as a fraction of C*."""
        needed = self.scenario.domain().weights > 0
        return float(np.min(self.true_coverage[needed]) / self.c_star)

    @property
    def covered_on_true_seabed(self):
        """The verdict checked against the truth: e reached 0 and the true P >= C* everywhere."""
        return self.time_to_cover is not None and self.true_min_coverage >= 1.0 - 1e-9


def run_mission(scenario, *, seed=0, strategy="controller", progress=None):
    """Simulate a coverage mission.

    Parameters
    ----------
    scenario : Scenario
    seed : int, draws the initial positions when the scenario does not fix them
    strategy : {"controller", "lawnmower"}
    progress : callable(time_s, error) or None

    Returns
    -------
    MissionResult
    """
    if not isinstance(scenario, Scenario):
        raise SonarsimInputError(
            f"scenario must be a Scenario (see load_scenario), got {type(scenario).__name__}"
        )
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise SonarsimInputError(f"seed = {seed!r}: must be an integer >= 0")
    if strategy not in STRATEGIES:
        raise SonarsimInputError(f"strategy = {strategy!r}: must be one of {', '.join(STRATEGIES)}")
    domain = scenario.domain()
    imaging = scenario.imaging.enabled and strategy == "controller"
    sensor = None
    if imaging:  # OpenCV and the imaging chain load only for missions that image
        from sonarsim.coverage.imaging import build_imaging_sensor
        from sonarsim.missions.imaging import imaging_outcome

        sensor = build_imaging_sensor(scenario, seed=int(seed))
    config = scenario.controller_config()
    initial = scenario.initial_positions(int(seed))
    simulate = simulate_coverage if strategy == "controller" else simulate_lawnmower
    started = time.perf_counter()
    beam_sensor = scenario.coverage_sensor()
    history = simulate(
        domain,
        sensor or beam_sensor,
        config,
        initial,
        snapshot_interval=scenario.simulation.snapshot_interval,
        progress=progress,
    )
    wall_time = time.perf_counter() - started
    survivors = initial.shape[0] - len(config.failures)
    limit = dwell_time_limit(domain, beam_sensor, config, max(survivors, 1))
    energy_bound, _, _ = coverage_time_lower_bound(domain, beam_sensor, config, max(survivors, 1))
    return MissionResult(
        scenario=scenario,
        seed=int(seed),
        strategy=strategy,
        history=history,
        domain_x=np.array(domain.x),
        domain_z=np.array(domain.z),
        time_lower_bound=limit.time,
        wall_time=wall_time,
        imaging=imaging_outcome(sensor, scenario, history.positions) if imaging else None,
        energy_bound=energy_bound,
        min_separation=minimum_separation(history.positions, config.time_step, config.failures),
    )


SEPARATION_AFTER = 10.0
"""s: the least gap between vehicles is measured after this start-up time."""


def minimum_separation(positions, time_step, failures=()):
    """Least distance between two vehicles after SEPARATION_AFTER s, m (NaN for one vehicle).
    A vehicle lost at time t (``failures``: (vehicle, t) pairs) has left the line (surfaced):
    from t on it is not counted."""
    if positions.shape[1] < 2:
        return float("nan")
    positions = np.array(positions, dtype=np.float64)
    for vehicle, when in failures:
        positions[int(round(when / time_step)) :, vehicle] = np.nan
    later = positions[int(round(SEPARATION_AFTER / time_step)) :]
    if later.shape[0] == 0:
        later = positions[-1:]
    gaps = np.diff(np.sort(later, axis=1), axis=1)  # NaNs sort last: their gaps are NaN
    return float(np.nanmin(gaps)) if np.any(np.isfinite(gaps)) else float("nan")
