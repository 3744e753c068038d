"""What a vehicle can deliver: the rate table S(q, x) on a grid of line positions, the dose of
one pass, and the dwell-time limit of a fleet (a linear programme).

Pass dose. A vehicle moving over the line at speed v(q) gives point x the dose
integral S(q, x) / v(q) dq. At a constant speed v a whole pass gives D(x) / v with
D(x) = integral over the line of S(q, x) dq (units of P times m/s), and what is still to come
when the vehicle is at q, moving in direction s = +-1, is R_s(q, x) / v with
R_+(q, x) = integral from q to line_end, R_-(q, x) = D(x) - R_+(q, x).

Dwell-time limit. Let tau_j >= 0 be the total time any vehicle spends at grid position q_j.
Every point needs sum_j tau_j S(q_j, x) >= C*; a fleet of N vehicles spends N seconds of dwell
per second, so no mission of N vehicles finishes before

    T_LP = min { sum_j tau_j : S^T tau >= C*, tau >= 0 } / N,

travel ignored (scipy.optimize.linprog, HiGHS). The programme is solved on a grid of positions
(default line length / 400, at least 1 cm) against every k-th domain point (so at most about
800 constraints): fewer constraints can only lower the optimum, and on the paper's scenario
the 5 cm position grid is within 0.05 % of the 1 cm one (110.51 s vs 110.47 s for N = 1).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import linprog

from dyncov.errors import DyncovInputError

if TYPE_CHECKING:
    from dyncov.config import ControllerConfig
    from dyncov.domain import Domain
    from dyncov.sensor import SensorModel

CHUNK = 256
"""Vehicle positions evaluated per sensor call (bounds memory)."""


def rate_chunks(
    sensor: SensorModel, point_x: ArrayLike, point_z: ArrayLike, positions: ArrayLike
) -> Iterator[tuple[slice, np.ndarray]]:
    """Yield (slice, S) for chunks of CHUNK positions; S = S(q_j, x_k), shape (chunk, M).

    Parameters
    ----------
    sensor : dyncov.SensorModel
        The sensor model on the line (``evaluate``).
    point_x : array_like, shape (M,)
        The domain points' x, m.
    point_z : array_like, shape (M,)
        The domain points' z, m.
    positions : array_like, shape (n_positions,)
        The vehicle positions q_j, m.

    Yields
    ------
    part : slice
        The positions of the chunk.
    rate : ndarray, shape (chunk, M)
        S(q_j, x_k) for them, P per s.
    """
    positions = np.ascontiguousarray(positions, dtype=np.float64)
    point_x = np.ascontiguousarray(point_x, dtype=np.float64)
    point_z = np.ascontiguousarray(point_z, dtype=np.float64)
    for start in range(0, positions.shape[0], CHUNK):
        chunk = positions[start : start + CHUNK]
        rate = np.empty((chunk.shape[0], point_x.shape[0]))
        gradient = np.empty_like(rate)
        sensor.evaluate(chunk, point_x, point_z, out_rate=rate, out_rate_gradient=gradient)
        yield slice(start, start + chunk.shape[0]), rate


def rate_table(
    sensor: SensorModel, point_x: ArrayLike, point_z: ArrayLike, positions: ArrayLike
) -> np.ndarray:
    """S(q_j, x_k) for every position and point, shape (n_positions, n_points), float64.

    A sensor model that has ``rate_table(point_x, point_z, positions)`` (one that keeps its
    table, e.g. sonarsim's EstimateModel) is asked for it; its table may be read-only.

    Parameters
    ----------
    sensor : dyncov.SensorModel
        The sensor model on the line.
    point_x : array_like, shape (n_points,)
        The domain points' x, m.
    point_z : array_like, shape (n_points,)
        The domain points' z, m.
    positions : array_like, shape (n_positions,)
        The vehicle positions q_j, m.

    Returns
    -------
    ndarray, shape (n_positions, n_points), float64
        S(q_j, x_k), P per s (possibly read-only).
    """
    own_table = getattr(sensor, "rate_table", None)
    if own_table is not None:
        return own_table(point_x, point_z, positions)
    return tabulate_rates(sensor, point_x, point_z, positions)


def tabulate_rates(
    sensor: SensorModel, point_x: ArrayLike, point_z: ArrayLike, positions: ArrayLike
) -> np.ndarray:
    """rate_table evaluated by ``sensor.evaluate``, CHUNK positions at a time.

    Parameters
    ----------
    sensor : dyncov.SensorModel
        The sensor model on the line.
    point_x : array_like, shape (n_points,)
        The domain points' x, m.
    point_z : array_like, shape (n_points,)
        The domain points' z, m.
    positions : array_like, shape (n_positions,)
        The vehicle positions q_j, m.

    Returns
    -------
    ndarray, shape (n_positions, n_points), float64
        S(q_j, x_k), P per s.
    """
    table = np.empty((np.shape(positions)[0], np.shape(point_x)[0]))
    for part, rate in rate_chunks(sensor, point_x, point_z, positions):
        table[part] = rate
    return table


def line_grid(line_start: float, line_end: float, spacing: float) -> np.ndarray:
    """Equally spaced positions from line_start to line_end (both included), m.

    Parameters
    ----------
    line_start : float
        Start of the line, m.
    line_end : float
        End of the line, m.
    spacing : float
        The largest step, m (the step is the line's length over a whole number of steps).

    Returns
    -------
    ndarray, shape (J,)
        The positions, m, J >= 2.
    """
    count = max(2, int(np.ceil((line_end - line_start) / spacing - 1e-9)) + 1)
    return np.linspace(line_start, line_end, count)


def main_lobe(rate: np.ndarray) -> tuple[int, int, int]:
    """(first, axis, last): axis = argmax(rate), the beam's axis on the domain, and the first
    and last index of the contiguous run around it where the rate falls away from the maximum
    on both sides (up to the first local minimum: the first nulls).

    Parameters
    ----------
    rate : ndarray, shape (M,)
        A rate profile S(q, x_k) over the domain points.

    Returns
    -------
    first : int
        The first index of the main lobe.
    axis : int
        argmax(rate).
    last : int
        The last index of the main lobe.
    """
    peak = int(np.argmax(rate))
    left = np.flatnonzero(np.diff(rate[: peak + 1]) <= 0)
    first = int(left[-1]) + 1 if left.size else 0
    right = np.flatnonzero(np.diff(rate[peak:]) >= 0)
    last = peak + int(right[0]) if right.size else rate.shape[0] - 1
    return first, peak, last


class PassDose:
    """S, D and R_+ of the module docstring on a grid of line positions.

    Parameters
    ----------
    domain : dyncov.Domain
        The seabed curve (its points).
    sensor : dyncov.SensorModel
        The sensor model on the line (or one that keeps its own ``rate_table``).
    line_start : float
        Start of the vehicles' line, m.
    line_end : float
        End of the vehicles' line, m.
    spacing : float
        Grid step of the positions, m, > 0 (default 1 cm).

    Notes
    -----
    The tables are these attributes:

    ``positions`` : ndarray, shape (J,)
        The grid positions q_j, m.
    ``point_x`` : ndarray, shape (M,)
        The domain points, m.
    ``rate`` : ndarray, shape (J, M), float32
        S(q_j, x_k), P per s.
    ``ahead`` : ndarray, shape (J, M)
        R_+(q_j, x_k), P m/s.
    ``total`` : ndarray, shape (M,)
        D(x_k), P m/s.

    :meth:`pace` adds the paced tables ``pace_speed``, ``paced_ahead`` and ``paced_total``.
    """

    def __init__(
        self,
        domain: Domain,
        sensor: SensorModel,
        line_start: float,
        line_end: float,
        *,
        spacing: float = 0.01,
    ):
        if not (np.isfinite(spacing) and spacing > 0):
            raise DyncovInputError(f"spacing = {spacing!r}: must be > 0 m")
        self.positions = line_grid(line_start, line_end, spacing)
        self.point_x = np.asarray(domain.x, dtype=np.float64)
        self.step = float(self.positions[1] - self.positions[0])
        rate = rate_table(sensor, domain.x, domain.z, self.positions)
        self.ahead = self._to_line_end(rate)
        self.total = self.ahead[0].copy()
        self.rate = rate.astype(np.float32)
        self._lobes = None  # (J, 2) first and last index of each position's main lobe

    def _to_line_end(self, integrand):
        """Trapezoid integral over q from q_j to the line's end of ``integrand`` (J, M) on the
        grid positions, accumulated from the end."""
        segment = 0.5 * self.step * (integrand[:-1] + integrand[1:])
        ahead = np.zeros_like(integrand)
        # row by row: the same sums as np.cumsum over axis 0, about 7x faster on (2001, 2001)
        for j in range(segment.shape[0] - 1, -1, -1):
            np.add(ahead[j + 1], segment[j], out=ahead[j])
        return ahead

    def _span(self, table, start, end, columns):
        """|table(start) - table(end)| at ``columns``, the rows interpolated linearly in q: the
        integral from ``start`` to ``end`` for a table of integrals to the line's end."""
        a, fa = self._row(start)
        b, fb = self._row(end)
        at_start = (1.0 - fa) * table[a, columns] + fa * table[a + 1, columns]
        at_end = (1.0 - fb) * table[b, columns] + fb * table[b + 1, columns]
        return np.abs(at_start - at_end)

    def _row(self, q):
        j = (q - self.positions[0]) / self.step
        j = min(max(j, 0.0), self.positions.shape[0] - 1.0)
        low = min(int(j), self.positions.shape[0] - 2)
        return low, j - low

    def pace(self, speed: ArrayLike, c_star: float, needed: np.ndarray) -> None:
        """Adopt the pace v_p(q_j) = ``speed`` (m/s, on ``positions``), rescaled so that one whole
        pass at it gives the median needed point C*, and tabulate B_+(q_j, x_k), the dose a
        pass at that pace gives x_k from q_j to the line's end (P).

        Sets ``pace_speed`` (shape (J,), m/s: v_p), ``paced_ahead`` (shape (J, M), float32:
        B_+, P) and ``paced_total`` (shape (M,): B_full, P).

        Parameters
        ----------
        speed : array_like, shape (J,)
            The pace's shape, m/s, on ``positions`` (e.g. :func:`one_pass_speed`).
        c_star : float
            The required coverage C* (units of P).
        needed : ndarray of bool, shape (M,)
            The points that need coverage; their median sets the scale.
        """
        dwell = 1.0 / np.asarray(speed, dtype=np.float64)
        ahead = self._to_line_end(self.rate.astype(np.float64) * dwell[:, None])
        factor = c_star / float(np.median(ahead[0][needed]))
        self.pace_speed = np.asarray(speed, dtype=np.float64) / factor
        self.paced_ahead = (ahead * factor).astype(np.float32)
        self.paced_total = self.paced_ahead[0].astype(np.float64)

    def pace_at(self, q: ArrayLike) -> float | np.ndarray:
        """v_p(q), m/s (q a float or an array), with 1 / v_p interpolated linearly between the
        grid positions, so that crossing a cell at the pace takes the time the tables'
        trapezoid rule gives it.

        Parameters
        ----------
        q : float or array_like
            Positions on the line, m.

        Returns
        -------
        float or ndarray
            v_p(q), m/s, shaped as ``q``.
        """
        return 1.0 / np.interp(q, self.positions, 1.0 / self.pace_speed)

    def paced_between(self, start: float, end: float, columns: np.ndarray | slice) -> np.ndarray:
        """Dose a pass at the pace gives the points ``columns`` from ``start`` to ``end``, P.

        Parameters
        ----------
        start : float
            Where the pass starts, m.
        end : float
            Where it ends, m (either side of ``start``).
        columns : ndarray of int, or slice
            The domain points asked for.

        Returns
        -------
        ndarray
            The dose, P, one per point of ``columns``.
        """
        return self._span(self.paced_ahead, start, end, columns)

    def between(self, start: float, end: float) -> np.ndarray:
        """Integral of S(q, x) over q from ``start`` to ``end`` for every domain point, P m/s
        (the dose of a crossing at speed v is this / v).

        Parameters
        ----------
        start : float
            Where the crossing starts, m.
        end : float
            Where it ends, m (either side of ``start``).

        Returns
        -------
        ndarray, shape (M,)
            The integral, P m/s.
        """
        return self._span(self.ahead, start, end, slice(None))

    def main_lobes(self) -> np.ndarray:
        """(J, 2) int: the first and last domain index of the main lobe of S(q_j, .) for every
        grid position (main_lobe), computed once.

        Returns
        -------
        ndarray, shape (J, 2), int64
            first and last of :func:`main_lobe` for every grid position.
        """
        if self._lobes is None:
            self._lobes = np.array([main_lobe(row)[::2] for row in self.rate], dtype=np.int64)
        return self._lobes

    def rate_at(self, q: float) -> np.ndarray:
        """S(q, x) for every domain point at the grid position nearest q, float32.

        Parameters
        ----------
        q : float
            A position on the line, m.

        Returns
        -------
        ndarray, shape (M,), float32
            S(q_j, x) at the grid position q_j nearest q, P per s.
        """
        low, frac = self._row(q)
        return self.rate[low + (1 if frac >= 0.5 else 0)]


@dataclass(frozen=True)
class DoseProgramme:
    """The data of a dwell-time programme: what each grid position gives each point that still
    needs dose, and what it needs.

    Attributes
    ----------
    positions : ndarray, shape (J,)
        The grid of the dwell positions, m.
    rates : ndarray, shape (J, K)
        S(q_j, x_k) at the constraint points, P per s.
    need : ndarray, shape (K,)
        What each constraint point still needs, units of P (> 0; K = 0 when nothing does).
    """

    positions: np.ndarray
    rates: np.ndarray
    need: np.ndarray


def dose_programme(
    domain: Domain,
    sensor: SensorModel,
    config: ControllerConfig,
    *,
    position_spacing: float | None = None,
    max_constraints: int = 800,
    delivered: ArrayLike | None = None,
) -> DoseProgramme:
    """The positions, rates and needs of the dwell-time programme (module docstring).

    Parameters
    ----------
    domain : dyncov.Domain
        The seabed curve; its points of positive weight are the constraints.
    sensor : dyncov.SensorModel
        The sensor model on the line.
    config : dyncov.ControllerConfig
        The controller settings read: c_star, line_start, line_end.
    position_spacing : float or None
        Grid of the dwell positions, m (None: line length / 400, at least 0.01 m).
    max_constraints : int
        The points are subsampled to at most about this many.
    delivered : array_like, shape (M,), or None
        Dose already delivered at each domain point (units of P, finite, >= 0); the
        programme asks for max(C* - delivered, 0) there. None: nothing delivered.

    Returns
    -------
    DoseProgramme
        The programme's data (no constraint point when nothing is left to deliver).
    """
    length = config.line_end - config.line_start
    spacing = position_spacing or max(0.01, length / 400)
    positions = line_grid(config.line_start, config.line_end, spacing)
    need = np.full(domain.x.shape[0], float(config.c_star))
    if delivered is not None:
        delivered = np.asarray(delivered, dtype=np.float64)
        if delivered.shape != domain.x.shape or not np.all(np.isfinite(delivered)):
            raise DyncovInputError(
                f"delivered: must be a finite array of shape {domain.x.shape} (one dose per "
                f"domain point), got shape {delivered.shape}"
            )
        need = np.maximum(need - delivered, 0.0)
    needed = np.flatnonzero((domain.weights > 0) & (need > 0))
    if needed.size == 0:
        return DoseProgramme(positions, np.zeros((positions.shape[0], 0)), np.zeros(0))
    stride = max(1, int(np.ceil(needed.shape[0] / max_constraints)))
    rows = needed[::stride]
    if rows[-1] != needed[-1]:
        rows = np.append(rows, needed[-1])
    table = rate_table(sensor, domain.x[rows], domain.z[rows], positions)
    return DoseProgramme(positions, table, need[rows])


@dataclass(frozen=True)
class DwellLimit:
    """The dwell-time limit of the module docstring.

    Attributes
    ----------
    time : float
        T_LP for ``n_vehicles``, s.
    total_dwell : float
        The optimum of the programme, s (T_LP for one vehicle).
    n_vehicles : int
        Number of vehicles N.
    positions : ndarray, shape (J,)
        The grid of the dwell positions, m.
    dwell : ndarray, shape (J,)
        The optimal dwell times tau_j on the grid, s.
    """

    time: float
    total_dwell: float
    n_vehicles: int
    positions: np.ndarray
    dwell: np.ndarray


def dwell_time_limit(
    domain: Domain,
    sensor: SensorModel,
    config: ControllerConfig,
    n_vehicles: int,
    *,
    position_spacing: float | None = None,
    max_constraints: int = 800,
    delivered: ArrayLike | None = None,
) -> DwellLimit:
    """T_LP, the least time in which ``n_vehicles`` can deliver C* to every point of ``domain``
    (or, with ``delivered``, what C* still needs beyond a dose already delivered).

    Transit is free in this programme (a vehicle dwells anywhere at once), so T_LP is a lower
    bound on any mission's time to cover; with ``delivered`` it bounds the time still to go
    (the remaining-work limit after a fault: the dose P(t_f) the fleet had delivered when a
    vehicle was lost).

    Parameters
    ----------
    domain : dyncov.Domain
        The seabed curve; its points of positive weight are the constraints.
    sensor : dyncov.SensorModel
        The sensor model on the line.
    config : dyncov.ControllerConfig
        The controller settings read: c_star, line_start, line_end.
    n_vehicles : int, >= 1
        Number of vehicles N.
    position_spacing : float or None
        Grid of the dwell positions, m (None: the default, line length / 400, at least
        0.01 m).
    max_constraints : int
        The points are subsampled to at most about this many.
    delivered : array_like, shape (M,), or None
        Dose already delivered at each domain point (units of P, finite, >= 0); the
        programme asks for max(C* - delivered, 0) there. None: nothing delivered.

    Returns
    -------
    DwellLimit
        T_LP and the optimal dwell (all zero when nothing is left to deliver).
    """
    if isinstance(n_vehicles, bool) or not isinstance(n_vehicles, (int, np.integer)):
        raise DyncovInputError(f"n_vehicles = {n_vehicles!r}: must be an integer >= 1")
    if n_vehicles < 1:
        raise DyncovInputError(f"n_vehicles = {n_vehicles!r}: must be >= 1")
    programme = dose_programme(
        domain,
        sensor,
        config,
        position_spacing=position_spacing,
        max_constraints=max_constraints,
        delivered=delivered,
    )
    positions = programme.positions
    if programme.need.size == 0:
        return DwellLimit(0.0, 0.0, int(n_vehicles), positions, np.zeros(positions.shape[0]))
    total, dwell = least_dwell(programme)
    return DwellLimit(
        time=total / int(n_vehicles),
        total_dwell=total,
        n_vehicles=int(n_vehicles),
        positions=positions,
        dwell=dwell,
    )


def least_dwell(programme: DoseProgramme) -> tuple[float, np.ndarray]:
    """The transit-free programme's optimum: the least total dwell that delivers the need.

    Parameters
    ----------
    programme : DoseProgramme
        The positions, rates and needs (at least one constraint point).

    Returns
    -------
    tuple of (float, ndarray)
        The least total dwell, s, and the dwell at each grid position, s.
    """
    solution = linprog(
        np.ones(programme.positions.shape[0]),
        A_ub=-programme.rates.T,
        b_ub=-programme.need,
        bounds=(0, None),
        method="highs",
    )
    if solution.status != 0:
        raise DyncovInputError(
            f"the dwell-time programme has no solution ({solution.message}): some point "
            "receives no coverage from any position on the line"
        )
    return float(solution.fun), np.asarray(solution.x)


def one_pass_speed(
    domain: Domain,
    sensor: SensorModel,
    config: ControllerConfig,
    *,
    dose: PassDose | None = None,
    iterations: int = 8,
) -> tuple[np.ndarray, np.ndarray]:
    """(q, v(q)), m and m/s: the speed profile at which one pass over the whole line gives
    every point at least C*.

    From v = D(q) / C*, v(q) is multiplied by P(q) / C* (P by quadrature on the grid)
    ``iterations`` times, then scaled so that min P = C*; capped at config.max_speed. Used
    by the lawnmower (as its plan) and the front law (as its pace on fresh ground).

    Parameters
    ----------
    domain : dyncov.Domain
        The seabed curve; its points of positive weight must get C*.
    sensor : dyncov.SensorModel
        The sensor model on the line (not read when ``dose`` is given).
    config : dyncov.ControllerConfig
        The controller settings read: c_star, max_speed, line_start, line_end.
    dose : PassDose or None
        The pass-dose tables of ``domain`` and ``sensor``, or None to build them (PassDose
        on [line_start, line_end]).
    iterations : int
        Number of corrections by P(q) / C*.

    Returns
    -------
    q : ndarray, shape (J,)
        The grid positions of ``dose``, m.
    speed : ndarray, shape (J,)
        v(q), m/s.
    """
    dose = dose or PassDose(domain, sensor, config.line_start, config.line_end)
    rate = dose.rate.astype(np.float64)
    weights = np.full(dose.positions.shape[0], dose.step)
    weights[[0, -1]] *= 0.5
    needed = domain.weights > 0
    speed = np.maximum(np.interp(dose.positions, domain.x, dose.total) / config.c_star, 1e-9)
    limit = config.max_speed if config.max_speed is not None else np.inf
    for _ in range(iterations):
        coverage = (weights / speed) @ rate
        speed = np.minimum(
            speed * np.interp(dose.positions, domain.x, coverage) / config.c_star, limit
        )
    coverage = (weights / speed) @ rate
    # 0.1 % margin for the difference between the quadrature and the Euler steps
    speed = np.minimum(speed * 0.999 * float(np.min(coverage[needed])) / config.c_star, limit)
    return dose.positions, speed
