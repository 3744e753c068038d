"""Imaging in the loop: a coverage sensor that knows the seabed only from its own soundings.

``ImagingSensor`` implements dyncov.SensorModel. Every ``ping_every`` evaluations (steps) each
vehicle pings the true seabed (signal, beam or baseband level, see sonarsim.ping.chain); the
triplets' soundings are gridded into a profile (median per cell), and the seabed elevation
the controller works with is that profile, interpolated onto the domain's x (the prior
elevation where no sounding has arrived yet). Coverage is then credited as BP^2 on the
*estimated* seabed: where the triplets say the seabed is, weighted by the beam pattern. The
true seabed (the domain's z passed in by dyncov) is never used for coverage.

Crediting is conservative (``depth_margin``): each point is credited the least rate over its
plausible depths z_est +- delta (the least of the two ends), with delta from the profile's
soundings (``profile.depth_uncertainty``: the cell's spread, its median's distance from the
line at a kink, at least ``depth_margin``). A pass delivers a dose about proportional to the
range, so an estimate delta too deep or too shallow over-credits by ~delta / range; the lesser
of the two ends cannot, where the truth lies within delta.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from sonarsim._kernels.beam_pattern import (
    beam_coverage_rate,
    least_beam_coverage_rate,
    least_coverage_rate_table,
)
from sonarsim.coverage.beam_pattern import checked_sensor_arguments
from sonarsim.errors import SonarsimInputError
from sonarsim.ping.chain import ping
from sonarsim.products.profile import DEPTH_MARGIN, depth_uncertainty, grid_profile
from sonarsim.products.range_image import ImageGrid, Mosaic, scan_convert

if TYPE_CHECKING:
    from sonarsim.acoustics.array import LineArray
    from sonarsim.ping.chain import PingConfig


class ImagingSensor:
    """Beam-pattern coverage on a seabed estimated from the fleet's own pings.

    Its attribute ``estimate_version`` (int) is incremented at every round of pings (the
    estimate changed).

    Parameters
    ----------
    scatterers : tuple of array_like
        (x, z, reflectivity), the true seabed (the world the sonar sees); x and z in m.
    array : LineArray
        The vehicles' array.
    ping_config : PingConfig
        How each ping is simulated and processed.
    line_height : float
        z of the vehicles' line, m.
    ping_every : int
        Steps (evaluations) between pings.
    cell_edges : array_like
        The profile's cell edges, m.
    prior_elevation : float
        The seabed the controller assumes before any sounding, m.
    rng : numpy.random.Generator
        Draws the sensor noise.
    mosaic_grid : ImageGrid or None
        Where to blend each ping's range image, world coordinates, m (None: no mosaic).
    local_grid : ImageGrid or None
        The vehicle-frame grid each ping's range image is scan-converted on, m.
    store_envelopes : bool
        Keep every ping's beam envelopes (float32; large). Default False.
    steering_angle : float
        Theta of the coverage beam, rad (as BeamPatternSensor). Default 0.
    depth_margin : float or None
        The least depth uncertainty credited against, m (default DEPTH_MARGIN, 0.02 m; None:
        credit on the estimate alone, not conservatively).
    """

    def __init__(
        self,
        scatterers: tuple[ArrayLike, ArrayLike, ArrayLike],
        *,
        array: LineArray,
        ping_config: PingConfig,
        line_height: float,
        ping_every: int,
        cell_edges: ArrayLike,
        prior_elevation: float,
        rng: np.random.Generator,
        mosaic_grid: ImageGrid | None = None,
        local_grid: ImageGrid | None = None,
        store_envelopes: bool = False,
        steering_angle: float = 0.0,
        depth_margin: float | None = DEPTH_MARGIN,
    ):
        self.scatterers = scatterers
        self.steering_angle = float(steering_angle)
        self.estimate_version = 0
        self.array = array
        self.ping_config = ping_config
        self.line_height = float(line_height)
        self.ping_every = int(ping_every)
        self.cell_edges = np.asarray(cell_edges, dtype=np.float64)
        self.prior_elevation = float(prior_elevation)
        self.rng = rng
        self.peak_rate = float(array.n_elements) ** 2
        self.mosaic = Mosaic(mosaic_grid) if mosaic_grid is not None else None
        self.local_grid = local_grid
        self.calls = 0
        self.sounding_x, self.sounding_z = [], []
        self.ping_range, self.ping_strength = [], []
        self.envelopes = [] if store_envelopes else None
        self.envelope_ranges = None
        self.ping_step, self.ping_vehicle, self.ping_position = [], [], []
        self.estimate = None
        self._model = None
        self.depth_margin = None if depth_margin is None else float(depth_margin)

    def _ping_all(self, vehicle_x, point_x):
        for i, q in enumerate(vehicle_x):
            result = ping(
                self.scatterers,
                float(q),
                self.line_height,
                config=self.ping_config,
                array=self.array,
                rng=self.rng,
            )
            x, z = result.soundings()
            self.ping_range.append(np.where(result.triplets.valid, result.triplets.range, np.nan))
            self.ping_strength.append(result.triplets.strength)
            if self.envelopes is not None:
                self.envelopes.append(result.envelopes.astype(np.float32))
                self.envelope_ranges = result.ranges()
            self.sounding_x.append(x)
            self.sounding_z.append(z)
            self.ping_step.append(self.calls)
            self.ping_vehicle.append(i)
            self.ping_position.append(float(q))
            if self.mosaic is not None:
                image, weight = scan_convert(
                    result.envelopes,
                    angles=self.ping_config.angles,
                    ranges=result.ranges(),
                    grid=self.local_grid,
                )
                self.mosaic.add(
                    image,
                    weight,
                    local_grid=self.local_grid,
                    vehicle_x=float(q),
                    vehicle_z=self.line_height,
                )
        self.estimate = grid_profile(
            np.concatenate(self.sounding_x), np.concatenate(self.sounding_z), edges=self.cell_edges
        )
        bound = None
        if self.depth_margin is not None:
            bound = depth_uncertainty(self.estimate, point_x, floor=self.depth_margin)
        self._set_estimate(self.estimate.elevation_at(point_x, self.prior_elevation), bound)
        self.estimate_version += 1

    def _set_estimate(self, z, depth_bound):
        """The seabed rates are credited on: ``z`` (m, on the domain's points) and, with
        conservative crediting, the ends of its plausible band z +- ``depth_bound`` (m), set
        once per estimate as a new EstimateModel. None of it may reach the vehicles' line (a
        wild sounding must not break BP^2)."""
        ceiling = self.line_height - 0.5
        estimated_z = np.minimum(z, ceiling)
        band = None
        if depth_bound is not None:
            band = (
                np.minimum(estimated_z - depth_bound, ceiling),
                np.minimum(estimated_z + depth_bound, ceiling),
            )
        self._model = EstimateModel(self, estimated_z, band)

    def evaluate(
        self,
        vehicle_x: ArrayLike,
        point_x: ArrayLike,
        point_z: ArrayLike,
        *,
        out_rate: np.ndarray,
        out_rate_gradient: np.ndarray,
    ) -> None:
        """dyncov.SensorModel.evaluate on the estimated seabed.

        Every ``ping_every`` calls each vehicle pings first and the estimate is updated.

        Parameters
        ----------
        vehicle_x : array_like, shape (n_vehicles,)
            Positions on the vehicles' line, m.
        point_x : array_like, shape (n_points,)
            x of the domain points, m.
        point_z : array_like, shape (n_points,)
            z of the domain points, m (the true seabed: checked, then not used).
        out_rate : ndarray, shape (n_vehicles, n_points)
            float64, written: S_ij, 1/s.
        out_rate_gradient : ndarray, shape (n_vehicles, n_points)
            float64, written: dS_ij/dx_i, 1/s/m.
        """
        vehicle_x, point_x, _ = checked_sensor_arguments(
            vehicle_x, point_x, point_z, out_rate, out_rate_gradient
        )
        if self.calls % self.ping_every == 0:
            self._ping_all(vehicle_x, point_x)
        self.calls += 1
        self._rates_on_estimate(vehicle_x, point_x, out_rate, out_rate_gradient)

    def coverage_model(self) -> EstimateModel | None:
        """The EstimateModel of the current estimate.

        A side-effect-free SensorModel (no pings, no counting) that a controller may query for
        planning, e.g. dyncov.laws.front's pass-dose table; the same object until the estimate
        changes.

        Returns
        -------
        EstimateModel or None
            The current estimate's model (None before the first ping).
        """
        return self._model

    def _rates_on_estimate(self, vehicle_x, point_x, out_rate, out_rate_gradient):
        """The rates on the estimate; the arguments were checked (checked_sensor_arguments)."""
        if self._model is None:
            raise SonarsimInputError("the imaging sensor has no estimate before its first ping")
        self._model.rates(vehicle_x, point_x, out_rate, out_rate_gradient)

    def soundings(self) -> tuple[np.ndarray, np.ndarray]:
        """All soundings so far, (x*, z*) in m, NaN for invalid detections.

        Returns
        -------
        x : ndarray
            x* of every ping's beams, ping after ping, m.
        z : ndarray
            z* of every ping's beams, ping after ping, m.
        """
        if not self.sounding_x:
            return np.empty(0), np.empty(0)
        return np.concatenate(self.sounding_x), np.concatenate(self.sounding_z)


def vehicle_frame_grid(ping_config: PingConfig, resolution: float) -> ImageGrid:
    """The vehicle-frame ImageGrid that holds a ping's whole fan, m."""
    reach = ping_config.max_range
    half_angle = max(abs(a) for a in ping_config.angles_deg[:2])
    half_width = reach * math.sin(math.radians(half_angle)) + resolution
    return ImageGrid.covering(
        (-half_width, half_width),
        (-reach - resolution, -ping_config.min_range * math.cos(math.radians(half_angle))),
        resolution,
    )


class EstimateModel:
    """BP^2 rates on one seabed estimate of an ImagingSensor, without pinging.

    With conservative crediting each point is credited the lesser of the two ends' rates of
    ``band``. ``rate_table`` keeps its last table: the fleet loop's re-crediting and the front
    law's pass-dose table ask for the same one per estimate.

    Parameters
    ----------
    sensor : ImagingSensor
        The sensor whose estimate this is (its array, line height and steering angle).
    estimated_z : ndarray, shape (n_points,)
        The estimated seabed on the domain's points, m.
    band : tuple of ndarray or None
        (deeper, shallower), shape (n_points,) each, m: the ends of the plausible depths,
        with conservative crediting; None: credit on ``estimated_z`` alone.
    """

    def __init__(
        self,
        sensor: ImagingSensor,
        estimated_z: np.ndarray,
        band: tuple[np.ndarray, np.ndarray] | None,
    ):
        self.peak_rate = sensor.peak_rate
        self.estimated_z = estimated_z
        self.band = band
        self._line_height = sensor.line_height
        self._pattern = (
            math.sin(sensor.steering_angle),
            sensor.array.half_phase,
            sensor.array.n_elements,
        )
        self._table = None

    def evaluate(
        self,
        vehicle_x: ArrayLike,
        point_x: ArrayLike,
        point_z: ArrayLike,
        *,
        out_rate: np.ndarray,
        out_rate_gradient: np.ndarray,
    ) -> None:
        """dyncov.SensorModel.evaluate on this estimate (``point_z`` is checked, not used).

        Parameters
        ----------
        vehicle_x : array_like, shape (n_vehicles,)
            Positions on the vehicles' line, m.
        point_x : array_like, shape (n_points,)
            x of the domain points, m.
        point_z : array_like, shape (n_points,)
            z of the domain points, m (checked, not used).
        out_rate : ndarray, shape (n_vehicles, n_points)
            float64, written: S_ij, 1/s.
        out_rate_gradient : ndarray, shape (n_vehicles, n_points)
            float64, written: dS_ij/dx_i, 1/s/m.
        """
        vehicle_x, point_x, _ = checked_sensor_arguments(
            vehicle_x, point_x, point_z, out_rate, out_rate_gradient
        )
        self.rates(vehicle_x, point_x, out_rate, out_rate_gradient)

    def rate_table(
        self, point_x: ArrayLike, point_z: ArrayLike, positions: ArrayLike
    ) -> np.ndarray:
        """dyncov.dose.line.rate_table on this estimate.

        The rates of ``evaluate``, without gradients, in one kernel pass, read-only, computed
        once per grid.

        Parameters
        ----------
        point_x : array_like, shape (n_points,)
            x of the domain points, m (those of the estimate).
        point_z : array_like, shape (n_points,)
            z of the domain points, m (not used: the estimate stands for them).
        positions : array_like, shape (n_positions,)
            Vehicle positions on the line, m.

        Returns
        -------
        ndarray, shape (n_positions, n_points)
            The rate at each point from a vehicle at each position, 1/s (read-only).
        """
        if self._table is not None:
            last_x, last_positions, table = self._table
            if np.array_equal(last_x, point_x) and np.array_equal(last_positions, positions):
                return table
        point_x = np.ascontiguousarray(point_x, dtype=np.float64)
        positions = np.ascontiguousarray(positions, dtype=np.float64)
        self._check_points(point_x)
        deeper, shallower = self.band or (self.estimated_z, self.estimated_z)
        table = np.empty((positions.shape[0], point_x.shape[0]))
        least_coverage_rate_table(
            positions, self._line_height, point_x, deeper, shallower, *self._pattern, table
        )
        table.setflags(write=False)
        self._table = (point_x.copy(), positions.copy(), table)
        return table

    def _check_points(self, point_x):
        if point_x.shape != self.estimated_z.shape:
            raise SonarsimInputError(
                f"point_x has shape {point_x.shape}; the estimate is on "
                f"{self.estimated_z.shape} points"
            )

    def rates(
        self,
        vehicle_x: np.ndarray,
        point_x: np.ndarray,
        out_rate: np.ndarray,
        out_rate_gradient: np.ndarray,
    ) -> None:
        """The rates; the arguments were checked (checked_sensor_arguments).

        Parameters
        ----------
        vehicle_x : ndarray, shape (n_vehicles,)
            Positions on the vehicles' line, m, contiguous float64.
        point_x : ndarray, shape (n_points,)
            x of the domain points, m, contiguous float64 (those of the estimate).
        out_rate : ndarray, shape (n_vehicles, n_points)
            float64, written: S_ij, 1/s.
        out_rate_gradient : ndarray, shape (n_vehicles, n_points)
            float64, written: dS_ij/dx_i, 1/s/m.
        """
        self._check_points(point_x)
        heights = np.full(vehicle_x.shape[0], self._line_height)
        if self.band is None:
            beam_coverage_rate(
                vehicle_x, heights, point_x, self.estimated_z, *self._pattern,
                out_rate, out_rate_gradient,
            )  # fmt: skip
            return
        # the least rate over the plausible depths [z - delta, z + delta]: for a vehicle at a
        # given offset the arrival angle is monotonic in z, and BP^2 is unimodal over the main
        # lobe, so the least lies at one of the two ends
        deeper, shallower = self.band
        least_beam_coverage_rate(
            vehicle_x, heights, point_x, deeper, shallower, *self._pattern,
            out_rate, out_rate_gradient,
        )  # fmt: skip
