"""What a mission returns, on the line and on the plane: one base with the fields every mission
has (MissionResult), and one subclass per kind with what only that kind has.

Every result keeps the truth beside the estimate: ``coverage`` (through ``history``) is what
the controller credited; ``true_coverage`` and ``true_min_coverage`` are recomputed from the
recorded tracks on the true seabed, and the verdict ``covered_on_true_seabed`` is checked
against them.
"""

from dataclasses import dataclass, fields

import numpy as np

from dyncov import CoverageHistory

HISTORY_FIELDS = tuple(field.name for field in fields(CoverageHistory))
"""The CoverageHistory fields a result reads through (``result.time``, ``result.error``, ...)."""
COVERED_TOLERANCE = 1e-9
"""A true least coverage this far below C* (as a fraction of it) still counts as covered."""


@dataclass(frozen=True)
class MissionResult:
    """What every mission returns; see :class:`LineMissionResult` and
    :class:`PlanarMissionResult` for what each kind adds.

    Attributes
    ----------
    scenario : Scenario or PlanarScenario
        The validated scenario (C* is ``scenario.control.c_star``, also read as ``c_star``).
    seed : int
        The seed of the deployment, the speckle and the noise.
    strategy : str
        "controller" (the scenario's ``[control] law``) or "lawnmower" (the planned baseline).
    history : dyncov.CoverageHistory
        The simulated mission. Its fields are read through the result too: time (T,) s,
        error (T,) normalised e(t), positions (T, N) or (T, N, 2) m, controls, modes,
        targets, coverage (M,) the credited P at time[-1], snapshot_time, snapshots,
        time_to_cover (s or None), headings and separation (the plane).
    time_lower_bound : float
        s: a lower bound on the time to cover (NaN when not computed).
    wall_time : float
        s: how long the mission took to simulate.
    min_separation : float
        m: the least distance between two vehicles (NaN for one vehicle); on the line after
        the first SEPARATION_AFTER s, on the plane over the whole mission.
    """

    scenario: object
    seed: int
    strategy: str
    history: CoverageHistory
    time_lower_bound: float
    wall_time: float
    min_separation: float

    kind = None
    """ "line" or "plane" (each subclass's)."""

    def __getattr__(self, name):
        if name in HISTORY_FIELDS:  # one copy of the series: the CoverageHistory's
            return getattr(self.history, name)
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")

    @property
    def c_star(self) -> float:
        """C*, the required coverage (the scenario's control.c_star: stored once)."""
        return self.scenario.control.c_star

    @property
    def true_coverage(self) -> np.ndarray:
        """P on the true seabed at the end, shape (M,) (each kind says how it is known)."""
        raise NotImplementedError

    @property
    def true_min_coverage(self) -> float:
        """The least true P over the seabed, as a fraction of C*."""
        raise NotImplementedError

    @property
    def covered_on_true_seabed(self) -> bool:
        """The verdict checked against the truth: e reached 0 and the true P >= C* everywhere
        it was checked."""
        return self.time_to_cover is not None and self.true_min_coverage >= 1.0 - COVERED_TOLERANCE


@dataclass(frozen=True)
class LineMissionResult(MissionResult):
    """The outcome of a line mission (the paper's 1-D case).

    The base's ``time_lower_bound`` is the dwell-time limit T_LP (dyncov.dose.line): no
    controller of the surviving vehicles covers D sooner, travel ignored.

    Attributes
    ----------
    scenario : Scenario
        The validated scenario (C* is ``scenario.control.c_star``, also read as ``c_star``).
    seed : int
        The seed of the deployment, the speckle and the noise.
    strategy : str
        "controller" (the scenario's ``[control] law``) or "lawnmower" (the planned baseline).
    history : dyncov.CoverageHistory
        The simulated mission. Its fields are read through the result too: time (T,) s,
        error (T,) normalised e(t), positions (T, N) or (T, N, 2) m, controls, modes,
        targets, coverage (M,) the credited P at time[-1], snapshot_time, snapshots,
        time_to_cover (s or None), headings and separation (the plane).
    time_lower_bound : float
        s: the dwell-time limit T_LP (dyncov.dose.line), a lower bound on the time to cover.
    wall_time : float
        s: how long the mission took to simulate.
    min_separation : float
        m: the least distance between two vehicles after the first SEPARATION_AFTER s (NaN
        for one vehicle).
    domain_x : ndarray, shape (M,)
        The seabed points' x, m.
    domain_z : ndarray, shape (M,)
        The seabed points' elevation z, m.
    imaging : ImagingOutcome or None
        Soundings, profile and mosaic when ``[imaging]`` is enabled.
    energy_bound : float
        s: the looser bound C* l / (N max R) (dyncov.dose.energy).
    """

    domain_x: np.ndarray
    domain_z: np.ndarray
    imaging: object = None
    energy_bound: float = float("nan")

    kind = "line"

    @property
    def true_coverage(self) -> np.ndarray:
        """P on the true seabed at time[-1], shape (M,): with imaging in the loop recomputed
        from the recorded positions with the beam pattern on the true seabed (the controller
        only knew its estimate); otherwise the controller's own P, which is on the true
        seabed."""
        return self.imaging.true_coverage if self.imaging is not None else self.coverage

    @property
    def true_min_coverage(self) -> float:
        """The least true P over the seabed (points of non-zero weight), as a fraction of C*."""
        needed = self.scenario.domain().weights > 0
        return float(np.min(self.true_coverage[needed]) / self.c_star)


@dataclass(frozen=True)
class PlanarMissionResult(MissionResult):
    """The outcome of a planar mission: the survey, its check on the full sensor model, and
    its products.

    Attributes
    ----------
    scenario : PlanarScenario
        The validated scenario (C* is ``scenario.control.c_star``, also read as ``c_star``).
    seed : int
        The seed of the deployment, the speckle and the noise.
    strategy : str
        "controller" (the scenario's ``[control] law``) or "lawnmower" (the planned baseline).
    history : dyncov.CoverageHistory
        The simulated mission. Its fields are read through the result too: time (T,) s,
        error (T,) normalised e(t), positions (T, N) or (T, N, 2) m, controls, modes,
        targets, coverage (M,) the credited P at time[-1], snapshot_time, snapshots,
        time_to_cover (s or None), headings and separation (the plane).
    time_lower_bound : float
        s: the dual dwell-time bound (dyncov.dose.plane), a lower bound on the time to cover
        (NaN when not computed: ``simulation.lower_bound = false``).
    wall_time : float
        s: how long the mission took to simulate.
    min_separation : float
        m: the least distance between two vehicles over the whole mission (NaN for one
        vehicle).
    surface : dyncov.SurfaceDomain
        The true seabed surface.
    check : sonarsim.coverage.CoverageCheck
        The full sensor model's coverage from the recorded tracks, at every point or at a
        sample (the controller credited the windowed sensor's, which is never more).
    gridded : sonarsim.products.GriddedDepth
        The soundings gridded on the depth cells.
    mosaic : sonarsim.products.MosaicImages
        The elevation (m, z up) and backscatter (dB) mosaics.
    n_pings : int
        Pings made along the tracks.
    depth_rmse : float
        m, the gridded estimate against the true surface (cells with soundings).
    """

    surface: object
    check: object
    gridded: object
    mosaic: object
    n_pings: int
    depth_rmse: float

    kind = "plane"

    @property
    def true_coverage(self) -> np.ndarray:
        """P of the full sensor model from the recorded tracks, shape (M,) in the surface's
        point order (NaN at points not checked)."""
        return self.check.coverage

    @property
    def true_min_coverage(self) -> float:
        """The least checked true P, as a fraction of C*."""
        return self.check.least(self.c_star)

    @property
    def cells_filled(self) -> float:
        """The fraction of depth cells that hold a sounding."""
        return float(np.mean(self.gridded.count > 0))
