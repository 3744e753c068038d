"""The dwell-time limit of a fleet on the plane: the 1-D linear programme of dyncov.dose.line on a
grid of vehicle positions and headings over a SurfaceDomain.

Let tau_jk >= 0 be the total time any vehicle spends at grid position q_j with heading psi_k.
Every point p needs sum_jk tau_jk R(q_j, psi_k; p) >= C*; N vehicles spend N seconds of dwell
per second, so no mission ends before

    T_LP = min { sum tau : A tau >= C*, tau >= 0 } / N,      A[p, jk] = R(q_j, psi_k; p),

travel ignored (scipy.optimize.linprog, HiGHS). To keep it sparse, entries below
``threshold`` times the peak rate are dropped and every ``point_stride``-th grid point in each
axis is a constraint. Dropping entries could raise the optimum, so the value reported is the
dual's: the LP's dual solution y (y >= 0, A'^T y <= 1 for the thinned A') is scaled by the
largest entry of A^T y over every grid position and ``check_headings`` headings with the full
rates, which makes it feasible for the full programme on that grid, and C* sum y / scale / N
is a lower bound of its optimum (weak duality). Fewer constraint points can only lower it.

On large surveys the programme is too big to solve (100 m x 100 m: some 10^5 positions times
headings), but weak duality needs only a feasible dual, not the optimal one:
:func:`planar_dose_bound` takes y_p = w_p / H_p^2 (area weight over depth squared: a pass's
dose scales like H and its width like H, so this y makes sum_p y_p R(q, psi; p) nearly the
same at every q), scales it by its largest sum over a grid of positions and headings with the
full rates, and reports C* sum y / scale / N. It is below T_LP on the same grid, and close to
it where the survey is large against the footprint (the edges are then a small part).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from scipy.optimize import linprog
from scipy.sparse import csc_matrix

from dyncov.errors import DyncovInputError

if TYPE_CHECKING:
    from dyncov.sensor import PlanarSensorModel
    from dyncov.surface import SurfaceDomain

CHUNK = 512
"""Positions evaluated per sensor call (fewer where the points are many: CHUNK_PAIRS)."""
CHUNK_PAIRS = 2_000_000
"""Largest position-point pairs per sensor call (memory: three float64 per pair)."""


@dataclass(frozen=True)
class PlanarDwellLimit:
    """The planar LP's answer.

    Attributes
    ----------
    time : float
        The lower bound T_LP for the fleet, s (the scaled dual).
    primal_time : float
        The thinned programme's optimum / N, s (>= time).
    dwell : ndarray, shape (n_positions, n_headings)
        The optimal tau, s.
    positions : ndarray, shape (n_positions, 2)
        The grid of positions q_j, m.
    headings : ndarray, shape (n_headings,)
        The headings psi_k of the programme, rad.
    dual_scale : float
        The largest entry of A^T y (1 when nothing dropped mattered).
    """

    time: float
    primal_time: float
    dwell: np.ndarray
    positions: np.ndarray
    headings: np.ndarray
    dual_scale: float


def planar_dwell_time_limit(
    domain: SurfaceDomain,
    sensor: PlanarSensorModel,
    n_vehicles: int,
    c_star: float,
    bounds: Sequence[float],
    *,
    position_spacing: float,
    point_stride: int = 2,
    headings: int = 8,
    check_headings: int = 16,
    threshold: float = 1e-4,
) -> PlanarDwellLimit:
    """T_LP of ``n_vehicles`` over a SurfaceDomain; see the module docstring.

    Parameters
    ----------
    domain : dyncov.SurfaceDomain
        The surface to cover.
    sensor : dyncov.PlanarSensorModel
        The planar sensor model (``evaluate``, ``peak_rate``).
    n_vehicles : int, >= 1
        Number of vehicles N.
    c_star : float, > 0
        The required coverage C* (units of P).
    bounds : sequence of 4 float
        (x_min, x_max, y_min, y_max), m: where vehicles may be.
    position_spacing : float, > 0
        Step of the grid of positions q_j, m.
    point_stride : int, >= 1
        Every k-th grid point in x and y is a constraint.
    headings : int, >= 1
        Headings of the programme, evenly over [0, pi) (the rate of a Mills cross is the
        same at psi + pi).
    check_headings : int, >= 1
        Headings (evenly over [0, pi)) the dual is checked against.
    threshold : float, >= 0
        Fraction of the peak rate below which entries are dropped.

    Returns
    -------
    PlanarDwellLimit
        The bound, the thinned programme's optimum and its dwell.
    """
    _check_grid(n_vehicles, position_spacing, point_stride)
    positions, _ = _position_grid(bounds, position_spacing)
    headings = np.linspace(0.0, np.pi, int(headings), endpoint=False)
    chosen = _strided_points(domain, point_stride)
    points = np.ascontiguousarray(domain.points[chosen])

    cut = threshold * sensor.peak_rate
    row_index, column_index, values = [], [], []
    for k, heading in enumerate(headings):
        for start, rate in _rate_chunks(sensor, positions, heading, points):
            keep = np.nonzero(rate >= cut)
            row_index.append(keep[1])
            column_index.append((start + keep[0]) * headings.shape[0] + k)
            values.append(rate[keep])
    n_columns = positions.shape[0] * headings.shape[0]
    matrix = csc_matrix(
        (np.concatenate(values), (np.concatenate(row_index), np.concatenate(column_index))),
        shape=(points.shape[0], n_columns),
    )
    if np.any(np.diff(matrix.tocsr().indptr) == 0):
        raise DyncovInputError("some constraint point is out of reach of every position")
    result = linprog(
        np.ones(n_columns),
        A_ub=-matrix,
        b_ub=-np.full(points.shape[0], float(c_star)),
        bounds=(0, None),
        method="highs",
    )
    if result.status != 0:
        raise DyncovInputError(f"the planar dwell-time programme failed: {result.message}")
    dual = -np.asarray(result.ineqlin.marginals)  # y >= 0 for A tau >= C*
    support = dual > 0
    scale = 0.0
    for heading in np.linspace(0.0, np.pi, check_headings, endpoint=False):
        for _, rate in _rate_chunks(sensor, positions, heading, points[support]):
            scale = max(scale, float((rate @ dual[support]).max()))
    scale = max(scale, 1e-300)
    return PlanarDwellLimit(
        time=float(c_star * dual.sum() / scale / n_vehicles),
        primal_time=float(result.fun / n_vehicles),
        dwell=result.x.reshape(positions.shape[0], headings.shape[0]),
        positions=positions,
        headings=headings,
        dual_scale=scale,
    )


@dataclass(frozen=True)
class PlanarDoseBound:
    """The dual bound of :func:`planar_dose_bound`.

    Attributes
    ----------
    time : float
        The lower bound for the fleet, s.
    dual : ndarray, shape (n_points,)
        The scaled dual y / scale on the constraint points.
    points : ndarray, shape (n_points,), int
        Their indices in the domain.
    dual_scale : float
        The largest sum_p y_p R(q, psi; p) over the positions checked.
    """

    time: float
    dual: np.ndarray
    points: np.ndarray
    dual_scale: float


def planar_dose_bound(
    domain: SurfaceDomain,
    sensor: PlanarSensorModel,
    n_vehicles: int,
    c_star: float,
    bounds: Sequence[float],
    *,
    position_spacing: float = 1.0,
    point_stride: int = 2,
    headings: int = 8,
    rounds: int = 4,
    progress: Callable[[int, int], object] | None = None,
) -> PlanarDoseBound:
    """A lower bound on the time to cover for large surveys, from the dual y_p = w_p / H_p^2.

    The dual is taken on every ``point_stride``-th grid point in x and y (module docstring),
    checked at positions ``position_spacing`` apart over ``bounds`` and ``headings`` headings
    evenly over [0, pi). Arguments as in :func:`planar_dwell_time_limit`; the sensor must be
    the full model (no window: the bound is on the physics). Each round re-weights the dual
    (points whose vehicles above them deliver less weigh more) and the best bound is kept.

    Parameters
    ----------
    domain : dyncov.SurfaceDomain
        The surface to cover.
    sensor : dyncov.PlanarSensorModel
        The full planar sensor model (``evaluate``, ``line_height``; not ``windowed``).
    n_vehicles : int, >= 1
        Number of vehicles N.
    c_star : float, > 0
        The required coverage C* (units of P).
    bounds : sequence of 4 float
        (x_min, x_max, y_min, y_max), m: where vehicles may be.
    position_spacing : float, > 0
        Step of the grid of positions checked, m.
    point_stride : int, >= 1
        Every k-th grid point in x and y is a constraint point.
    headings : int, >= 1
        Headings checked, evenly over [0, pi).
    rounds : int
        Rounds of the multiplicative re-weighting of the dual.
    progress : callable or None
        ``progress(done, total)`` after each heading of each round (``total`` = rounds x
        headings; minutes on a 100 m survey), or None.

    Returns
    -------
    PlanarDoseBound
        The best bound of the rounds.
    """
    _check_grid(n_vehicles, position_spacing, point_stride)
    if getattr(sensor, "windowed", False):
        raise DyncovInputError("planar_dose_bound needs the full sensor model, not a window")
    positions, (ny, nx) = _position_grid(bounds, position_spacing)
    chosen = _strided_points(domain, point_stride)
    points = np.ascontiguousarray(domain.points[chosen])
    depth = sensor.line_height - points[:, 2]
    dual = domain.weights[chosen] / depth**2
    if not np.any(dual > 0):
        raise DyncovInputError("the constraint points all have zero density")
    # the position nearest each point: where its share of the dual is judged
    x_min, _, y_min, _ = (float(b) for b in bounds)
    nearest = (
        np.clip(np.rint((points[:, 1] - y_min) / position_spacing), 0, ny - 1) * nx
        + np.clip(np.rint((points[:, 0] - x_min) / position_spacing), 0, nx - 1)
    ).astype(np.int64)
    best = None
    steps = int(rounds) * int(headings)
    for round_index in range(int(rounds)):
        load = np.zeros(positions.shape[0])  # max over headings of sum_p y_p R(q, psi; p)
        angles = np.linspace(0.0, np.pi, int(headings), endpoint=False)
        for k, heading in enumerate(angles):
            for start, rate in _rate_chunks(sensor, positions, heading, points):
                part = load[start : start + rate.shape[0]]
                np.maximum(part, rate @ dual, out=part)
            if progress is not None:
                progress(round_index * int(headings) + k + 1, steps)
        scale = max(float(load.max()), 1e-300)
        time = float(c_star * dual.sum() / scale / n_vehicles)
        if best is None or time > best.time:
            best = PlanarDoseBound(time, dual / scale, chosen, scale)
        # multiplicative re-weighting: points whose vehicles above them deliver less (edges:
        # part of their dose falls outside) weigh more, flattening the load
        dual = dual * scale / np.maximum(load[nearest], 1e-300 * scale)
    return best


def _check_grid(n_vehicles, position_spacing, point_stride):
    if not (isinstance(n_vehicles, (int, np.integer)) and n_vehicles >= 1):
        raise DyncovInputError(f"n_vehicles = {n_vehicles!r}: must be an integer >= 1")
    if not (np.isfinite(position_spacing) and position_spacing > 0):
        raise DyncovInputError(f"position_spacing = {position_spacing!r}: must be > 0 m")
    if not (isinstance(point_stride, (int, np.integer)) and point_stride >= 1):
        raise DyncovInputError(f"point_stride = {point_stride!r}: must be an integer >= 1")


def _position_grid(bounds, spacing):
    """Vehicle positions ``spacing`` apart over bounds (x_min, x_max, y_min, y_max), row-major
    (y, then x), and the grid's shape (ny, nx)."""
    x_min, x_max, y_min, y_max = (float(b) for b in bounds)
    mesh_x, mesh_y = np.meshgrid(
        np.arange(x_min, x_max + 1e-9, spacing), np.arange(y_min, y_max + 1e-9, spacing)
    )
    return np.column_stack((mesh_x.ravel(), mesh_y.ravel())), mesh_x.shape


def _strided_points(domain, point_stride):
    """Indices of every ``point_stride``-th grid point in x and y (the constraint points)."""
    ny, nx = domain.shape
    rows = np.arange(0, ny, point_stride)
    columns = np.arange(0, nx, point_stride)
    return (rows[:, None] * nx + columns[None, :]).ravel()


def _rate_chunks(sensor, positions, heading, points):
    """Yield (first index, R) for chunks of positions at one heading; R (chunk, n_points)."""
    size = max(1, min(CHUNK, CHUNK_PAIRS // max(1, points.shape[0])))
    for start in range(0, positions.shape[0], size):
        chunk = np.ascontiguousarray(positions[start : start + size])
        rate = np.empty((chunk.shape[0], points.shape[0]))
        gradient = np.empty((chunk.shape[0], 2, points.shape[0]))
        sensor.evaluate(
            chunk, np.full(chunk.shape[0], heading), points, out_rate=rate, out_gradient=gradient
        )
        yield start, rate
