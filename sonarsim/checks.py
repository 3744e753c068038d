"""Checks of single configuration values shared by sonarsim's config classes.

A "real number" is any ``numbers.Real`` that is not a bool: Python int and float and the
NumPy scalars (np.float32, np.int64, ...) alike, so that values computed with NumPy are
accepted as they are.
"""

import math
import numbers
from collections.abc import Sequence

import numpy as np

from sonarsim.errors import SonarsimInputError


def is_real(value: object) -> bool:
    """True for a real number that is not a bool (NumPy scalars included).

    Parameters
    ----------
    value : object
        The value to test.

    Returns
    -------
    bool
        True for a ``numbers.Real`` that is not a bool.
    """
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def is_integer(value: object) -> bool:
    """True for an integer that is not a bool (NumPy integers included).

    Parameters
    ----------
    value : object
        The value to test.

    Returns
    -------
    bool
        True for a ``numbers.Integral`` that is not a bool.
    """
    return isinstance(value, numbers.Integral) and not isinstance(value, bool)


def positive_real(name: str, value: object, unit: str = "") -> float:
    """``value`` as a float, or SonarsimInputError unless it is a finite real number > 0.

    Parameters
    ----------
    name : str
        The value's name, as the message says it.
    value : object
        The value to check.
    unit : str
        Its unit, named in the message ("" for none).

    Returns
    -------
    float
        ``value``, in its unit.

    Raises
    ------
    SonarsimInputError
        ``value`` is not a finite real number > 0.
    """
    if not (is_real(value) and math.isfinite(value) and value > 0):
        suffix = f" ({unit})" if unit else ""
        raise SonarsimInputError(f"{name} = {value!r}: must be a finite number > 0{suffix}")
    return float(value)


def nonnegative_real(name: str, value: object, rule: str = "") -> float:
    """``value`` as a float, or SonarsimInputError unless it is a finite real number >= 0.

    Parameters
    ----------
    name : str
        The value's name, as the message says it.
    value : object
        The value to check.
    rule : str
        Words appended to the message's rule ("" for none).

    Returns
    -------
    float
        ``value``, in its unit.

    Raises
    ------
    SonarsimInputError
        ``value`` is not a finite real number >= 0.
    """
    if not (is_real(value) and math.isfinite(value) and value >= 0):
        raise SonarsimInputError(f"{name} = {value!r}: must be a finite number >= 0{rule}")
    return float(value)


def integer_at_least(name: str, value: object, low: int) -> int:
    """``value`` as an int, or SonarsimInputError unless it is an integer >= ``low``.

    Parameters
    ----------
    name : str
        The value's name, as the message says it.
    value : object
        The value to check.
    low : int
        The least value allowed.

    Returns
    -------
    int
        ``value``.

    Raises
    ------
    SonarsimInputError
        ``value`` is not an integer >= ``low``.
    """
    if not (is_integer(value) and value >= low):
        raise SonarsimInputError(f"{name} = {value!r}: must be an integer >= {low}")
    return int(value)


def writeable_output(name: str, out: object, shape: Sequence[int]) -> None:
    """SonarsimInputError unless ``out`` is a writeable C-contiguous float64 array of
    ``shape`` (a kernel writing into anything else would fail or corrupt memory).

    Parameters
    ----------
    name : str
        The array's name, as the message says it.
    out : object
        The output array to check.
    shape : sequence of int
        The shape it must have.

    Raises
    ------
    SonarsimInputError
        ``out`` is not a writeable C-contiguous float64 ndarray of ``shape``.
    """
    if (
        not isinstance(out, np.ndarray)
        or out.shape != tuple(shape)
        or out.dtype != np.float64
        or not out.flags.c_contiguous
        or not out.flags.writeable
    ):
        raise SonarsimInputError(
            f"{name} must be a writeable C-contiguous float64 array of shape {tuple(shape)}, "
            f"got {getattr(out, 'dtype', type(out).__name__)} {getattr(out, 'shape', '')}"
        )
