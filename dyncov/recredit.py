"""Coverage re-credited on a sensor's latest seabed estimate.

A sensor that learns the seabed as it goes (sonarsim's ImagingSensor) credits each step's
coverage with the rates of the estimate it had at that step; a point covered early on a wrong
estimate stays credited after the estimate has improved. When the estimate changes, the fleet
loop recomputes P from where the vehicles have been instead:

    P(x) = sum_j T_j S(q_j, x) on the latest estimate,

with T_j the time the vehicles spent near grid position q_j (each step's dt is split linearly
between the two grid positions around the vehicle, so a vehicle moving across a cell is
credited as at its actual position to second order in the grid step).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from dyncov.dose.line import line_grid, rate_table

if TYPE_CHECKING:
    from dyncov.sensor import SensorModel

SPACING = 0.01
"""m, the grid of the dwell record."""


class DwellRecord:
    """Time spent by the fleet at each position of a grid over the line, s.

    The grid is the attribute ``positions`` (m) and the time at each of its positions the
    attribute ``time`` (s), zero at first.

    Parameters
    ----------
    line_start : float
        Start of the vehicles' line, m.
    line_end : float
        End of the vehicles' line, m.
    spacing : float
        Step of the grid, m (default SPACING, 1 cm).
    """

    def __init__(self, line_start: float, line_end: float, spacing: float = SPACING):
        self.positions = line_grid(line_start, line_end, spacing)
        self.step = float(self.positions[1] - self.positions[0])
        self.time = np.zeros(self.positions.shape[0])

    def add(self, positions: ArrayLike, dt: float) -> None:
        """Credit dt (s) to each of ``positions`` (m, on the line).

        Parameters
        ----------
        positions : array_like, shape (n_vehicles,)
            Where the vehicles are, m, on the line; each one's dt is split linearly between
            the two grid positions around it.
        dt : float
            The time spent there, s.
        """
        j = (np.asarray(positions, dtype=np.float64) - self.positions[0]) / self.step
        j = np.clip(j, 0.0, self.positions.shape[0] - 1.0)
        low = np.minimum(j.astype(np.int64), self.positions.shape[0] - 2)
        frac = j - low
        np.add.at(self.time, low, dt * (1.0 - frac))
        np.add.at(self.time, low + 1, dt * frac)

    def coverage(self, sensor: SensorModel, point_x: ArrayLike, point_z: ArrayLike) -> np.ndarray:
        """P on the domain points from the dwell so far with ``sensor``'s rates.

        The rates are the sensor's rate table on the whole grid (dyncov.dose.line.rate_table):
        the front law's pass-dose table is the same one.

        Parameters
        ----------
        sensor : SensorModel
            The sensor model whose rates credit the dwell (its latest estimate).
        point_x : array_like, shape (n_points,)
            The domain points' x, m.
        point_z : array_like, shape (n_points,)
            The domain points' z, m.

        Returns
        -------
        ndarray, shape (n_points,)
            P(x) = sum_j T_j S(q_j, x), units of P.
        """
        return self.time @ rate_table(sensor, point_x, point_z, self.positions)
