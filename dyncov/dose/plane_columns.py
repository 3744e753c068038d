"""The planar dwell-time programme by column generation: a tight, certified lower bound on the
time to cover a surface with vehicles free to be anywhere, at any heading.

The programme of dyncov.dose.plane on a fixed grid of positions and headings is an upper
bound on the programme over every position and heading (a vehicle between grid positions may
do better), and its dual, scaled by its largest load, a lower bound whose gap is what the grid
misses. Column generation closes that gap: solve the programme on the columns so far; price
every position and heading of a grid finer than the main lobe with the dual (its load
sum_p y_p R(q, psi; p), one kernel); add the columns whose load exceeds 1 (they would lower
the optimum) and solve again, until no priced column exceeds 1 + ``tolerance``. The last dual
is then checked finer still (dyncov.dose.plane_dual.certify_dual), and

    restricted optimum / N  >=  T(continuous)  >=  C* sum y / scale / N = the bound

with the gap between the two reported (``PlanarColumnLimit.gap``).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from scipy.optimize import linprog
from scipy.sparse import csc_matrix, hstack

from dyncov.dose.plane_dual import (
    CHUNK,
    CHUNK_PAIRS,
    DualCertificate,
    certify_dual,
    check_grid,
    dual_load,
    position_grid,
    strided_points,
)
from dyncov.errors import DyncovInputError

if TYPE_CHECKING:
    from dyncov.sensor import PlanarSensorModel
    from dyncov.surface import SurfaceDomain

COLUMNS_PER_ROUND = 4000
"""Columns added per round of column generation at most (those of largest load)."""
PRICING_TOLERANCE = 0.005
"""Column generation stops once no priced column's load exceeds 1 + this."""


def column_matrix(
    sensor: PlanarSensorModel,
    xy: np.ndarray,
    heading: np.ndarray,
    points: np.ndarray,
    cut: float,
) -> csc_matrix:
    """A[p, c] = R(xy_c, heading_c; p), entries below ``cut`` dropped (sparse, points x
    columns).

    Parameters
    ----------
    sensor : dyncov.PlanarSensorModel
        The sensor model (``evaluate``).
    xy : ndarray, shape (n_columns, 2)
        Each column's position, m.
    heading : ndarray, shape (n_columns,)
        Each column's heading, rad.
    points : ndarray, shape (n_points, 3)
        The constraint points, m.
    cut : float
        Rates below it are dropped (1/s).

    Returns
    -------
    scipy.sparse.csc_matrix, shape (n_points, n_columns)
        The rates.
    """
    size = max(1, min(CHUNK, CHUNK_PAIRS // max(1, points.shape[0])))
    rows, columns, values = [], [], []
    for start in range(0, xy.shape[0], size):
        chunk = np.ascontiguousarray(xy[start : start + size])
        rate = np.empty((chunk.shape[0], points.shape[0]))
        gradient = np.empty((chunk.shape[0], 2, points.shape[0]))
        sensor.evaluate(
            chunk, np.ascontiguousarray(heading[start : start + size]), points,
            out_rate=rate, out_gradient=gradient,
        )  # fmt: skip
        keep = np.nonzero(rate >= cut)
        rows.append(keep[1])
        columns.append(start + keep[0])
        values.append(rate[keep])
    return csc_matrix(
        (np.concatenate(values), (np.concatenate(rows), np.concatenate(columns))),
        shape=(points.shape[0], xy.shape[0]),
    )


def solve_dwell_programme(
    matrix: csc_matrix, c_star: float
) -> tuple[np.ndarray, float, np.ndarray]:
    """min sum tau subject to A tau >= C*, tau >= 0 (HiGHS).

    Parameters
    ----------
    matrix : scipy.sparse matrix, shape (n_points, n_columns)
        A, the rates.
    c_star : float
        C*.

    Returns
    -------
    tau : ndarray, shape (n_columns,)
        The optimal dwell, s.
    optimum : float
        sum tau, s (vehicle-seconds).
    dual : ndarray, shape (n_points,)
        The optimal dual y >= 0.

    Raises
    ------
    DyncovInputError
        A point no column reaches, or HiGHS ended without an optimum.
    """
    if np.any(np.diff(matrix.tocsr().indptr) == 0):
        raise DyncovInputError("some constraint point is out of reach of every position")
    result = linprog(
        np.ones(matrix.shape[1]),
        A_ub=-matrix,
        b_ub=-np.full(matrix.shape[0], float(c_star)),
        bounds=(0, None),
        method="highs",
    )
    if result.status != 0:
        raise DyncovInputError(f"the planar dwell-time programme failed: {result.message}")
    dual = np.maximum(-np.asarray(result.ineqlin.marginals), 0.0)  # y >= 0 for A tau >= C*
    return result.x, float(result.fun), dual


@dataclass(frozen=True)
class PlanarColumnLimit:
    """The answer of :func:`planar_column_limit`.

    Attributes
    ----------
    time : float
        The certified lower bound on the time to cover, s: C* sum y / scale / N.
    primal_time : float
        The restricted programme's optimum / N, s: a plan of dwells that covers every
        constraint point (an upper bound on the programme over all positions and headings).
    gap : float
        primal_time / time - 1: how far apart the two are.
    columns_xy : ndarray, shape (n_columns, 2)
        The columns' positions, m.
    columns_heading : ndarray, shape (n_columns,)
        The columns' headings, rad.
    dwell : ndarray, shape (n_columns,)
        The optimal dwell of each column, s.
    dual : ndarray, shape (n_points,)
        The last dual y (before scaling).
    points : ndarray, shape (n_points,), int
        The constraint points' indices in the domain.
    rounds : tuple of (int, float, float)
        Per round: columns, the restricted optimum / N (s), the largest priced load.
    certificate : DualCertificate
        The last dual's check, finer than the pricing grid.
    """

    time: float
    primal_time: float
    gap: float
    columns_xy: np.ndarray
    columns_heading: np.ndarray
    dwell: np.ndarray
    dual: np.ndarray
    points: np.ndarray
    rounds: tuple
    certificate: DualCertificate


def planar_column_limit(
    domain: SurfaceDomain,
    sensor: PlanarSensorModel,
    n_vehicles: int,
    c_star: float,
    bounds: Sequence[float],
    *,
    position_spacing: float = 0.5,
    headings: int = 8,
    pricing_spacing: float | None = None,
    pricing_headings: int | None = None,
    point_stride: int = 2,
    threshold: float = 1e-4,
    max_rounds: int = 12,
    columns_per_round: int = COLUMNS_PER_ROUND,
    tolerance: float = PRICING_TOLERANCE,
    certify_levels: int = 1,
    progress: Callable[[int, int], object] | None = None,
) -> PlanarColumnLimit:
    """The planar dwell-time programme by column generation (module docstring).

    Parameters
    ----------
    domain : dyncov.SurfaceDomain
        The surface to cover.
    sensor : dyncov.PlanarSensorModel
        The full planar sensor model (``evaluate``; ``weighted_load`` if it has one).
    n_vehicles : int, >= 1
        Number of vehicles N.
    c_star : float, > 0
        The required coverage C*.
    bounds : sequence of 4 float
        (x_min, x_max, y_min, y_max), m: where vehicles may be.
    position_spacing : float, > 0
        Step of the first columns' grid of positions, m.
    headings : int, >= 1
        The first columns' headings over [0, pi).
    pricing_spacing : float or None
        Step of the positions priced each round, m (default position_spacing / 4: a dual
        concentrated on few points peaks as sharply as R, and its peak between positions
        0.25 m apart was 1.5 % above the largest on them).
    pricing_headings : int or None
        Headings priced each round (default 8 x headings: at the swath's edge a heading step
        moves the along-track lobe by the across-track distance times the step).
    point_stride : int, >= 1
        Every k-th grid point in x and y is a constraint.
    threshold : float, >= 0
        Fraction of the peak rate below which entries are dropped.
    max_rounds : int, >= 1
        Rounds of pricing at most.
    columns_per_round : int, >= 1
        Columns added per round at most (those of largest load).
    tolerance : float, > 0
        Stop once no priced load exceeds 1 + tolerance.
    certify_levels : int, >= 0
        Refinements of the last dual's check beyond the pricing grid (certify_dual; each is
        8x the pricing's work).
    progress : callable or None
        ``progress(round, max_rounds)`` after each round, or None.

    Returns
    -------
    PlanarColumnLimit
        The certified bound, the restricted optimum, the columns and the rounds.

    Raises
    ------
    DyncovInputError
        A windowed sensor, or a fleet size, step, stride, round count, column count or
        tolerance out of range.
    """
    check_grid(n_vehicles, position_spacing, point_stride)
    if getattr(sensor, "windowed", False):
        raise DyncovInputError("planar_column_limit needs the full sensor model, not a window")
    for name, value in (("max_rounds", max_rounds), ("columns_per_round", columns_per_round)):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
            raise DyncovInputError(f"{name} = {value!r}: must be an integer >= 1")
    if not (np.isfinite(tolerance) and tolerance > 0):
        raise DyncovInputError(f"tolerance = {tolerance!r}: must be > 0")
    pricing_spacing = 0.25 * position_spacing if pricing_spacing is None else pricing_spacing
    pricing_headings = 8 * int(headings) if pricing_headings is None else int(pricing_headings)
    chosen = strided_points(domain, point_stride)
    points = np.ascontiguousarray(domain.points[chosen])
    cut = threshold * sensor.peak_rate
    grid, _ = position_grid(bounds, position_spacing)
    angles = np.linspace(0.0, np.pi, int(headings), endpoint=False)
    xy = np.repeat(grid, angles.shape[0], axis=0)
    heading = np.tile(angles, grid.shape[0])
    matrix = column_matrix(sensor, xy, heading, points, cut)
    priced_xy, _ = position_grid(bounds, pricing_spacing)
    priced_angles = np.linspace(0.0, np.pi, pricing_headings, endpoint=False)
    rounds = []
    for round_index in range(int(max_rounds)):
        tau, optimum, dual = solve_dwell_programme(matrix, c_star)
        load = dual_load(sensor, priced_xy, priced_angles, points, dual)
        largest = float(load.max())
        rounds.append((xy.shape[0], optimum / n_vehicles, largest))
        if progress is not None:
            progress(round_index + 1, int(max_rounds))
        if largest <= 1.0 + tolerance or round_index == int(max_rounds) - 1:
            break
        flat = load.ravel()
        above = np.flatnonzero(flat > 1.0 + tolerance)
        best = above[np.argsort(flat[above])[::-1][: int(columns_per_round)]]
        new_xy = priced_xy[best // priced_angles.shape[0]]
        new_heading = priced_angles[best % priced_angles.shape[0]]
        more = column_matrix(sensor, new_xy, new_heading, points, cut)
        matrix = hstack((matrix, more), format="csc")
        xy = np.vstack((xy, new_xy))
        heading = np.concatenate((heading, new_heading))
    certificate = certify_dual(
        sensor, points, dual, bounds, position_spacing=pricing_spacing,
        headings=pricing_headings, levels=certify_levels,
        first_level=(pricing_spacing, pricing_headings, largest),  # the last pricing
    )  # fmt: skip
    time = float(c_star * dual.sum() / certificate.scale / n_vehicles)
    primal = optimum / n_vehicles
    return PlanarColumnLimit(
        time=time, primal_time=primal, gap=primal / time - 1.0, columns_xy=xy,
        columns_heading=heading, dwell=tau, dual=dual, points=chosen, rounds=tuple(rounds),
        certificate=certificate,
    )  # fmt: skip
