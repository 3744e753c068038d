"""The closed loop: sensor -> coverage -> supervisor -> laws -> forward Euler, until e = 0."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from dyncov.coverage import CoverageAccumulator
from dyncov.errors import DyncovInputError
from dyncov.laws.table import LAW_TABLE, LAWNMOWERS, laws_for
from dyncov.modes import Mode
from dyncov.motion import LineMotion, PlaneMotion, PlaneWorkspace, saturate
from dyncov.recredit import DwellRecord
from dyncov.surface import SurfaceDomain

if TYPE_CHECKING:
    from dyncov.config import ControllerConfig
    from dyncov.domain import Domain
    from dyncov.sensor import PlanarSensorModel, SensorModel

PROGRESS_EVERY = 200
"""Steps between progress callbacks."""


@dataclass(frozen=True)
class CoverageHistory:
    """A simulated coverage mission. Index k is time k * dt; the last row is the final state.

    Attributes
    ----------
    time : ndarray, shape (T,)
        Time of each row, s.
    error : ndarray, shape (T,)
        Normalised e(t) (e(0) = 1).
    positions : ndarray, shape (T, N) on a line, (T, N, 2) on the plane
        The vehicles' positions, m.
    controls : ndarray, shaped as positions
        The velocities applied from time[k] to time[k] + dt, m/s (zero in the final row once
        e = 0).
    modes : ndarray, shape (T, N), int8
        dyncov.Mode of each vehicle.
    targets : ndarray, shape (T, N), int
        Domain index of the perturbation target, or -1 (dyncov.NO_TARGET).
    coverage : ndarray, shape (n_points,)
        P at time[-1] (units of P).
    snapshot_time : ndarray, shape (S,)
        Times of the coverage snapshots, s.
    snapshots : ndarray, shape (S, n_points)
        P at snapshot_time.
    time_to_cover : float or None
        The first time with e = 0, s; None if the run ended at ``duration`` first.
    headings : ndarray, shape (T, N), or None
        On the plane: psi during step k, rad, the direction of step k - 1's velocity (the
        rates of step k are needed to compute its control, so the heading follows the
        velocity one step late; row 0 is the initial heading); None on a line.
    separation : ndarray, shape (T,), or None
        On the plane: the least pairwise distance at time[k], m (inf for one vehicle); None
        on a line.
    """

    time: np.ndarray
    error: np.ndarray
    positions: np.ndarray
    controls: np.ndarray
    modes: np.ndarray
    targets: np.ndarray
    coverage: np.ndarray
    snapshot_time: np.ndarray
    snapshots: np.ndarray
    time_to_cover: float | None
    headings: np.ndarray | None = None
    separation: np.ndarray | None = None


def simulate_coverage(
    domain: Domain | SurfaceDomain,
    sensor: SensorModel | PlanarSensorModel,
    config: ControllerConfig,
    initial_positions: ArrayLike,
    *,
    snapshot_interval: float = 5.0,
    progress: Callable[[float, float], object] | None = None,
    workspace: PlaneWorkspace | None = None,
) -> CoverageHistory:
    """Run the coverage controller of ``config.law`` on ``domain`` until e = 0: the paper's
    switching controller of §4 (``"paper"``), the coverage-front law (``"front"``,
    dyncov.laws.front, on a line) or the lane law (``"lanes"``, dyncov.laws.lanes, on the
    plane); dyncov.laws.table lists them.

    On a line (``domain`` a dyncov.Domain) as in the paper; on the plane (a
    dyncov.SurfaceDomain, docs/model.md §6) with the paper's laws generalised: law (7) takes the
    gradient in both coordinates, law (8) the nearest uncovered grid point, and every step
    passes the collision filter of ``workspace``.

    Parameters
    ----------
    domain : dyncov.Domain or dyncov.SurfaceDomain
        The seabed to cover: a curve under a line of vehicles, or a surface under vehicles
        on the plane.
    sensor : dyncov.SensorModel or dyncov.PlanarSensorModel
        The sensor model: a SensorModel on a line, a PlanarSensorModel on the plane.
    config : dyncov.ControllerConfig
        The controller settings, ``law`` among them.
    initial_positions : array_like, shape (n_vehicles,) or (n_vehicles, 2)
        The vehicles' positions at t = 0, m: on [line_start, line_end] on a line, inside
        the workspace on the plane.
    snapshot_interval : float
        Time between stored coverage snapshots, s, > 0.
    progress : callable or None
        ``progress(time_s, error)``, called every few hundred steps (PROGRESS_EVERY) and
        at the last step (e = 0 or the time limit); None: no callback.
    workspace : dyncov.PlaneWorkspace or None
        Where the vehicles may go on the plane (plane only; None: PlaneWorkspace()).

    Returns
    -------
    CoverageHistory
        The simulated mission.
    """
    if config.law not in LAW_TABLE:
        raise DyncovInputError(f"law = {config.law!r}: must be one of {', '.join(LAW_TABLE)}")
    law = LAW_TABLE[config.law]

    def build(motion, domain, sensor, config):
        if motion.kind not in law.kinds:
            elsewhere = ", ".join(laws_for(motion.kind))
            raise DyncovInputError(
                f"law = {law.name!r} runs on the {' and the '.join(law.kinds)}; on the "
                f"{motion.kind} use one of {elsewhere}"
            )
        return law.build(motion, domain, sensor, config)

    return _simulate(
        build, domain, sensor, config, initial_positions,
        snapshot_interval=snapshot_interval, progress=progress, workspace=workspace,
    )  # fmt: skip


def simulate_lawnmower(
    domain: Domain | SurfaceDomain,
    sensor: SensorModel | PlanarSensorModel,
    config: ControllerConfig,
    initial_positions: ArrayLike,
    *,
    snapshot_interval: float = 5.0,
    progress: Callable[[float, float], object] | None = None,
    workspace: PlaneWorkspace | None = None,
) -> CoverageHistory:
    """Run the planned lawnmower of ``domain``'s kind through the same loop as the controllers.

    On a line the depth-matched sweep of sectors, on the plane the planned boustrophedon
    (dyncov.laws.lawnmower). Arguments as :func:`simulate_coverage`.

    Parameters
    ----------
    domain : dyncov.Domain or dyncov.SurfaceDomain
        The seabed to cover: a curve under a line of vehicles, or a surface under vehicles
        on the plane.
    sensor : dyncov.SensorModel or dyncov.PlanarSensorModel
        The sensor model: a SensorModel on a line, a PlanarSensorModel on the plane.
    config : dyncov.ControllerConfig
        The controller settings (``law`` is not read).
    initial_positions : array_like, shape (n_vehicles,) or (n_vehicles, 2)
        The vehicles' positions at t = 0, m: on [line_start, line_end] on a line, inside
        the workspace on the plane.
    snapshot_interval : float
        Time between stored coverage snapshots, s, > 0.
    progress : callable or None
        ``progress(time_s, error)``, called every few hundred steps (PROGRESS_EVERY) and
        at the last step (e = 0 or the time limit); None: no callback.
    workspace : dyncov.PlaneWorkspace or None
        Where the vehicles may go on the plane (plane only; None: PlaneWorkspace()).

    Returns
    -------
    CoverageHistory
        The simulated mission, with modes LAWNMOWER (then STOPPED once e = 0).
    """

    def build(motion, domain, sensor, config):
        return LAWNMOWERS[motion.kind](motion, domain, sensor, config)

    return _simulate(
        build, domain, sensor, config, initial_positions,
        snapshot_interval=snapshot_interval, progress=progress, workspace=workspace,
    )  # fmt: skip


def _simulate(
    make_controller, domain, sensor, config, initial_positions, *, snapshot_interval,
    progress, workspace,
):  # fmt: skip
    """run_fleet with the motion of ``domain`` and ``make_controller(motion, domain, sensor,
    config)``; other arguments as in :func:`simulate_coverage`."""
    motion = make_motion(domain, config, initial_positions, workspace)
    return run_fleet(
        domain,
        sensor,
        config,
        motion.initial_positions,
        make_controller(motion, domain, sensor, config),
        snapshot_interval=snapshot_interval,
        progress=progress,
        motion=motion,
    )


def make_motion(
    domain: Domain | SurfaceDomain,
    config: ControllerConfig,
    initial_positions: ArrayLike,
    workspace: PlaneWorkspace | None = None,
) -> LineMotion | PlaneMotion:
    """LineMotion for a dyncov.Domain, PlaneMotion for a dyncov.SurfaceDomain.

    Parameters
    ----------
    domain : dyncov.Domain or dyncov.SurfaceDomain
        The seabed: its kind decides the motion.
    config : dyncov.ControllerConfig
        The controller settings.
    initial_positions : array_like, shape (n_vehicles,) or (n_vehicles, 2)
        The vehicles' positions at t = 0, m.
    workspace : dyncov.PlaneWorkspace or None
        Plane only (None: PlaneWorkspace()); a workspace with a dyncov.Domain is an error.

    Returns
    -------
    LineMotion or PlaneMotion
        The kinematics of the vehicles over ``domain``.
    """
    if isinstance(domain, SurfaceDomain):
        workspace = PlaneWorkspace() if workspace is None else workspace
        return PlaneMotion(config, initial_positions, domain, workspace)
    if workspace is not None:
        raise DyncovInputError("workspace: only for a SurfaceDomain (vehicles on the plane)")
    return LineMotion(config, initial_positions)


def run_fleet(
    domain: Domain | SurfaceDomain,
    sensor: SensorModel | PlanarSensorModel,
    config: ControllerConfig,
    initial_positions: ArrayLike,
    controller: Any,
    *,
    snapshot_interval: float = 5.0,
    progress: Callable[[float, float], object] | None = None,
    motion: LineMotion | PlaneMotion | None = None,
) -> CoverageHistory:
    """Forward-Euler loop shared by every controller: sense, cover, command, move.

    At step k (time k dt): the sensor gives S_i(q_k); the accumulator measures e_k and the
    integrals on P_k; if e_k = 0 every vehicle stops and the run ends; otherwise the
    controller's command is saturated and applied, q_{k+1} = q_k + dt u_k (kept on the line,
    or on the plane through the collision filter: dyncov.motion), and
    P_{k+1} = P_k + dt sum_i S_i(q_k). A vehicle listed in ``config.failures`` is lost
    from its failure time on: its rate and command are zero (the controller is told through
    ``fail(i)`` where it has one). A vehicle in one of ``config.stalls``'s windows holds still
    (its command is zero, its sensor still gives its rate where it sits; the controller is told
    through ``stall(i)`` when the window opens and ``resume(i)`` when it closes, where it has
    them). P is kept as a snapshot at every failure and stall start (the remaining-work
    limits of dyncov.dose.faults start from it). On the plane, a sensor with ``windowed``
    true gives its rates on each vehicle's footprint only (``footprints(q, psi, domain)``, a
    dyncov.coverage.Footprints), and P is stepped there (the same sums, cost proportional to
    the footprints' size rather than to N M). A sensor that learns the seabed (it has
    ``estimate_version`` and ``coverage_model()``; on a line only) has P re-credited on its
    latest estimate whenever the estimate changes (dyncov.recredit), so that coverage
    credited early on a wrong estimate does not stay credited.

    Parameters
    ----------
    domain : dyncov.Domain or dyncov.SurfaceDomain
        The seabed to cover (its ``weights``, ``size`` and ``weighted_length`` are read).
    sensor : dyncov.SensorModel or dyncov.PlanarSensorModel
        The sensor model: a SensorModel on a line, a PlanarSensorModel on the plane.
    config : dyncov.ControllerConfig
        The controller settings (time_step, duration, c_star, exponent,
        footprint_fraction, max_speed, failures, line_start, line_end).
    initial_positions : array_like, shape (n_vehicles,)
        The vehicles' positions at t = 0 on the line, m; read only when ``motion`` is None
        (a motion holds its own).
    controller : object
        An object with ``command(positions, integrals, coverage) -> ndarray``, ``stop()``,
        and arrays ``modes`` and ``targets`` of shape (n_vehicles,); ``fail(vehicle)``
        where it re-plans for a lost vehicle, ``stall(vehicle)`` and ``resume(vehicle)``
        where it re-plans around a stalled one.
    snapshot_interval : float
        Time between stored coverage snapshots, s, > 0.
    progress : callable or None
        ``progress(time_s, error)``, called every few hundred steps (PROGRESS_EVERY) and
        at the last step (e = 0 or the time limit); None: no callback.
    motion : LineMotion or PlaneMotion, or None
        The kinematics, or None for the line (see :func:`make_motion`).

    Returns
    -------
    CoverageHistory
        The simulated mission.
    """
    motion = LineMotion(config, initial_positions) if motion is None else motion
    positions = motion.initial_positions.copy()
    fail_time = np.full(positions.shape[0], np.inf)
    for vehicle, when in config.failures:
        if vehicle >= positions.shape[0]:
            raise DyncovInputError(
                f"failures: vehicle {vehicle} does not exist ({positions.shape[0]} vehicles)"
            )
        fail_time[vehicle] = min(fail_time[vehicle], when)
    failed = np.zeros(positions.shape[0], dtype=bool)
    stall_windows = _stall_windows(config.stalls, positions.shape[0])
    stalled = np.zeros(positions.shape[0], dtype=bool)
    if not (np.isfinite(snapshot_interval) and snapshot_interval > 0):
        raise DyncovInputError(f"snapshot_interval = {snapshot_interval!r}: must be > 0 s")
    n_vehicles = positions.shape[0]
    dt = config.time_step
    max_steps = int(np.floor(config.duration / dt + 1e-9))
    snapshot_every = max(1, int(round(snapshot_interval / dt)))

    accumulator = CoverageAccumulator(
        domain.weights,
        n_vehicles,
        c_star=config.c_star,
        exponent=config.exponent,
        footprint_rate=config.footprint_fraction * sensor.peak_rate,
        n_coordinates=motion.n_coordinates,
    )
    error_scale = config.c_star**config.exponent * domain.weighted_length
    # a sensor whose rate vanishes outside each vehicle's footprint gives it there only
    on_footprints = motion.n_coordinates == 2 and getattr(sensor, "windowed", False)
    if on_footprints:
        rate = rate_gradient = None
    else:
        rate = np.empty((n_vehicles, domain.size))
        rate_gradient = motion.gradient_buffer(domain.size)

    rows = max_steps + 1
    error = np.empty(rows)
    position_log = np.empty((rows,) + positions.shape)
    control_log = np.zeros((rows,) + positions.shape)
    planar = motion.n_coordinates == 2
    heading_log = np.empty((rows, n_vehicles)) if planar else None
    separation_log = np.empty(rows) if planar else None
    mode_log = np.empty((rows, n_vehicles), dtype=np.int8)
    target_log = np.empty((rows, n_vehicles), dtype=np.int64)
    snapshot_time, snapshots = [], []
    time_to_cover = None

    # a sensor that learns the seabed: coverage is re-credited on each new estimate
    learns = hasattr(sensor, "estimate_version") and hasattr(sensor, "coverage_model")
    if learns and planar:
        raise DyncovInputError("a sensor that learns the seabed runs on a line only so far")
    dwell = DwellRecord(config.line_start, config.line_end) if learns else None
    credited_version = getattr(sensor, "estimate_version", None)

    k = 0
    while True:
        if on_footprints:
            footprints = sensor.footprints(positions, motion.heading, domain)
        else:
            motion.sense(sensor, positions, domain, rate, rate_gradient)
        version = getattr(sensor, "estimate_version", None)
        if dwell is not None and version != credited_version:
            # the estimate changed: credit the coverage so far on the latest estimate
            accumulator.coverage[:] = dwell.coverage(sensor.coverage_model(), domain.x, domain.z)
            credited_version = version
        newly_failed = ~failed & (k * dt >= fail_time - 1e-12)
        for vehicle in np.flatnonzero(newly_failed):
            failed[vehicle] = True
            if hasattr(controller, "fail"):
                controller.fail(vehicle)
        now_stalled = _stalled_at(stall_windows, k * dt) & ~failed
        stall_starts = now_stalled & ~stalled
        for vehicle in np.flatnonzero(stall_starts):
            if hasattr(controller, "stall"):
                controller.stall(vehicle)
        for vehicle in np.flatnonzero(stalled & ~now_stalled & ~failed):
            if hasattr(controller, "resume"):
                controller.resume(vehicle)
        stalled = now_stalled
        fault_event = bool(np.any(newly_failed) or np.any(stall_starts))
        if on_footprints:
            footprints.silence(failed)
            integrals = accumulator.step_footprints(footprints, dt)
        else:
            rate[failed] = 0.0
            rate_gradient[failed] = 0.0
            integrals = accumulator.step(rate, rate_gradient, dt)
        error[k] = integrals.error / error_scale
        position_log[k] = positions
        if planar:
            heading_log[k] = motion.heading
            separation_log[k] = motion.separation(positions)
        if k % snapshot_every == 0 or fault_event:
            snapshot_time.append(k * dt)
            snapshots.append(accumulator.coverage.copy())
        if integrals.error == 0.0:
            controller.stop()
            time_to_cover = k * dt
        else:
            command = controller.command(positions, integrals, accumulator.coverage)
            control_log[k] = saturate(command, config.max_speed)
            control_log[k, failed | stalled] = 0.0
        mode_log[k] = controller.modes
        mode_log[k, failed] = Mode.FAILED
        mode_log[k, stalled] = Mode.STALLED
        target_log[k] = controller.targets
        last = time_to_cover is not None or k == max_steps
        if progress is not None and (k % PROGRESS_EVERY == 0 or last):
            progress(k * dt, error[k])
        if time_to_cover is not None or k == max_steps:
            break
        if dwell is not None:
            dwell.add(positions[~failed], dt)
        positions, control_log[k] = motion.step(positions, control_log[k], dt)
        accumulator.commit()
        k += 1

    if snapshot_time[-1] != k * dt:
        snapshot_time.append(k * dt)
        snapshots.append(accumulator.coverage.copy())
    rows = k + 1
    return CoverageHistory(
        time=np.arange(rows) * dt,
        error=error[:rows],
        positions=position_log[:rows],
        controls=control_log[:rows],
        modes=mode_log[:rows],
        targets=target_log[:rows],
        coverage=accumulator.coverage.copy(),
        snapshot_time=np.asarray(snapshot_time),
        snapshots=np.asarray(snapshots),
        time_to_cover=time_to_cover,
        headings=None if heading_log is None else heading_log[:rows],
        separation=None if separation_log is None else separation_log[:rows],
    )


def _stall_windows(stalls, n_vehicles):
    """Each vehicle's stall windows, a list of (start, end) pairs in s, from config.stalls."""
    windows = [[] for _ in range(n_vehicles)]
    for vehicle, start, end in stalls:
        if vehicle >= n_vehicles:
            raise DyncovInputError(
                f"stalls: vehicle {vehicle} does not exist ({n_vehicles} vehicles)"
            )
        windows[vehicle].append((start, end))
    return windows


def _stalled_at(windows, t):
    """Which vehicles are in a stall window at time t (s): start <= t < end, to within a
    picosecond of the step's time."""
    return np.array(
        [any(start - 1e-12 <= t < end - 1e-12 for start, end in own) for own in windows],
        dtype=bool,
    )
