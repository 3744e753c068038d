"""The domain D: a curve (the seabed) sampled at points, with trapezoid weights and density."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from dyncov._validate import finite_vector
from dyncov.errors import DyncovInputError


def trapezoid_weights(x: ArrayLike) -> np.ndarray:
    """Weights w such that sum(w * f(x)) is the trapezoid rule for the integral of f over x.

    Parameters
    ----------
    x : array_like, shape (n_points,)
        The sample positions, m, strictly increasing (at least 2 of them).

    Returns
    -------
    ndarray, shape (n_points,)
        The weights, m. Their sum is x[-1] - x[0].
    """
    x = finite_vector(x, "x")
    if x.shape[0] < 2:
        raise DyncovInputError("a domain needs at least 2 points")
    gaps = np.diff(x)
    if np.any(gaps <= 0):
        raise DyncovInputError("domain x must be strictly increasing")
    weights = np.zeros_like(x)
    weights[:-1] += 0.5 * gaps
    weights[1:] += 0.5 * gaps
    return weights


@dataclass(frozen=True)
class Domain:
    """A sampled domain curve z(x) beneath the vehicles' line.

    Integrals over D are taken over the projected length dx (paper §5: "l = 20 m").

    The arrays are stored as read-only float64 vectors, and ``weights`` (shape (n_points,),
    m) holds the trapezoid weights times the density, so that sum(weights * f) is the
    integral of f phi over D.

    Parameters
    ----------
    x : ndarray, shape (n_points,)
        Positions of the points along the vehicles' line, m, strictly increasing.
    z : ndarray, shape (n_points,)
        Elevation of the curve at each point, m (z up).
    density : ndarray, shape (n_points,), or None
        The weighting phi, >= 0 and positive somewhere; None (the default) weighs every
        point 1.
    """

    x: np.ndarray
    z: np.ndarray
    density: np.ndarray | None = None
    weights: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        x = finite_vector(self.x, "domain x")
        z = finite_vector(self.z, "domain z", length=x.shape[0])
        if self.density is None:
            density = np.ones_like(x)
        else:
            density = finite_vector(self.density, "domain density", length=x.shape[0])
            if np.any(density < 0):
                raise DyncovInputError("domain density must be >= 0 everywhere")
            if not np.any(density > 0):
                raise DyncovInputError("domain density is zero everywhere: nothing to cover")
        for name, value in (("x", x), ("z", z), ("density", density)):
            value.setflags(write=False)
            object.__setattr__(self, name, value)
        weights = trapezoid_weights(x) * density
        weights.setflags(write=False)
        object.__setattr__(self, "weights", weights)

    @property
    def size(self) -> int:
        """Number of domain points."""
        return self.x.shape[0]

    @property
    def length(self) -> float:
        """Projected length l of the domain, m."""
        return float(self.x[-1] - self.x[0])

    @property
    def weighted_length(self) -> float:
        """Integral of the density over D, m (= length when phi = 1)."""
        return float(self.weights.sum())
