"""How vehicles move and sense in the fleet loop: on the line (the paper's 1-D case) or on the
plane (docs/model.md §6). dyncov.run_fleet is one loop for both; these classes hold what differs.

- ``LineMotion``: q_i on [line_start, line_end]; the sensor is called as
  ``evaluate(q, domain.x, domain.z, out_rate=, out_rate_gradient=)`` (dyncov.SensorModel);
  a step is q + dt u clipped to the line.
- ``PlaneMotion``: q_i in R^2 inside a rectangle; headings psi_i follow the velocity (kept at
  rest); the sensor is called as ``evaluate(q, psi, domain.points, out_rate=, out_gradient=)``
  with out_gradient of shape (N, 2, M) (dyncov.PlanarSensorModel);
  a step goes through the collision filter (dyncov.collision), which keeps every pair at least
  d_min apart, and the least pairwise distance is recorded each step.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from dyncov._validate import finite_vector
from dyncov.collision import min_separation, pairwise_distances, safe_step
from dyncov.errors import DyncovInputError

if TYPE_CHECKING:
    from dyncov.config import ControllerConfig
    from dyncov.domain import Domain
    from dyncov.sensor import PlanarSensorModel, SensorModel
    from dyncov.surface import SurfaceDomain


def check_line_positions(initial_positions: ArrayLike, config: ControllerConfig) -> np.ndarray:
    """Initial positions on the line, as a float64 vector, or a DyncovInputError.

    Parameters
    ----------
    initial_positions : array_like, shape (n_vehicles,)
        The vehicles' positions, m: at least one, finite, on [line_start, line_end].
    config : ControllerConfig
        The controller settings (line_start, line_end).

    Returns
    -------
    ndarray, shape (n_vehicles,)
        A float64 copy of the positions, m.

    Raises
    ------
    DyncovInputError
        If the positions are not a finite 1-D vector of at least one, or one lies outside
        the line.
    """
    positions = finite_vector(initial_positions, "initial_positions").copy()
    if positions.shape[0] < 1:
        raise DyncovInputError("initial_positions: at least one vehicle is needed")
    outside = (positions < config.line_start) | (positions > config.line_end)
    if np.any(outside):
        raise DyncovInputError(
            f"initial_positions {positions[outside].tolist()} lie outside the line "
            f"[{config.line_start}, {config.line_end}] m"
        )
    return positions


class LineMotion:
    """The paper's kinematics: q_i on a segment of the line, ``|u_i| <= u_max``.

    Its class attributes are ``n_coordinates`` = 1 and ``kind`` = "line"; its
    ``initial_positions`` are the checked ones (:func:`check_line_positions`) and its
    ``heading`` is None.

    Parameters
    ----------
    config : ControllerConfig
        The controller settings (line_start, line_end).
    initial_positions : array_like, shape (n_vehicles,)
        The vehicles' positions at t = 0, m, on [line_start, line_end].
    """

    n_coordinates = 1
    kind = "line"

    def __init__(self, config: ControllerConfig, initial_positions: ArrayLike):
        self.config = config
        self.initial_positions = check_line_positions(initial_positions, config)
        self.heading = None

    def gradient_buffer(self, n_points: int) -> np.ndarray:
        """An uninitialised buffer for the rate gradients dS_i/dq_i of every vehicle.

        Parameters
        ----------
        n_points : int
            Number of domain points M.

        Returns
        -------
        ndarray, shape (n_vehicles, M)
            Uninitialised float64 buffer.
        """
        return np.empty((self.initial_positions.shape[0], n_points))

    def sense(
        self,
        sensor: SensorModel,
        positions: np.ndarray,
        domain: Domain,
        out_rate: np.ndarray,
        out_gradient: np.ndarray,
    ) -> None:
        """Write the rates S_i and their gradients at ``positions`` (``sensor.evaluate``).

        Parameters
        ----------
        sensor : SensorModel
            The sensor model on the line.
        positions : ndarray, shape (n_vehicles,)
            The vehicles' positions q_i, m.
        domain : Domain
            The domain; its points are domain.x and domain.z.
        out_rate : ndarray, shape (n_vehicles, n_points), float64
            Written: S_ij, P per s.
        out_gradient : ndarray, shape (n_vehicles, n_points), float64
            Written: dS_ij/dq_i, P per s per m.
        """
        sensor.evaluate(
            positions, domain.x, domain.z, out_rate=out_rate, out_rate_gradient=out_gradient
        )

    def separation(self, positions: np.ndarray) -> None:
        """No separation is recorded on a line: None.

        Parameters
        ----------
        positions : ndarray, shape (n_vehicles,)
            The vehicles' positions, m (not read).
        """
        return None

    def step(
        self, positions: np.ndarray, control: np.ndarray, dt: float
    ) -> tuple[np.ndarray, np.ndarray]:
        """(next positions, applied control): q + dt u kept on the line; u as commanded.

        Parameters
        ----------
        positions : ndarray, shape (n_vehicles,)
            The vehicles' positions q, m.
        control : ndarray, shape (n_vehicles,)
            The saturated commands u, m/s.
        dt : float
            The forward-Euler step, s.

        Returns
        -------
        stepped : ndarray, shape (n_vehicles,)
            q + dt u clipped to [line_start, line_end], m.
        applied : ndarray, shape (n_vehicles,)
            ``control`` itself, m/s.
        """
        cfg = self.config
        return np.clip(positions + dt * control, cfg.line_start, cfg.line_end), control


@dataclass(frozen=True)
class PlaneWorkspace:
    """Where planar vehicles may go, and how close.

    Parameters
    ----------
    bounds : tuple of 4 float, or None
        (x_min, x_max, y_min, y_max), m, with x_max > x_min and y_max >= y_min; None for the
        surface's own rectangle grown by ``margin`` on every side.
    margin : float, >= 0
        How far beyond the surface vehicles may go when ``bounds`` is None, m (a sweep that
        must give the surface's edge its whole pass overshoots it).
    collision_distance : float, >= 0
        d_min, the least distance between two vehicles, m (docs/model.md §6 default 2 m; 0
        turns collision avoidance off).
    initial_heading : float or sequence of float
        psi from the x axis towards y, rad, before a vehicle first moves: one for every
        vehicle or one per vehicle.
    """

    bounds: tuple[float, float, float, float] | None = None
    margin: float = 0.0
    collision_distance: float = 2.0
    initial_heading: float | tuple[float, ...] = 0.0

    def __post_init__(self):
        if not (np.isfinite(self.collision_distance) and self.collision_distance >= 0):
            raise DyncovInputError(
                f"collision_distance = {self.collision_distance!r}: must be >= 0 m"
            )
        if not (np.isfinite(self.margin) and self.margin >= 0):
            raise DyncovInputError(f"margin = {self.margin!r}: must be >= 0 m")
        if self.bounds is not None:
            bounds = np.asarray(self.bounds, dtype=np.float64)
            if (
                bounds.shape != (4,)
                or not np.all(np.isfinite(bounds))
                or bounds[1] <= bounds[0]
                or bounds[3] < bounds[2]
            ):
                raise DyncovInputError(
                    f"bounds = {self.bounds!r}: must be (x_min, x_max, y_min, y_max) m with "
                    "x_max > x_min and y_max >= y_min"
                )


class PlaneMotion:
    """Planar kinematics: q_i in R^2, ||u_i|| <= u_max, headings from velocities, d_min kept.

    Its class attributes are ``n_coordinates`` = 2 and ``kind`` = "plane"; it holds the
    checked ``initial_positions``, the rectangle ``bounds`` (x_min, x_max, y_min, y_max) in
    m, and the current ``heading`` (rad) of every vehicle.

    Parameters
    ----------
    config : ControllerConfig
        The controller settings (max_speed).
    initial_positions : array_like, shape (n_vehicles, 2)
        The vehicles' positions at t = 0, m: finite, inside the workspace and pairwise at
        least collision_distance apart.
    domain : SurfaceDomain
        The surface; its rectangle grown by ``workspace.margin`` bounds the vehicles when
        ``workspace.bounds`` is None.
    workspace : PlaneWorkspace
        Where the vehicles may go, how close, and their initial headings.
    """

    n_coordinates = 2
    kind = "plane"

    def __init__(
        self,
        config: ControllerConfig,
        initial_positions: ArrayLike,
        domain: SurfaceDomain,
        workspace: PlaneWorkspace,
    ):
        self.config = config
        self.workspace = workspace
        if workspace.bounds is None:
            x_min, x_max, y_min, y_max = domain.bounds
            grow = workspace.margin
            self.bounds = (x_min - grow, x_max + grow, y_min - grow, y_max + grow)
        else:
            self.bounds = tuple(float(b) for b in workspace.bounds)
        positions = np.array(initial_positions, dtype=np.float64)
        if positions.ndim != 2 or positions.shape[1] != 2 or positions.shape[0] < 1:
            raise DyncovInputError(
                f"initial_positions must have shape (n_vehicles, 2) on the plane, "
                f"got {positions.shape}"
            )
        if not np.all(np.isfinite(positions)):
            raise DyncovInputError("initial_positions contains NaN or infinite values")
        x_min, x_max, y_min, y_max = self.bounds
        outside = (
            (positions[:, 0] < x_min)
            | (positions[:, 0] > x_max)
            | (positions[:, 1] < y_min)
            | (positions[:, 1] > y_max)
        )
        if np.any(outside):
            raise DyncovInputError(
                f"initial_positions {positions[outside].tolist()} lie outside the workspace "
                f"x in [{x_min}, {x_max}], y in [{y_min}, {y_max}] m"
            )
        d_min = workspace.collision_distance
        if positions.shape[0] > 1 and d_min > 0:
            close = np.argwhere(np.triu(pairwise_distances(positions) < d_min, 1))
            if close.size:
                i, j = close[0]
                raise DyncovInputError(
                    f"initial_positions: vehicles {i} and {j} start closer than "
                    f"collision_distance = {d_min} m"
                )
        heading = np.broadcast_to(
            np.asarray(workspace.initial_heading, dtype=np.float64), positions.shape[:1]
        )
        if not np.all(np.isfinite(heading)):
            raise DyncovInputError("initial_heading contains NaN or infinite values")
        self.initial_positions = positions
        self.heading = heading.copy()

    def gradient_buffer(self, n_points: int) -> np.ndarray:
        """An uninitialised buffer for the rate gradients dR_i/dq_i of every vehicle.

        Parameters
        ----------
        n_points : int
            Number of grid points M.

        Returns
        -------
        ndarray, shape (n_vehicles, 2, M)
            Uninitialised float64 buffer.
        """
        return np.empty((self.initial_positions.shape[0], 2, n_points))

    def sense(
        self,
        sensor: PlanarSensorModel,
        positions: np.ndarray,
        domain: SurfaceDomain,
        out_rate: np.ndarray,
        out_gradient: np.ndarray,
    ) -> None:
        """Write the rates R_i and their gradients at ``positions`` and the current headings.

        Parameters
        ----------
        sensor : PlanarSensorModel
            The sensor model on the plane.
        positions : ndarray, shape (n_vehicles, 2)
            The vehicles' positions q_i, m.
        domain : SurfaceDomain
            The surface; its points are domain.points.
        out_rate : ndarray, shape (n_vehicles, M), float64
            Written: R_ij, P per s.
        out_gradient : ndarray, shape (n_vehicles, 2, M), float64
            Written: dR_ij/dq_x and dR_ij/dq_y, P per s per m.
        """
        sensor.evaluate(
            positions, self.heading, domain.points, out_rate=out_rate, out_gradient=out_gradient
        )

    def separation(self, positions: np.ndarray) -> float:
        """The least pairwise distance of the fleet, m (inf for one vehicle).

        Parameters
        ----------
        positions : ndarray, shape (n_vehicles, 2)
            The vehicles' positions, m.

        Returns
        -------
        float
            min over i != j of ||q_i - q_j||, m.
        """
        return min_separation(positions)

    def step(
        self, positions: np.ndarray, control: np.ndarray, dt: float
    ) -> tuple[np.ndarray, np.ndarray]:
        """(next positions, applied velocity) through the collision filter; headings follow.

        A vehicle that moves takes the direction of its applied velocity as its heading; one
        that does not keeps its heading.

        Parameters
        ----------
        positions : ndarray, shape (n_vehicles, 2)
            The vehicles' positions q, m.
        control : ndarray, shape (n_vehicles, 2)
            The saturated commands u, m/s.
        dt : float
            The forward-Euler step, s.

        Returns
        -------
        stepped : ndarray, shape (n_vehicles, 2)
            The new positions q', m (dyncov.collision.safe_step).
        applied : ndarray, shape (n_vehicles, 2)
            The applied velocities (q' - q) / dt, m/s.
        """
        stepped, applied = safe_step(
            positions,
            control,
            dt,
            self.workspace.collision_distance,
            self.bounds,
            self.config.max_speed,
        )
        moving = np.hypot(applied[:, 0], applied[:, 1]) > 0
        self.heading[moving] = np.arctan2(applied[moving, 1], applied[moving, 0])
        return stepped, applied


def saturate(control: ArrayLike, max_speed: float | None) -> np.ndarray:
    """Limit each command to ``|u_i| <= max_speed`` (m/s); None leaves it unsaturated.

    On a line (shape (n_vehicles,)) each command is clipped; on the plane (shape
    (n_vehicles, 2)) a command faster than max_speed is scaled down along its own direction.
    Either way u_i keeps its direction, so the descent argument of the nominal law holds
    (u_i . g_i keeps its sign).

    Parameters
    ----------
    control : array_like, shape (n_vehicles,) or (n_vehicles, 2)
        The commands u_i, m/s.
    max_speed : float or None
        The speed limit u_max, m/s; None leaves the commands unsaturated.

    Returns
    -------
    ndarray, shaped as ``control``
        The saturated commands, float64, m/s.
    """
    control = np.asarray(control, dtype=np.float64)
    if max_speed is None:
        return control
    if control.ndim == 1:
        return np.clip(control, -max_speed, max_speed)
    speed = np.hypot(control[:, 0], control[:, 1])
    scale = np.where(speed > max_speed, max_speed / np.maximum(speed, 1e-300), 1.0)
    return control * scale[:, None]
