"""Small input checks shared by dyncov's public functions."""

import numpy as np

from dyncov.errors import DyncovInputError


def finite_vector(values, name, *, length=None):
    """Return ``values`` as a contiguous float64 vector, or raise naming ``name``."""
    array = np.ascontiguousarray(values, dtype=np.float64)
    if array.ndim != 1:
        raise DyncovInputError(f"{name} must be 1-D, got shape {array.shape}")
    if length is not None and array.shape[0] != length:
        raise DyncovInputError(f"{name} must have length {length}, got {array.shape[0]}")
    if not np.all(np.isfinite(array)):
        raise DyncovInputError(f"{name} contains NaN or infinite values")
    return array
