"""The seabed as point scatterers (docs/model.md §4; issue: signal-level imaging).

Scatterers are laid along the seabed curve at equal arc-length spacing, default lambda/2
(1.5 mm at 500 kHz): five or more per range-resolution cell (7.5 mm) at any incidence, so
speckle is fully developed and the discrete sum has no grating structure inside the array's
field of view. Reflectivities are circular complex Gaussian (speckle) scaled by
sqrt(spacing), so the echo level does not depend on the sampling density.
"""

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from sonarsim.errors import SonarsimInputError


def seabed_scatterers(
    x_range: tuple[float, float],
    elevation: Callable[[np.ndarray], ArrayLike],
    *,
    spacing: float,
    rng: np.random.Generator,
    n_fine: int = 20001,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Scatterer positions along z = elevation(x) and their complex reflectivities.

    Parameters
    ----------
    x_range : tuple of two float
        Horizontal extent (low, high), m, low < high.
    elevation : callable
        The seabed curve, x (m) -> z (m), on arrays.
    spacing : float
        Arc length between scatterers, m.
    rng : numpy.random.Generator
        The generator of the speckle (reproducible speckle).
    n_fine : int, default 20001
        Points of the polyline used to measure arc length.

    Returns
    -------
    x : ndarray, shape (M,)
        Horizontal positions of the scatterers, m.
    z : ndarray, shape (M,)
        Their elevations, m.
    reflectivity : ndarray, shape (M,)
        Complex reflectivities, complex128, ``E|C|^2`` = spacing (m).
    """
    low, high = float(x_range[0]), float(x_range[1])
    if not (np.isfinite(low) and np.isfinite(high) and high > low):
        raise SonarsimInputError(f"x_range = {x_range!r}: must be two finite numbers, low < high")
    if not (np.isfinite(spacing) and spacing > 0):
        raise SonarsimInputError(f"spacing = {spacing!r}: must be > 0 m")
    fine_x = np.linspace(low, high, n_fine)
    fine_z = np.asarray(elevation(fine_x), dtype=np.float64)
    arc = np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(fine_x), np.diff(fine_z)))))
    count = int(arc[-1] // spacing) + 1
    if count > 50_000_000:
        raise SonarsimInputError(f"spacing = {spacing!r}: {count} scatterers is too many")
    s = (np.arange(count) + 0.5) * (arc[-1] / count)
    x = np.interp(s, arc, fine_x)
    z = np.asarray(elevation(x), dtype=np.float64)
    scale = np.sqrt(arc[-1] / count / 2.0)
    reflectivity = scale * (rng.standard_normal(count) + 1j * rng.standard_normal(count))
    return x, z, reflectivity
