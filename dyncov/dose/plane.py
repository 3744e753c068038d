"""The dwell-time limit of a fleet on the plane: the 1-D linear programme of dyncov.dose.line on a
grid of vehicle positions and headings over a SurfaceDomain.

Let tau_jk >= 0 be the total time any vehicle spends at grid position q_j with heading psi_k.
Every point p needs sum_jk tau_jk R(q_j, psi_k; p) >= C*; N vehicles spend N seconds of dwell
per second, so no mission ends before

    T_LP = min { sum tau : A tau >= C*, tau >= 0 } / N,      A[p, jk] = R(q_j, psi_k; p),

travel ignored (scipy.optimize.linprog, HiGHS). To keep it sparse, entries below
``threshold`` times the peak rate are dropped and every ``point_stride``-th grid point in each
axis is a constraint. Dropping entries could raise the optimum, and a vehicle between the
grid's positions or headings may do better than any of them (the grid's optimum is a plan on
that grid, not a lower bound: 0.5-1.7 % above plans found off it), so the value reported is the
dual's: the LP's dual solution y (y >= 0) divided by its largest load sum_p y_p R(q, psi; p)
with the full rates, searched on positions and headings refined until it converges
(dyncov.dose.plane_dual.certify_dual), which makes it feasible at every position and heading,
and C* sum y / scale / N is a lower bound on the time to cover (weak duality). Fewer
constraint points can only lower it. dyncov.dose.plane_columns closes the gap between the two
by column generation.

On large surveys the programme is too big to solve (100 m x 100 m: some 10^5 positions times
headings), but weak duality needs only a feasible dual, not the optimal one:
:func:`planar_dose_bound` takes y_p = w_p / H_p^2 (area weight over depth squared: a pass's
dose scales like H and its width like H, so this y makes sum_p y_p R(q, psi; p) nearly the
same at every q), scales it by its largest load, certified as above, and reports
C* sum y / scale / N. It is below the programme's optimum, and closest to it where the survey
is large against the footprint (the edges are then a small part).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from dyncov.dose.plane_columns import column_matrix, solve_dwell_programme
from dyncov.dose.plane_dual import (
    CERTIFY_LEVELS,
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
        The largest load sum_p y_p R(q, psi; p) of the LP's dual y over every position and
        heading checked (the certificate's scale; 1 when nothing dropped or unchecked
        mattered).
    dual : ndarray, shape (n_points,)
        The LP's dual y on the constraint points (y >= 0), before scaling.
    points : ndarray, shape (n_points,), int
        The constraint points' indices in the domain.
    certificate : DualCertificate
        How the dual's largest load was checked (positions and headings refined until it
        converged).
    """

    time: float
    primal_time: float
    dwell: np.ndarray
    positions: np.ndarray
    headings: np.ndarray
    dual_scale: float
    dual: np.ndarray
    points: np.ndarray
    certificate: DualCertificate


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
    certify_levels: int = CERTIFY_LEVELS,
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
        Headings (evenly over [0, pi)) the dual is first checked against, at the positions
        of the programme (:func:`certify_dual` refines both).
    threshold : float, >= 0
        Fraction of the peak rate below which entries are dropped.
    certify_levels : int, >= 0
        The most refinements of the dual's check (:func:`certify_dual`).

    Returns
    -------
    PlanarDwellLimit
        The bound, the thinned programme's optimum and its dwell.
    """
    check_grid(n_vehicles, position_spacing, point_stride)
    positions, _ = position_grid(bounds, position_spacing)
    headings = np.linspace(0.0, np.pi, int(headings), endpoint=False)
    chosen = strided_points(domain, point_stride)
    points = np.ascontiguousarray(domain.points[chosen])

    # columns position-major, heading-minor: column j K + k is position j at heading k
    xy = np.repeat(positions, headings.shape[0], axis=0)
    column_heading = np.tile(headings, positions.shape[0])
    matrix = column_matrix(sensor, xy, column_heading, points, threshold * sensor.peak_rate)
    tau, optimum, dual = solve_dwell_programme(matrix, c_star)
    certificate = certify_dual(
        sensor, points, dual, bounds, position_spacing=position_spacing,
        headings=check_headings, levels=certify_levels,
    )  # fmt: skip
    return PlanarDwellLimit(
        time=float(c_star * dual.sum() / certificate.scale / n_vehicles),
        primal_time=float(optimum / n_vehicles),
        dwell=tau.reshape(positions.shape[0], headings.shape[0]),
        positions=positions,
        headings=headings,
        dual_scale=certificate.scale,
        dual=dual,
        points=chosen,
        certificate=certificate,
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
        The largest sum_p y_p R(q, psi; p) over every position and heading checked (of the
        dual scaled at the rounds' positions).
    certificate : DualCertificate
        How that largest load was checked (certify_dual: finer than the rounds' positions).
    """

    time: float
    dual: np.ndarray
    points: np.ndarray
    dual_scale: float
    certificate: DualCertificate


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
    certify_levels: int = CERTIFY_LEVELS,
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
    certify_levels : int, >= 0
        Refinements of the check of the first round's dual and of the best round's
        (certify_dual: each halves the position step and doubles the headings, 8x the work).
    progress : callable or None
        ``progress(done, total)`` after each heading of each round and each candidate's
        check (minutes on a 100 m survey), or None.

    Returns
    -------
    PlanarDoseBound
        The better certified bound of the first round's dual and the best round's.
    """
    check_grid(n_vehicles, position_spacing, point_stride)
    if getattr(sensor, "windowed", False):
        raise DyncovInputError("planar_dose_bound needs the full sensor model, not a window")
    positions, (ny, nx) = position_grid(bounds, position_spacing)
    chosen = strided_points(domain, point_stride)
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
    angles = np.linspace(0.0, np.pi, int(headings), endpoint=False)
    levels = max(0, int(certify_levels))
    steps = int(rounds) * int(headings) + 2 * levels
    first, best = None, None
    for round_index in range(int(rounds)):
        load = np.zeros(positions.shape[0])  # max over headings of sum_p y_p R(q, psi; p)
        for k in range(angles.shape[0]):
            part = dual_load(sensor, positions, angles[k : k + 1], points, dual)[:, 0]
            np.maximum(load, part, out=load)
            if progress is not None:
                progress(round_index * int(headings) + k + 1, steps)
        scale = max(float(load.max()), 1e-300)
        candidate = (
            c_star * dual.sum() / scale,
            dual / scale,
            (position_spacing, int(headings), 1.0),
        )
        first = candidate if first is None else first
        if best is None or candidate[0] > best[0]:
            best = candidate
        # multiplicative re-weighting: points whose vehicles above them deliver less (edges:
        # part of their dose falls outside) weigh more, flattening the load
        dual = dual * scale / np.maximum(load[nearest], 1e-300 * scale)
    # the re-weighted duals peak between the positions of the rounds (loads 6-7x were found
    # between 2 m positions): the smooth first dual and the best one are both checked finer,
    # and the better certified bound is kept
    done = int(rounds) * int(headings)
    certified = None
    for _, scaled, level in (first,) if best is first else (first, best):
        certificate = certify_dual(
            sensor, points, scaled, bounds, position_spacing=position_spacing,
            headings=int(headings), levels=levels, first_level=level,
        )  # fmt: skip
        done += levels
        if progress is not None:
            progress(done, steps)
        time = float(c_star * scaled.sum() / certificate.scale / n_vehicles)
        if certified is None or time > certified.time:
            certified = PlanarDoseBound(
                time, scaled / certificate.scale, chosen, certificate.scale, certificate
            )
    if progress is not None:
        progress(steps, steps)
    return certified
