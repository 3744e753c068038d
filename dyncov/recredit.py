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

import numpy as np

from dyncov.dose.line import line_grid, rate_table

SPACING = 0.01
"""m, the grid of the dwell record."""


class DwellRecord:
    """Time spent by the fleet at each position of a grid over the line, s.

    Parameters
    ----------
    line_start, line_end : float, m
    spacing : float, m
    """

    def __init__(self, line_start, line_end, spacing=SPACING):
        self.positions = line_grid(line_start, line_end, spacing)
        self.step = float(self.positions[1] - self.positions[0])
        self.time = np.zeros(self.positions.shape[0])

    def add(self, positions, dt):
        """Credit dt (s) to each of ``positions`` (m, on the line)."""
        j = (np.asarray(positions, dtype=np.float64) - self.positions[0]) / self.step
        j = np.clip(j, 0.0, self.positions.shape[0] - 1.0)
        low = np.minimum(j.astype(np.int64), self.positions.shape[0] - 2)
        frac = j - low
        np.add.at(self.time, low, dt * (1.0 - frac))
        np.add.at(self.time, low + 1, dt * frac)

    def coverage(self, sensor, point_x, point_z):
        """P on the domain points from the dwell so far with ``sensor``'s rates (its rate
        table on the whole grid: the front law's pass-dose table is the same one)."""
        return self.time @ rate_table(sensor, point_x, point_z, self.positions)
