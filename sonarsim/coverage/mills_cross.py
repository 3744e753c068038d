"""The planar vehicle's sensor for coverage: a Mills cross (docs/model.md §6).

The paper's 40-element array receives across track and a line projector transmits along
track, so one ping insonifies a thin across-track strip and the receive beams resolve it:
the coverage rate of vehicle i at seabed point p is

    R_i(p) = BP_rx(beta)^2 * (BP_tx(alpha) / N_tx)^2,   |beta| <= beta_max (the swath),

beta the arrival angle from the receive array's broadside plane (across track), alpha the
angle from the across-track vertical plane (along track), each pattern by eq. 3. Under the
track, across it (alpha = 0), R is the 1-D rate BP_rx^2; along it (beta = 0) with N_tx = N_rx
at the same pitch, BP_tx^2. Kernel: sonarsim/_kernels/mills_cross.py.

A windowed sensor (``window_nulls = k``) keeps R only in the cross of the two main lobes, k
nulls wide each: |sin alpha| <= k lambda / (N_tx d_tx) (across track, to the swath's edge) or
|sin beta - sin theta| <= k lambda / (N_rx d_rx) (along track, to |alpha| <= beta_max). It
drops sidelobe products only, so its coverage is never above the full model's (a mission it
covers is covered); with k = 1, over a flat seabed 25 m down, it keeps 97.7 % of the dose the
full model gives a 100 m square centred under the vehicle (tested), in about 9 500 of that
square's 160 801 points at 0.25 m cells. (The full model has no along-track limit or
transmission loss, so on larger squares its far sidelobes add more: the kept share falls.)
``footprints`` evaluates it there only (sonarsim/_kernels/mills_cross_footprint.py), which is
what makes large surveys affordable: the fleet loop then steps coverage on the footprints
(dyncov.coverage.Footprints) instead of on every point.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from dyncov.coverage import Footprints
from sonarsim._kernels.mills_cross import (
    Arrays,
    mills_cross_dose,
    mills_cross_load,
    mills_cross_rate,
)
from sonarsim._kernels.mills_cross_footprint import (
    band_rectangles,
    footprint_counts,
    footprint_fill,
)
from sonarsim.acoustics.array import LineArray
from sonarsim.checks import writeable_output
from sonarsim.errors import SonarsimInputError

if TYPE_CHECKING:
    from dyncov.surface import SurfaceDomain

PROGRESS_BLOCKS = 50
"""Blocks of points of track_coverage when it reports progress."""


class MillsCrossSensor:
    """Coverage rate R of a Mills-cross vehicle on the plane z = line_height.

    Units: R in 1/s like the 1-D sensor (coverage.beam_pattern.BeamPatternSensor); its peak
    is N_rx^2, on the beam axis of both arrays.

    Parameters
    ----------
    line_height : float
        z of the vehicles' plane, m.
    receive : LineArray or None
        The receive array, across track (default: the paper's 40 elements at lambda/2).
    transmit : LineArray or None
        The projector, along track (default: 40 elements at lambda/2).
    swath_deg : float
        beta_max, deg, in (0, 90]: no coverage beyond the fan's edge. Default 60 deg.
    steering_angle_deg : float
        The receive beam's steering theta, deg (0, the default: broadside).
    window_nulls : int or None
        An int >= 1: keep R within this many nulls of each main lobe (the cross of the
        module docstring); None (the default): the full pattern everywhere in the swath.
    """

    def __init__(
        self,
        *,
        line_height: float,
        receive: LineArray | None = None,
        transmit: LineArray | None = None,
        swath_deg: float = 60.0,
        steering_angle_deg: float = 0.0,
        window_nulls: int | None = None,
    ):
        receive = LineArray() if receive is None else receive
        transmit = LineArray() if transmit is None else transmit
        for name, array in (("receive", receive), ("transmit", transmit)):
            if not isinstance(array, LineArray):
                raise SonarsimInputError(f"{name} must be a LineArray, got {type(array).__name__}")
        if not math.isfinite(line_height):
            raise SonarsimInputError(f"line_height = {line_height!r}: must be finite (m)")
        if not (math.isfinite(swath_deg) and 0.0 < swath_deg <= 90.0):
            raise SonarsimInputError(f"swath_deg = {swath_deg!r}: must be in (0, 90] degrees")
        if not (math.isfinite(steering_angle_deg) and abs(steering_angle_deg) < 90.0):
            raise SonarsimInputError(
                f"steering_angle_deg = {steering_angle_deg!r}: must be in (-90, 90) degrees"
            )
        if window_nulls is not None and (
            isinstance(window_nulls, bool) or not isinstance(window_nulls, int) or window_nulls < 1
        ):
            raise SonarsimInputError(
                f"window_nulls = {window_nulls!r}: must be an integer >= 1, or None (no window)"
            )
        self.window_nulls = window_nulls
        self.receive = receive
        self.transmit = transmit
        self.line_height = float(line_height)
        self.swath = math.radians(swath_deg)
        self.steering_angle = math.radians(steering_angle_deg)
        self.peak_rate = float(receive.n_elements) ** 2

    @property
    def windowed(self) -> bool:
        """Whether R is kept only in the main lobes' cross (then ``footprints`` applies)."""
        return self.window_nulls is not None

    def full_model(self) -> MillsCrossSensor:
        """The same sensor without a window: the physics the window approximates from below.

        Returns
        -------
        MillsCrossSensor
            This sensor's arrays, plane, swath and steering, with ``window_nulls`` None.
        """
        return MillsCrossSensor(
            line_height=self.line_height,
            receive=self.receive,
            transmit=self.transmit,
            swath_deg=math.degrees(self.swath),
            steering_angle_deg=math.degrees(self.steering_angle),
        )

    def footprints(
        self, vehicle_xy: ArrayLike, heading: ArrayLike, domain: SurfaceDomain
    ) -> Footprints:
        """R and dR/dq at the grid points of each vehicle's window (a windowed sensor only).

        Parameters
        ----------
        vehicle_xy : array_like, shape (N, 2)
            (x, y) of the vehicles, m.
        heading : array_like, shape (N,)
            Their headings psi, rad.
        domain : dyncov.SurfaceDomain
            The seabed grid, m, below the plane.

        Returns
        -------
        dyncov.coverage.Footprints
            Vehicle i's points are ``index[offsets[i]:offsets[i + 1]]`` (row-major grid
            indices), with their rate (1/s) and gradient (2, nnz) (1/s/m).
        """
        if not self.windowed:
            raise SonarsimInputError("footprints: only a windowed sensor (window_nulls set)")
        vehicle_xy = _finite("vehicle_xy", vehicle_xy, (None, 2))
        heading = _finite("heading", heading, (vehicle_xy.shape[0],))
        self._check_below(float(domain.z.max()))
        arrays = self._arrays()
        deepest = self.line_height - float(domain.z.min())
        rectangles = band_rectangles(arrays, deepest)
        grid = (domain.x, domain.y, domain.z)
        counts = np.empty(vehicle_xy.shape[0], dtype=np.int64)
        footprint_counts(vehicle_xy, heading, self.line_height, *grid, arrays, rectangles, counts)
        offsets = np.zeros(vehicle_xy.shape[0] + 1, dtype=np.int64)
        np.cumsum(counts, out=offsets[1:])
        total = int(offsets[-1])
        index = np.empty(total, dtype=np.int64)
        rate = np.empty(total)
        gradient = np.empty((2, total))
        footprint_fill(
            vehicle_xy,
            heading,
            self.line_height,
            *grid,
            arrays,
            rectangles,
            offsets,
            index,
            rate,
            gradient,
        )
        return Footprints(offsets, index, rate, gradient)

    def evaluate(
        self,
        vehicle_xy: ArrayLike,
        heading: ArrayLike,
        point_xyz: ArrayLike,
        *,
        out_rate: np.ndarray,
        out_gradient: np.ndarray,
    ) -> None:
        """Write R_ij and its gradient with respect to vehicle i's position (heading held).

        Parameters
        ----------
        vehicle_xy : array_like, shape (N, 2)
            (x, y) of the vehicles, m.
        heading : array_like, shape (N,)
            Their headings psi, rad, from the x axis towards y.
        point_xyz : array_like, shape (M, 3)
            Seabed points below the plane, m.
        out_rate : ndarray, shape (N, M)
            float64, written: R, 1/s.
        out_gradient : ndarray, shape (N, 2, M)
            float64, written: dR/dq_x, dR/dq_y, 1/s/m (the layout dyncov's coverage step
            reads: each component contiguous over points).
        """
        vehicle_xy = _finite("vehicle_xy", vehicle_xy, (None, 2))
        heading = _finite("heading", heading, (vehicle_xy.shape[0],))
        point_xyz = self._points(point_xyz)
        shape = (vehicle_xy.shape[0], point_xyz.shape[0])
        writeable_output("out_rate", out_rate, shape)
        writeable_output("out_gradient", out_gradient, (shape[0], 2, shape[1]))
        mills_cross_rate(
            vehicle_xy,
            heading,
            self.line_height,
            point_xyz,
            self._arrays(),
            out_rate,
            out_gradient,
        )

    def weighted_load(
        self, vehicle_xy: ArrayLike, headings: ArrayLike, point_xyz: ArrayLike, weight: ArrayLike
    ) -> np.ndarray:
        """sum_j weight_j R(q_i, psi_k; p_j) for every position q_i and every heading psi_k,
        without storing R (one parallel kernel; the load of a dual in dyncov.dose.plane).

        Parameters
        ----------
        vehicle_xy : array_like, shape (N, 2)
            Positions q_i, m.
        headings : array_like, shape (K,)
            Headings psi_k, rad, each tried at every position.
        point_xyz : array_like, shape (M, 3)
            Seabed points below the plane, m.
        weight : array_like, shape (M,)
            A finite weight per point (points of weight 0 are skipped).

        Returns
        -------
        ndarray, shape (N, K)
            The weighted sums, in the units of the weight times 1/s.
        """
        vehicle_xy = _finite("vehicle_xy", vehicle_xy, (None, 2))
        headings = _finite("headings", headings, (None,))
        point_xyz = self._points(point_xyz)
        weight = _finite("weight", weight, (point_xyz.shape[0],))
        out = np.empty((vehicle_xy.shape[0], headings.shape[0]))
        mills_cross_load(
            vehicle_xy, headings, self.line_height, point_xyz, weight, self._arrays(), out
        )
        return out

    def rate(
        self, vehicle_xy: ArrayLike, heading: ArrayLike, point_xyz: ArrayLike
    ) -> tuple[np.ndarray, np.ndarray]:
        """(R, dR/dq) as new arrays, shapes (N, M) and (N, 2, M); see evaluate.

        Parameters
        ----------
        vehicle_xy : array_like, shape (N, 2)
            (x, y) of the vehicles, m.
        heading : array_like, shape (N,)
            Their headings psi, rad, from the x axis towards y.
        point_xyz : array_like, shape (M, 3)
            Seabed points below the plane, m.

        Returns
        -------
        rate : ndarray, shape (N, M)
            R, 1/s.
        gradient : ndarray, shape (N, 2, M)
            dR/dq_x, dR/dq_y, 1/s/m.
        """
        n = np.shape(vehicle_xy)[0] if np.ndim(vehicle_xy) == 2 else 0
        m = np.shape(point_xyz)[0] if np.ndim(point_xyz) == 2 else 0
        out_rate = np.empty((n, m))
        out_gradient = np.empty((n, 2, m))
        self.evaluate(vehicle_xy, heading, point_xyz, out_rate=out_rate, out_gradient=out_gradient)
        return out_rate, out_gradient

    def track_coverage(
        self,
        track_xy: ArrayLike,
        track_heading: ArrayLike,
        time_step: float,
        point_xyz: ArrayLike,
        *,
        progress: Callable[[int, int], object] | None = None,
    ) -> np.ndarray:
        """P at the points after recorded tracks.

        dt times the sum over steps k and vehicles i of R(q_i(k dt), psi_i(k dt); p), the
        controllers' forward-Euler sum (dyncov.run_fleet).

        Parameters
        ----------
        track_xy : array_like, shape (K, N, 2)
            Positions at steps 0 .. K-1, m.
        track_heading : array_like, shape (K, N)
            Headings, rad (see headings_from_track).
        time_step : float
            dt, s.
        point_xyz : array_like, shape (M, 3)
            Seabed points below the plane, m.
        progress : callable or None
            ``progress(done, total)``, called after each block of points (the points are
            summed in blocks; each point's sum is the same either way).

        Returns
        -------
        ndarray, shape (M,)
            Coverage in the units of R times s.
        """
        track_xy = _finite("track_xy", track_xy, (None, None, 2))
        track_heading = _finite("track_heading", track_heading, track_xy.shape[:2])
        point_xyz = self._points(point_xyz)
        if not (math.isfinite(time_step) and time_step > 0):
            raise SonarsimInputError(f"time_step = {time_step!r}: must be > 0 s")
        coverage = np.zeros(point_xyz.shape[0])
        blocks = 1 if progress is None else PROGRESS_BLOCKS
        edges = np.linspace(0, point_xyz.shape[0], blocks + 1).astype(np.int64)
        for block, (start, stop) in enumerate(zip(edges[:-1], edges[1:], strict=True)):
            mills_cross_dose(
                track_xy,
                track_heading,
                float(time_step),
                self.line_height,
                point_xyz[start:stop],
                self._arrays(),
                coverage[start:stop],
            )
            if progress is not None:
                progress(block + 1, blocks)
        return coverage

    def _points(self, point_xyz):
        point_xyz = _finite("point_xyz", point_xyz, (None, 3))
        if point_xyz.shape[0]:
            self._check_below(float(point_xyz[:, 2].max()))
        return point_xyz

    def _check_below(self, highest):
        if highest >= self.line_height:
            raise SonarsimInputError(
                f"seabed points must lie below the vehicles' plane z = {self.line_height} m"
            )

    def _arrays(self):
        off = 2.0  # |sin| <= 1 < 2: every direction passes
        window_transmit = window_receive = window_along = off
        if self.windowed:
            # first nulls at sin = pi / (N half_phase) = lambda / (N d)
            window_transmit = (
                self.window_nulls * math.pi / (self.transmit.n_elements * self.transmit.half_phase)
            )
            window_receive = (
                self.window_nulls * math.pi / (self.receive.n_elements * self.receive.half_phase)
            )
            window_along = math.sin(self.swath)
        return Arrays(
            math.sin(self.steering_angle),
            self.receive.half_phase,
            self.receive.n_elements,
            self.transmit.half_phase,
            self.transmit.n_elements,
            math.sin(self.swath),
            window_transmit,
            window_receive,
            window_along,
        )


def headings_from_track(track_xy: ArrayLike, initial_heading: ArrayLike) -> np.ndarray:
    """psi at every step of a track: the direction of the step to the next position.

    docs/model.md §6: the heading follows the velocity. It is kept where a vehicle does not
    move and at the last step.

    Parameters
    ----------
    track_xy : array_like, shape (K, N, 2)
        Positions of the N vehicles at the K steps, m.
    initial_heading : array_like, shape (N,)
        The headings before any motion, rad.

    Returns
    -------
    ndarray, shape (K, N)
        psi at every step, rad.
    """
    track_xy = _finite("track_xy", track_xy, (None, None, 2))
    heading = np.array(
        _finite("initial_heading", initial_heading, (track_xy.shape[1],)), dtype=np.float64
    )
    out = np.empty(track_xy.shape[:2])
    step = np.diff(track_xy, axis=0)
    for k in range(track_xy.shape[0]):
        if k < step.shape[0]:
            moving = np.hypot(step[k, :, 0], step[k, :, 1]) > 0
            heading[moving] = np.arctan2(step[k, moving, 1], step[k, moving, 0])
        out[k] = heading
    return out


def _finite(name, values, shape):
    """``values`` as a C-contiguous float64 array of ``shape`` (None: any length), finite."""
    array = np.ascontiguousarray(values, dtype=np.float64)
    if array.ndim != len(shape) or any(
        want is not None and got != want for got, want in zip(array.shape, shape, strict=True)
    ):
        parts = ["n" if want is None else str(want) for want in shape]
        wanted = "(" + ", ".join(parts) + ("," if len(parts) == 1 else "") + ")"
        raise SonarsimInputError(f"{name} must have shape {wanted}, got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise SonarsimInputError(f"{name} contains NaN or infinite values")
    return array
