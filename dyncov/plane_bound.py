"""The dwell-time limit of a fleet on the plane: the 1-D linear programme of dyncov.dose on a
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
"""

from dataclasses import dataclass

import numpy as np
from scipy.optimize import linprog
from scipy.sparse import csc_matrix

from .errors import DyncovInputError

CHUNK = 512
"""Positions evaluated per sensor call."""


@dataclass(frozen=True)
class PlanarDwellLimit:
    """The planar LP's answer.

    Attributes
    ----------
    time : float, s, the lower bound T_LP for the fleet (the scaled dual)
    primal_time : float, s, the thinned programme's optimum / N (>= time)
    dwell : ndarray, shape (n_positions, n_headings), s, the optimal tau
    positions : ndarray, shape (n_positions, 2), m
    headings : ndarray, shape (n_headings,), rad
    dual_scale : float, the largest entry of A^T y (1 when nothing dropped mattered)
    """

    time: float
    primal_time: float
    dwell: np.ndarray
    positions: np.ndarray
    headings: np.ndarray
    dual_scale: float


def planar_dwell_time_limit(
    domain,
    sensor,
    n_vehicles,
    c_star,
    bounds,
    *,
    position_spacing,
    point_stride=2,
    headings=8,
    check_headings=16,
    threshold=1e-4,
):
    """T_LP of ``n_vehicles`` over a SurfaceDomain; see the module docstring.

    Parameters
    ----------
    domain : dyncov.SurfaceDomain
    sensor : planar sensor model (``evaluate``, ``peak_rate``)
    n_vehicles : int, >= 1
    c_star : float, > 0
    bounds : (x_min, x_max, y_min, y_max), m, where vehicles may be
    position_spacing : float, m, > 0, the grid of positions q_j
    point_stride : int, >= 1, every k-th grid point in x and y is a constraint
    headings : int, >= 1, headings of the programme, evenly over [0, pi) (the rate of a
        Mills cross is the same at psi + pi)
    check_headings : int, >= 1, headings (evenly over [0, pi)) the dual is checked against
    threshold : float, >= 0, fraction of the peak rate below which entries are dropped

    Returns
    -------
    PlanarDwellLimit
    """
    if not (isinstance(n_vehicles, (int, np.integer)) and n_vehicles >= 1):
        raise DyncovInputError(f"n_vehicles = {n_vehicles!r}: must be an integer >= 1")
    if not (np.isfinite(position_spacing) and position_spacing > 0):
        raise DyncovInputError(f"position_spacing = {position_spacing!r}: must be > 0 m")
    if not (isinstance(point_stride, (int, np.integer)) and point_stride >= 1):
        raise DyncovInputError(f"point_stride = {point_stride!r}: must be an integer >= 1")
    x_min, x_max, y_min, y_max = (float(b) for b in bounds)
    grid_x = np.arange(x_min, x_max + 1e-9, position_spacing)
    grid_y = np.arange(y_min, y_max + 1e-9, position_spacing)
    mesh_x, mesh_y = np.meshgrid(grid_x, grid_y)
    positions = np.column_stack((mesh_x.ravel(), mesh_y.ravel()))
    headings = np.linspace(0.0, np.pi, int(headings), endpoint=False)
    ny, nx = domain.shape
    rows = np.arange(0, ny, point_stride)
    columns = np.arange(0, nx, point_stride)
    chosen = (rows[:, None] * nx + columns[None, :]).ravel()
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


def _rate_chunks(sensor, positions, heading, points):
    """Yield (first index, R) for chunks of positions at one heading; R (chunk, n_points)."""
    for start in range(0, positions.shape[0], CHUNK):
        chunk = np.ascontiguousarray(positions[start : start + CHUNK])
        rate = np.empty((chunk.shape[0], points.shape[0]))
        gradient = np.empty((chunk.shape[0], 2, points.shape[0]))
        sensor.evaluate(
            chunk, np.full(chunk.shape[0], heading), points, out_rate=rate, out_gradient=gradient
        )
        yield start, rate
