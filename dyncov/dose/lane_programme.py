"""The lane-speed programme: straight lanes along x, each swept once over the same x range, at
speeds per column chosen by one linear programme so that every point receives the target in
the least total sweep time (the planned boustrophedon at its best on those lanes).

A lane l at y_l swept over the column [e_c, e_c+1] at the constant inverse speed w_lc (s/m)
gives a point p the dose w_lc (C(x_p - e_c, a, H_p) - C(x_p - e_c+1, a, H_p)), a = y_p - y_l
(dyncov.dose.lanes: C the pass's cumulative dose per unit inverse speed; direction does not
matter for a sensor whose rate depends on r = p - q only through its direction and a pattern
symmetric under a half turn, as the Mills cross). So

    minimise   sum_lc (e_c+1 - e_c) w_lc                 (the lanes' total sweep time)
    subject to sum_lc D_lc(p) w_lc >= target  for every point p,   w_lc >= 1 / u_max,

solved with HiGHS; or, with the lanes grouped in blocks (one vehicle's each), the longest
block's sweep time minimised instead (the fleet's makespan, transit aside). The constraints are
generated: the programme is solved at every ``point_stride``-th row and column, checked at
every point, and solved again with the points it left short (it starves the points between
the rows it sees: 7-10 % on a 12 m survey at stride 2), until none is; what is left after
ROW_ROUNDS rounds is made up by scaling the inverse speeds (a scale >= 1 keeps
w >= 1 / u_max), so the plan returned delivers the target everywhere on the model.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from scipy import sparse
from scipy.optimize import linprog

from dyncov.errors import DyncovInputError

if TYPE_CHECKING:
    from dyncov.dose.lanes import LaneDose

ROW_ROUNDS = 8
"""Rounds of row generation: the programme is solved on every ``point_stride``-th row and
column, then again with every point it left short added, until none is."""
ROW_TOLERANCE = 1e-7
"""A point is short when it receives less than 1 - ROW_TOLERANCE of the target."""
NEGLIGIBLE_DOSE = 1e-6
"""Entries of D below this fraction of its largest are left out of the programme (the beam's
far tails; the check at every point counts them)."""


@dataclass(frozen=True)
class LaneProgramme:
    """The solved programme.

    Attributes
    ----------
    column_edges : ndarray, shape (K + 1,)
        x of the columns' edges, m (the first and last: the sweep's range).
    inverse_speed : ndarray, shape (L, K)
        w_lc, s/m, at least 1 / u_max.
    lane_time : ndarray, shape (L,)
        Each lane's sweep time, s.
    total_time : float
        The lanes' total sweep time, s (transit and turns not included).
    scale : float
        The factor the LP's inverse speeds were multiplied by so that every point receives
        the target (1 when the constraints were taken at every point).
    least_ratio : float
        The least dose over target at every point of the grid, after scaling (>= 1 up to
        rounding).
    """

    column_edges: np.ndarray
    inverse_speed: np.ndarray
    lane_time: np.ndarray
    total_time: float
    scale: float
    least_ratio: float

    def step_speed(self, lane: int, x: float, direction: float, time_step: float) -> float:
        """The speed, m/s, that follows ``lane``'s plan for one step of ``time_step`` s from x
        heading ``direction`` (+-1): the distance the plan covers in that time, over the step.
        (The column's speed at the step's start instead runs up to a step into a slow column
        at a fast column's speed: with the programme's dwell in a few columns, 3 % of the
        planned time was lost that way and the least dose fell to 0.88 of the target.)
        Beyond the sweep's range, its end column's speed."""
        edges = self.column_edges
        w = self.inverse_speed[lane]
        last = w.shape[0] - 1
        forward = direction > 0
        position, remaining = float(x), float(time_step)
        while remaining > 0.0:
            if forward:
                column = int(np.searchsorted(edges, position, side="right")) - 1
                column = min(max(column, 0), last)
                boundary = edges[column + 1] if column < last else np.inf
            else:
                column = int(np.searchsorted(edges, position, side="left")) - 1
                column = min(max(column, 0), last)
                boundary = edges[column] if column > 0 else -np.inf
            to_boundary = abs(boundary - position) * w[column]
            if to_boundary >= remaining:
                position += (1.0 if forward else -1.0) * remaining / w[column]
                break
            position, remaining = float(boundary), remaining - to_boundary
        return abs(position - x) / time_step


def column_edges(grid_x: np.ndarray, sweep_range: tuple[float, float], cells: int) -> np.ndarray:
    """Edges of columns of ``cells`` grid columns each: midway between grid x, the first and
    the last at the sweep's ends (the margin is swept at its end column's speed)."""
    middles = 0.5 * (grid_x[1:] + grid_x[:-1])  # middles[j] between grid x j and j + 1
    inner = middles[cells - 1 :: cells]  # after every ``cells``-th grid column
    return np.concatenate(([sweep_range[0]], inner, [sweep_range[1]]))


def _lane_doses(dose, lane_y, edges, px, py, depth):
    """Sparse (points, L K) matrix of D_lc(p) at points (px, py) of depths ``depth``."""
    n_columns = edges.shape[0] - 1
    rows, cols, values = [], [], []
    reach = dose.across[-1]
    for lane, y_lane in enumerate(lane_y):
        across = py - y_lane
        near = np.flatnonzero(np.abs(across) <= reach * depth)
        if near.size == 0:
            continue
        cumulative = dose.cumulative(
            px[near, None] - edges[None, :], across[near, None], depth[near, None]
        )
        block = cumulative[:, :-1] - cumulative[:, 1:]
        r, c = np.nonzero(block > 0.0)
        rows.append(near[r])
        cols.append(lane * n_columns + c)
        values.append(block[r, c])
    rows = np.concatenate(rows) if rows else np.zeros(0, dtype=np.int64)
    cols = np.concatenate(cols) if cols else np.zeros(0, dtype=np.int64)
    values = np.concatenate(values) if values else np.zeros(0)
    shape = (px.shape[0], lane_y.shape[0] * n_columns)
    return sparse.csr_matrix((values, (rows, cols)), shape=shape)


def _solve(matrix, widths, member, target, max_speed):
    """w of the programme on the rows of ``matrix`` (least total time; with ``member``, the
    blocks' sweep-time rows, least makespan)."""
    n_w = widths.shape[0]
    if member is None:
        cost, a_ub = widths, -matrix
        b_ub = np.full(matrix.shape[0], -target)
        bounds = [(1.0 / max_speed, None)] * n_w
    else:  # variables (w, T): minimise T, every block's sweep time <= T
        cost = np.concatenate((np.zeros(n_w), [1.0]))
        a_ub = sparse.vstack(
            (
                sparse.hstack((-matrix, sparse.csr_matrix((matrix.shape[0], 1)))),
                sparse.hstack((member, -np.ones((member.shape[0], 1)))),
            )
        ).tocsr()
        b_ub = np.concatenate((np.full(matrix.shape[0], -target), np.zeros(member.shape[0])))
        bounds = [(1.0 / max_speed, None)] * n_w + [(0.0, None)]
    result = linprog(cost, A_ub=a_ub, b_ub=b_ub, bounds=bounds, method="highs")
    if result.status != 0:
        raise DyncovInputError(
            f"the lane-speed programme has no solution ({result.message}): a point no lane "
            "reaches (lanes too sparse for the beam?)"
        )
    return np.maximum(result.x[:n_w], 1.0 / max_speed)


def lane_programme(
    dose: LaneDose,
    lane_y: np.ndarray,
    grid_x: np.ndarray,
    grid_y: np.ndarray,
    depth: np.ndarray,
    target: float,
    max_speed: float,
    sweep_range: tuple[float, float],
    *,
    point_stride: int = 2,
    column_cells: int = 1,
    blocks: np.ndarray | None = None,
) -> LaneProgramme:
    """Solve the lane-speed programme (see the module docstring).

    Parameters
    ----------
    dose : dyncov.dose.LaneDose
        The pass dose table of the sensor.
    lane_y : ndarray, shape (L,)
        The lanes' y, m.
    grid_x, grid_y : ndarray
        The surface grid's axes, m (increasing).
    depth : ndarray, shape (len(grid_y), len(grid_x))
        Depth H of every grid point below the vehicles' plane, m (> 0).
    target : float
        The dose every point must receive (C* (1 + margin)), units of P.
    max_speed : float
        u_max, m/s.
    sweep_range : (float, float)
        The x range every lane is swept over, m (it must hold the grid's x).
    point_stride : int
        The first round's constraints at every ``point_stride``-th row and column (and the
        last ones); later rounds add every point left short (ROW_ROUNDS).
    column_cells : int
        Grid columns per column of the programme.
    blocks : ndarray of int, shape (L,), or None
        Each lane's block (one vehicle's lanes): the programme then minimises the longest
        block's sweep time (the makespan) instead of the total. Among the total's many
        optima the lanes' times differ, and whole lanes cannot balance blocks of them.

    Returns
    -------
    LaneProgramme
        The plan, checked at every grid point.
    """
    lane_y = np.asarray(lane_y, dtype=np.float64)
    grid_x = np.asarray(grid_x, dtype=np.float64)
    grid_y = np.asarray(grid_y, dtype=np.float64)
    depth = np.asarray(depth, dtype=np.float64)
    if depth.shape != (grid_y.shape[0], grid_x.shape[0]):
        raise DyncovInputError(
            f"depth has shape {depth.shape}, not (len(grid_y), len(grid_x)) = "
            f"{(grid_y.shape[0], grid_x.shape[0])}"
        )
    if not (np.all(np.isfinite(depth)) and np.all(depth > 0)):
        raise DyncovInputError("depth must be finite and > 0 m at every grid point")
    if not (np.isfinite(target) and target > 0):
        raise DyncovInputError(f"target = {target!r}: must be > 0")
    if not (np.isfinite(max_speed) and max_speed > 0):
        raise DyncovInputError(f"max_speed = {max_speed!r}: must be > 0 m/s")
    lo, hi = (float(v) for v in sweep_range)
    if not (lo <= grid_x[0] and hi >= grid_x[-1] and hi > lo):
        raise DyncovInputError(
            f"sweep_range = {sweep_range!r} must hold the grid's x [{grid_x[0]}, {grid_x[-1]}]"
        )
    for name, value in (("point_stride", point_stride), ("column_cells", column_cells)):
        if int(value) != value or value < 1:
            raise DyncovInputError(f"{name} = {value!r}: must be an integer >= 1")
    if lane_y.ndim != 1 or lane_y.size == 0:
        raise DyncovInputError("lane_y must be a non-empty 1-D array")
    edges = column_edges(grid_x, (lo, hi), int(column_cells))
    n_columns = edges.shape[0] - 1

    def strided(n):
        return np.unique(np.concatenate((np.arange(0, n, int(point_stride)), [n - 1])))

    full_y, full_x = (a.ravel() for a in np.meshgrid(grid_y, grid_x, indexing="ij"))
    matrix = _lane_doses(dose, lane_y, edges, full_x, full_y, depth.ravel())
    matrix.data[matrix.data < NEGLIGIBLE_DOSE * matrix.data.max()] = 0.0
    matrix.eliminate_zeros()
    rows, cols = strided(grid_y.shape[0]), strided(grid_x.shape[0])
    active = (rows[:, None] * grid_x.shape[0] + cols[None, :]).ravel()
    widths = np.tile(np.diff(edges), lane_y.shape[0])
    n_w = widths.shape[0]
    member = None
    if blocks is not None:
        blocks = np.asarray(blocks)
        if blocks.shape != lane_y.shape:
            raise DyncovInputError(f"blocks has shape {blocks.shape}, not that of lane_y")
        names = np.unique(blocks)
        lane_of = np.repeat(np.arange(lane_y.shape[0]), n_columns)
        member = sparse.csr_matrix(
            (widths, (np.searchsorted(names, blocks[lane_of]), np.arange(n_w))),
            shape=(names.size, n_w),
        )
    for _ in range(ROW_ROUNDS):
        inverse_speed = _solve(matrix[active], widths, member, float(target), max_speed)
        delivered = matrix @ inverse_speed
        short = np.flatnonzero(delivered < target * (1.0 - ROW_TOLERANCE))
        if short.size == 0:
            break
        active = np.union1d(active, short)  # the points the thinned programme starved
    least = float(np.min(delivered) / target)
    scale = max(1.0, 1.0 / least) if least > 0 else np.inf
    if not np.isfinite(scale):
        raise DyncovInputError("the lane-speed programme leaves a grid point with no dose")
    inverse_speed = (inverse_speed * scale).reshape(lane_y.shape[0], n_columns)
    lane_time = inverse_speed @ np.diff(edges)
    return LaneProgramme(
        column_edges=edges,
        inverse_speed=inverse_speed,
        lane_time=lane_time,
        total_time=float(lane_time.sum()),
        scale=float(scale),
        least_ratio=least * scale,
    )
