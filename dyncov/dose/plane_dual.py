"""A feasible dual of the planar dwell-time programme, checked (dyncov.dose.plane): its load
sum_p y_p R(q, psi; p) over every position and heading a vehicle can take, refined until it
converges, and the grids and rate chunks the planar programmes share.

Weak duality: for any y >= 0 with sum_p y_p R(q, psi; p) <= 1 at every (q, psi), C* sum y / N
is a lower bound on the time to cover. A dual is made feasible by dividing it by its largest
load, so the bound is only as good as the search for that largest load: positions and headings
finer than the main lobe, refined until the largest load stops changing (DualCertificate).
The check is a search, not a proof: a peak narrower than its finest level could still hide,
so every level's largest load is kept for the reader (and the last change is added to the
scale when it did not converge).
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from dyncov.errors import DyncovInputError

if TYPE_CHECKING:
    from dyncov.sensor import PlanarSensorModel
    from dyncov.surface import SurfaceDomain

CHUNK = 512
"""Positions evaluated per sensor call (fewer where the points are many: CHUNK_PAIRS)."""
CHUNK_PAIRS = 2_000_000
"""Largest position-point pairs per sensor call (memory: three float64 per pair)."""
CERTIFY_LEVELS = 2
"""Refinements of a dual's check after its first grid (each halves the position step and
doubles the headings: 8x the work)."""
CERTIFY_TOLERANCE = 0.01
"""Relative change of a dual's largest load at which its check stops refining."""


@dataclass(frozen=True)
class DualCertificate:
    """How a dual's scale was checked: its largest load sum_p y_p R(q, psi; p) on grids of
    positions and headings refined level by level (each level halves the position step and
    doubles the headings), until the largest load changes by at most the tolerance.

    Attributes
    ----------
    scale : float
        The largest load found, times (1 + the last level's relative change): the scale the
        bound divides by.
    levels : tuple of (float, int, float)
        Per level, coarse to fine: the position step (m), the number of headings over
        [0, pi) and the largest load found there.
    converged : bool
        Whether the last refinement changed the largest load by at most the tolerance (else
        the bound is only as good as the finest level checked).
    """

    scale: float
    levels: tuple
    converged: bool

    @property
    def finest(self) -> tuple[float, int]:
        """(position step m, headings) of the finest level checked."""
        return self.levels[-1][0], self.levels[-1][1]


def dual_load(
    sensor: PlanarSensorModel,
    positions: np.ndarray,
    headings: np.ndarray,
    points: np.ndarray,
    dual: np.ndarray,
) -> np.ndarray:
    """(n_positions, n_headings): sum_p y_p R(q_j, psi_k; p) over the points with y_p > 0.

    The sensor's ``weighted_load`` (one kernel, R never stored) when it has one, else its
    ``evaluate`` in chunks.

    Parameters
    ----------
    sensor : dyncov.PlanarSensorModel
        The sensor model.
    positions : ndarray, shape (n_positions, 2)
        Positions q_j, m.
    headings : ndarray, shape (n_headings,)
        Headings psi_k, rad.
    points : ndarray, shape (n_points, 3)
        The dual's points, m.
    dual : ndarray, shape (n_points,)
        y_p >= 0.

    Returns
    -------
    ndarray, shape (n_positions, n_headings)
        The loads.
    """
    support = dual > 0
    points, dual = np.ascontiguousarray(points[support]), np.ascontiguousarray(dual[support])
    if hasattr(sensor, "weighted_load"):
        return np.asarray(sensor.weighted_load(positions, headings, points, dual))
    load = np.empty((positions.shape[0], headings.shape[0]))
    for k, heading in enumerate(headings):
        for start, rate in rate_chunks(sensor, positions, heading, points):
            load[start : start + rate.shape[0], k] = rate @ dual
    return load


def certify_dual(
    sensor: PlanarSensorModel,
    points: np.ndarray,
    dual: np.ndarray,
    bounds: Sequence[float],
    *,
    position_spacing: float,
    headings: int,
    levels: int = CERTIFY_LEVELS,
    tolerance: float = CERTIFY_TOLERANCE,
    first_level: tuple[float, int, float] | None = None,
) -> DualCertificate:
    """The largest load of a dual over the vehicles' bounds, refined until it converges.

    Level 0 checks positions ``position_spacing`` apart over ``bounds`` and ``headings``
    headings over [0, pi); each further level halves the step and doubles the headings, up
    to ``levels`` refinements, stopping once the largest load changes by at most
    ``tolerance`` (relative). Weak duality needs the scale to be the largest load over every
    position and heading a vehicle can take: a grid coarser than the main lobe (about 1 m at
    25 m depth) misses peaks between its positions (loads 6-7x larger were found between the
    2 m positions of a re-weighted dual), so the check must go finer than the lobe and show
    that it stopped changing.

    Parameters
    ----------
    sensor : dyncov.PlanarSensorModel
        The full sensor model.
    points : ndarray, shape (n_points, 3)
        The dual's points, m.
    dual : ndarray, shape (n_points,)
        y_p >= 0.
    bounds : sequence of 4 float
        (x_min, x_max, y_min, y_max), m: where vehicles may be.
    position_spacing : float
        Level 0's position step, m.
    headings : int
        Level 0's headings over [0, pi).
    levels : int
        The most refinements after level 0.
    tolerance : float
        Relative change of the largest load at which the refinement stops.
    first_level : tuple of (float, int, float) or None
        Level 0 already computed by the caller: (``position_spacing``, ``headings``, its
        largest load); None: computed here.

    Returns
    -------
    DualCertificate
        The scale and every level's largest load.
    """
    found = [] if first_level is None else [tuple(first_level)]
    change = np.inf
    for level in range(len(found), int(levels) + 1):
        spacing = position_spacing / 2**level
        count = int(headings) * 2**level
        positions, _ = position_grid(bounds, spacing)
        angles = np.linspace(0.0, np.pi, count, endpoint=False)
        largest = float(dual_load(sensor, positions, angles, points, dual).max())
        if found:
            change = abs(largest - found[-1][2]) / max(found[-1][2], 1e-300)
        found.append((spacing, count, largest))
        if change <= tolerance:
            break
    peak = max(f[2] for f in found)
    margin = 0.0 if not np.isfinite(change) else change
    return DualCertificate(
        scale=max(peak * (1.0 + margin), 1e-300), levels=tuple(found),
        converged=bool(change <= tolerance),
    )  # fmt: skip


def position_grid(bounds: Sequence[float], spacing: float) -> tuple[np.ndarray, tuple[int, int]]:
    """Vehicle positions ``spacing`` apart over bounds, row-major (y, then x).

    Parameters
    ----------
    bounds : sequence of 4 float
        (x_min, x_max, y_min, y_max), m.
    spacing : float
        The step, m.

    Returns
    -------
    positions : ndarray, shape (n, 2)
        The positions, m.
    shape : tuple of int
        The grid's shape (ny, nx).
    """
    x_min, x_max, y_min, y_max = (float(b) for b in bounds)
    mesh_x, mesh_y = np.meshgrid(
        np.arange(x_min, x_max + 1e-9, spacing), np.arange(y_min, y_max + 1e-9, spacing)
    )
    return np.column_stack((mesh_x.ravel(), mesh_y.ravel())), mesh_x.shape


def rate_chunks(
    sensor: PlanarSensorModel, positions: np.ndarray, heading: float, points: np.ndarray
) -> Iterator[tuple[int, np.ndarray]]:
    """Chunks of the rates of positions at one heading (memory: at most CHUNK_PAIRS pairs).

    Parameters
    ----------
    sensor : dyncov.PlanarSensorModel
        The sensor model (``evaluate``).
    positions : ndarray, shape (n, 2)
        Positions, m.
    heading : float
        The heading of all of them, rad.
    points : ndarray, shape (m, 3)
        Seabed points, m.

    Yields
    ------
    tuple of (int, ndarray)
        The chunk's first position index and R, shape (chunk, m), 1/s.
    """
    size = max(1, min(CHUNK, CHUNK_PAIRS // max(1, points.shape[0])))
    for start in range(0, positions.shape[0], size):
        chunk = np.ascontiguousarray(positions[start : start + size])
        rate = np.empty((chunk.shape[0], points.shape[0]))
        gradient = np.empty((chunk.shape[0], 2, points.shape[0]))
        sensor.evaluate(
            chunk, np.full(chunk.shape[0], heading), points, out_rate=rate, out_gradient=gradient
        )
        yield start, rate


def check_grid(n_vehicles: int, position_spacing: float, point_stride: int) -> None:
    """Refuse a fleet size, a position step or a point stride the programmes cannot take.

    Parameters
    ----------
    n_vehicles : int
        N, an integer >= 1.
    position_spacing : float
        The position step, m, > 0.
    point_stride : int
        The constraint points' stride, an integer >= 1.

    Raises
    ------
    DyncovInputError
        Any of them out of range.
    """
    if not (isinstance(n_vehicles, (int, np.integer)) and n_vehicles >= 1):
        raise DyncovInputError(f"n_vehicles = {n_vehicles!r}: must be an integer >= 1")
    if not (np.isfinite(position_spacing) and position_spacing > 0):
        raise DyncovInputError(f"position_spacing = {position_spacing!r}: must be > 0 m")
    if not (isinstance(point_stride, (int, np.integer)) and point_stride >= 1):
        raise DyncovInputError(f"point_stride = {point_stride!r}: must be an integer >= 1")


def strided_points(domain: SurfaceDomain, point_stride: int) -> np.ndarray:
    """Indices of every ``point_stride``-th grid point in x and y (the constraint points).

    Parameters
    ----------
    domain : dyncov.SurfaceDomain
        The surface.
    point_stride : int
        Every k-th grid point in x and y.

    Returns
    -------
    ndarray, int
        Row-major indices of the chosen grid points.
    """
    ny, nx = domain.shape
    rows = np.arange(0, ny, point_stride)
    columns = np.arange(0, nx, point_stride)
    return (rows[:, None] * nx + columns[None, :]).ravel()
