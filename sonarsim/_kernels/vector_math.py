"""exp and the carrier's (cos, sin) as plain multiply-adds, so that a loop over scatterers
vectorises (libm's scalar exp, sin and cos are about half of an echo kernel's time; numba
vectorises no libm call without SVML). Each is exact to rounding over the range stated:

- bounded_exp(x), -40 <= x <= 1: exp(x / 128)^128 with the Taylor series of degree 13 on
  |x / 128| <= 0.32 (truncation below 2e-18); seven squarings double the relative rounding
  error seven times: below 5e-14 relative (tests/test_imaging_kernels.py).
- near_exp(x), |x| <= 8: exp(|x| / 8)^8 with the Taylor series of degree 17 on
  |x / 8| <= 1 (truncation below 2e-16; all terms positive), inverted for x < 0; three
  squarings: below 3e-15 relative. For ratios that are raised
  to high powers (an echo's envelope step), where bounded_exp's error would compound.
- vector_array_factor(psi, n): sin(n psi) / sin(psi) (beam_pattern.array_factor's value) from
  two phasors, with the same Taylor series within SERIES_BAND of its 0/0 points.
- carrier_phasor(cycles): (cos, sin) of 2 pi cycles for any cycles (|cycles| < 2^52): reduced
  exactly to the fraction f in [-1/2, 1/2], a = 2 pi f / 8, Taylor series of degree 15/16 on
  |a| <= pi / 8 (truncation below 1e-18), three angle doublings: below 2e-15 absolute.
"""

import math

from numba import njit

from sonarsim._kernels._jit import JIT_OPTIONS
from sonarsim._kernels.beam_pattern import SERIES_BAND, axis_series

EXP_LOWEST = -40.0
"""The least argument bounded_exp is exact for."""
NEAR_EXP_REACH = 8.0
"""near_exp is exact for |x| up to this."""

# Taylor coefficients, highest degree first (Horner): exp to degree 13; sin(a) / a and cos(a)
# in a^2 to degrees 15 and 16
EXP_SERIES = tuple(1.0 / math.factorial(k) for k in range(13, -1, -1))
NEAR_EXP_SERIES = tuple(1.0 / math.factorial(k) for k in range(17, -1, -1))
SIN_SERIES = tuple((-1.0) ** k / math.factorial(2 * k + 1) for k in range(7, -1, -1))
COS_SERIES = tuple((-1.0) ** k / math.factorial(2 * k) for k in range(8, -1, -1))


@njit(inline="always", **JIT_OPTIONS)
def _horner(x, coefficients):
    value = 0.0
    for c in coefficients:
        value = value * x + c
    return value


@njit(inline="always", **JIT_OPTIONS)
def _squared_series(x, squarings, coefficients):
    """exp(x) as exp(x / 2^squarings) from the series, squared ``squarings`` times."""
    p = _horner(x * (0.5**squarings), coefficients)
    for _ in range(squarings):
        p = p * p
    return p


@njit(inline="always", **JIT_OPTIONS)
def bounded_exp(x):
    """exp(x) for EXP_LOWEST <= x <= 1 (see the module docstring)."""
    return _squared_series(x, 7, EXP_SERIES)


@njit(inline="always", **JIT_OPTIONS)
def near_exp(x):
    """exp(x) for |x| <= NEAR_EXP_REACH (see the module docstring)."""
    p = _squared_series(abs(x), 3, NEAR_EXP_SERIES)  # a series without cancellation
    return p if x >= 0.0 else 1.0 / p


@njit(inline="always", **JIT_OPTIONS)
def carrier_phasor(cycles):
    """(cos, sin) of 2 pi ``cycles`` (see the module docstring)."""
    a = (cycles - math.floor(cycles + 0.5)) * (math.pi / 4.0)
    a2 = a * a
    s = a * _horner(a2, SIN_SERIES)
    c = _horner(a2, COS_SERIES)
    for _ in range(3):
        s, c = 2.0 * s * c, (c - s) * (c + s)
    return c, s


@njit(inline="always", **JIT_OPTIONS)
def vector_array_factor(psi, n_elements):
    """sin(n psi) / sin(psi) as beam_pattern.array_factor gives it (value only), without
    libm: both sines from carrier_phasor, the series near psi = k pi chosen by a select."""
    k = math.floor(psi / math.pi + 0.5)
    y = psi - k * math.pi
    series, _ = axis_series(y, k, n_elements)
    _, sine = carrier_phasor(psi * (0.5 / math.pi))
    _, sine_n = carrier_phasor(psi * (0.5 * n_elements / math.pi))
    near = abs(y) < SERIES_BAND
    ratio = sine_n / (1.0 if near else sine)  # sine is 0 only within the band
    return series if near else ratio
