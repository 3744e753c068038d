"""How vehicles move and sense in the fleet loop: on the line (the paper's 1-D case) or on the
plane (MODEL.md §6). dyncov.run_fleet is one loop for both; these classes hold what differs.

- ``LineMotion``: q_i on [line_start, line_end]; the sensor is called as
  ``evaluate(q, domain.x, domain.z, out_rate=, out_rate_gradient=)`` (dyncov.SensorModel);
  a step is q + dt u clipped to the line.
- ``PlaneMotion``: q_i in R^2 inside a rectangle; headings psi_i follow the velocity (kept at
  rest); the sensor is called as ``evaluate(q, psi, domain.points, out_rate=, out_gradient=)``
  with out_gradient of shape (N, 2, M) (dyncov.PlanarSensorModel);
  a step goes through the collision filter (dyncov.collision), which keeps every pair at least
  d_min apart, and the least pairwise distance is recorded each step.
"""

from dataclasses import dataclass

import numpy as np

from dyncov._validate import finite_vector
from dyncov.collision import min_separation, pairwise_distances, safe_step
from dyncov.errors import DyncovInputError


def check_line_positions(initial_positions, config):
    """Initial positions on the line, as a float64 vector, or a DyncovInputError."""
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
    """The paper's kinematics: q_i on a segment of the line, |u_i| <= u_max."""

    n_coordinates = 1
    kind = "line"

    def __init__(self, config, initial_positions):
        self.config = config
        self.initial_positions = check_line_positions(initial_positions, config)
        self.heading = None

    def gradient_buffer(self, n_points):
        return np.empty((self.initial_positions.shape[0], n_points))

    def sense(self, sensor, positions, domain, out_rate, out_gradient):
        sensor.evaluate(
            positions, domain.x, domain.z, out_rate=out_rate, out_rate_gradient=out_gradient
        )

    def separation(self, positions):
        return None

    def step(self, positions, control, dt):
        """(next positions, applied control): q + dt u kept on the line; u as commanded."""
        cfg = self.config
        return np.clip(positions + dt * control, cfg.line_start, cfg.line_end), control


@dataclass(frozen=True)
class PlaneWorkspace:
    """Where planar vehicles may go, and how close.

    Parameters
    ----------
    bounds : (x_min, x_max, y_min, y_max), m, or None for the surface's own rectangle grown
        by ``margin`` on every side
    margin : float, >= 0, m: how far beyond the surface vehicles may go when ``bounds`` is
        None (a sweep that must give the surface's edge its whole pass overshoots it)
    collision_distance : float, >= 0, m: d_min, the least distance between two vehicles
        (MODEL.md §6 default 2 m; 0 turns collision avoidance off)
    initial_heading : float or sequence of float, rad, psi from the x axis towards y, before
        a vehicle first moves
    """

    bounds: tuple | None = None
    margin: float = 0.0
    collision_distance: float = 2.0
    initial_heading: float | tuple = 0.0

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
    """Planar kinematics: q_i in R^2, ||u_i|| <= u_max, headings from velocities, d_min kept."""

    n_coordinates = 2
    kind = "plane"

    def __init__(self, config, initial_positions, domain, workspace):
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

    def gradient_buffer(self, n_points):
        return np.empty((self.initial_positions.shape[0], 2, n_points))

    def sense(self, sensor, positions, domain, out_rate, out_gradient):
        sensor.evaluate(
            positions, self.heading, domain.points, out_rate=out_rate, out_gradient=out_gradient
        )

    def separation(self, positions):
        return min_separation(positions)

    def step(self, positions, control, dt):
        """(next positions, applied velocity) through the collision filter; headings follow."""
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


def saturate(control, max_speed):
    """Limit each command to |u_i| <= max_speed (m/s); None leaves it unsaturated.

    On a line (shape (n_vehicles,)) each command is clipped; on the plane (shape
    (n_vehicles, 2)) a command faster than max_speed is scaled down along its own direction.
    Either way u_i keeps its direction, so the descent argument of the nominal law holds
    (u_i . g_i keeps its sign).
    """
    control = np.asarray(control, dtype=np.float64)
    if max_speed is None:
        return control
    if control.ndim == 1:
        return np.clip(control, -max_speed, max_speed)
    speed = np.hypot(control[:, 0], control[:, 1])
    scale = np.where(speed > max_speed, max_speed / np.maximum(speed, 1e-300), 1.0)
    return control * scale[:, None]
