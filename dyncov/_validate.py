"""Small input checks shared by dyncov's public functions."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from dyncov.errors import DyncovInputError


def finite_vector(values: ArrayLike, name: str, *, length: int | None = None) -> np.ndarray:
    """Return ``values`` as a contiguous float64 vector, or raise naming ``name``.

    Parameters
    ----------
    values : array_like, shape (n,)
        The values to check.
    name : str
        What they are, for the error message.
    length : int or None
        The length they must have (None: any).

    Returns
    -------
    ndarray, shape (n,), float64
        ``values``, contiguous (a view where no conversion was needed).

    Raises
    ------
    DyncovInputError
        If ``values`` is not 1-D, has the wrong length or holds NaN or infinite values.
    """
    array = np.ascontiguousarray(values, dtype=np.float64)
    if array.ndim != 1:
        raise DyncovInputError(f"{name} must be 1-D, got shape {array.shape}")
    if length is not None and array.shape[0] != length:
        raise DyncovInputError(f"{name} must have length {length}, got {array.shape[0]}")
    if not np.all(np.isfinite(array)):
        raise DyncovInputError(f"{name} contains NaN or infinite values")
    return array
