"""The dose a straight pass delivers on the plane, tabulated for the lane law (dyncov.laws.lanes).

A vehicle on a straight lane (heading along the lane, speed v) gives a seabed point p the rate
R(o, a, H), where o is p's along-lane offset ahead of the vehicle, a its across-lane offset and
H = z_line - z_p its depth below the vehicles' plane: R depends on r = p - q only. So the dose
still to come from the vehicle's position to the end of the pass, at a constant speed v, is

    (C(o, a, H) - C(o_end, a, H)) / v,     C(o, a, H) = integral from -inf to o of R(t, a, H) dt,

with o_end the point's offset ahead of the pass's end. C(+inf) = D(a, H) is the dose of a
whole pass per unit inverse speed (units of P times m/s). A sensor whose rate depends only on
the direction of r (a beam pattern: the Mills cross's R depends on sin beta = a / rho and
sin alpha = o / rho) has R(o, a, H) = R(o / H, a / H, 1), so

    C(o, a, H) = H C1(o / H, a / H),

and one table of C1 over the normalised offsets serves every depth. C1 is tabulated by the
sensor itself (a virtual vehicle on a track, ``sensor.evaluate``, points 1 m below it) and read
by bilinear interpolation.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from dyncov.errors import DyncovInputError

if TYPE_CHECKING:
    from dyncov.sensor import PlanarSensorModel

RESOLUTION = 0.0025
"""Table spacing of o / H and a / H (the Mills cross's first null is at 0.05: 20 samples)."""
ALONG_REACH = 1.2
"""|o| / H integrated over: beyond it a pass's tail is below 1 % of its dose."""


class LaneDose:
    """C(o, a, H) of a direction-only sensor.

    The table C1 is the attribute ``table``, shape (n_across, n_along), over the normalised
    offsets ``across`` (a / H, from 0 to across_reach) and ``along`` (o / H, from -ALONG_REACH
    to ALONG_REACH), RESOLUTION apart.

    Parameters
    ----------
    sensor : dyncov.PlanarSensorModel
        A planar sensor model (``evaluate(q, psi, points, out_rate=, out_gradient=)``,
        ``line_height``).
    across_reach : float, > 0
        The largest ``|a| / H`` asked for (larger offsets read the edge).
    """

    def __init__(self, sensor: PlanarSensorModel, across_reach: float):
        if not (np.isfinite(across_reach) and across_reach > 0):
            raise DyncovInputError(f"across_reach = {across_reach!r}: must be > 0")
        n_along = 2 * int(np.ceil(ALONG_REACH / RESOLUTION)) + 1
        n_across = int(np.ceil(across_reach / RESOLUTION)) + 1
        self.along = np.linspace(-ALONG_REACH, ALONG_REACH, n_along)
        self.across = np.linspace(0.0, float(across_reach), n_across)
        # a virtual vehicle at q = (-o, 0), heading +x, and points at (0, a, z_line - 1)
        track = np.column_stack((-self.along, np.zeros(n_along)))
        points = np.column_stack(
            (np.zeros(n_across), self.across, np.full(n_across, sensor.line_height - 1.0))
        )
        rate = np.empty((n_along, n_across))
        gradient = np.empty((n_along, 2, n_across))
        sensor.evaluate(track, np.zeros(n_along), points, out_rate=rate, out_gradient=gradient)
        step = self.along[1] - self.along[0]
        cumulative = np.concatenate(
            (np.zeros((1, n_across)), np.cumsum(0.5 * (rate[1:] + rate[:-1]), axis=0))
        )
        self.table = np.ascontiguousarray((step * cumulative).T)  # (n_across, n_along)

    @property
    def reach(self) -> float:
        """``|o| / H`` covered by the table (multiply by H for metres)."""
        return ALONG_REACH

    def full(self, across: ArrayLike, depth: ArrayLike) -> np.ndarray:
        """D(a, H): the dose of a whole pass per unit inverse speed (the table's last column,
        read linearly in a / H: the same value as ``cumulative`` at o = +inf).

        Parameters
        ----------
        across : array_like
            The across-lane offsets a, m (their sign does not matter).
        depth : array_like
            The depths H below the vehicles' plane, m, broadcast against ``across``.

        Returns
        -------
        ndarray
            D(a, H) at the broadcast shape, units of P times m/s.
        """
        across, depth = np.broadcast_arrays(
            np.abs(np.asarray(across, dtype=np.float64)), np.asarray(depth, dtype=np.float64)
        )
        return depth * np.interp(across / depth, self.across, self.table[:, -1])

    def cumulative(self, along: ArrayLike, across: ArrayLike, depth: ArrayLike) -> np.ndarray:
        """C(o, a, H) at broadcast arrays, m (o clipped to the table: 0 behind, D ahead).

        Read by bilinear interpolation of the table in o / H and a / H.

        Parameters
        ----------
        along : array_like
            The along-lane offsets o of the points ahead of the vehicle, m.
        across : array_like
            The across-lane offsets a, m (their sign does not matter).
        depth : array_like
            The depths H below the vehicles' plane, m.

        Returns
        -------
        ndarray
            C(o, a, H) at the broadcast shape, units of P times m/s.
        """
        along, across, depth = np.broadcast_arrays(
            np.asarray(along, dtype=np.float64),
            np.abs(np.asarray(across, dtype=np.float64)),
            np.asarray(depth, dtype=np.float64),
        )
        i0, fi = _cell(self.along, along / depth)
        j0, fj = _cell(self.across, across / depth)
        total = np.zeros(along.shape)
        for dj, wj in ((0, 1.0 - fj), (1, fj)):
            j = j0 + dj
            for di, wi in ((0, 1.0 - fi), (1, fi)):
                total += wj * wi * self.table[j, i0 + di]
        return depth * total


def _cell(axis, values):
    """(index of the cell's lower node, fraction within it), values clipped to the axis."""
    clipped = np.minimum(np.maximum(values, axis[0]), axis[-1])
    index = np.minimum(np.searchsorted(axis, clipped, side="right") - 1, axis.shape[0] - 2)
    fraction = (clipped - axis[index]) / (axis[index + 1] - axis[index])
    return index, fraction
