"""The transmitted pulse s(t): a Gaussian-windowed tone burst (docs/model.md §4 default).

s(t) = exp(-t^2 / (2 sigma^2)) cos(2 pi f0 t), centred on t = 0. Its amplitude spectrum is a
Gaussian around f0 with -6 dB full width B = sqrt(2 ln 2) / (pi sigma), so the range
resolution is c / (2 B). Default: f0 = 500 kHz, B = 100 kHz (20 % fractional bandwidth,
sigma = 3.75 us, -6 dB envelope duration 8.8 us = 4.4 cycles, range resolution 7.5 mm).
"""

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from sonarsim.checks import positive_real
from sonarsim.errors import SonarsimInputError

SPAN_SIGMAS = 4.0
"""The pulse is truncated at +-4 sigma (the envelope is -69 dB there)."""


@dataclass(frozen=True)
class ToneBurst:
    """Gaussian-windowed tone burst.

    Parameters
    ----------
    frequency : float, default 500e3
        Carrier f0, Hz.
    bandwidth : float, default 100e3
        -6 dB full width B of the amplitude spectrum, Hz (< 2 f0).
    """

    frequency: float = 500e3
    bandwidth: float = 100e3

    def __post_init__(self):
        for name in ("frequency", "bandwidth"):
            positive_real(name, getattr(self, name), "Hz")
        if self.bandwidth >= 2 * self.frequency:
            raise SonarsimInputError(
                f"bandwidth = {self.bandwidth!r}: must be below 2 x frequency for a band-pass pulse"
            )

    @property
    def sigma(self) -> float:
        """Standard deviation of the Gaussian envelope, s."""
        return math.sqrt(2 * math.log(2)) / (math.pi * self.bandwidth)

    @property
    def half_span(self) -> float:
        """Half of the truncated pulse's duration, s."""
        return SPAN_SIGMAS * self.sigma

    @property
    def cycles(self) -> float:
        """Carrier cycles within the envelope's -6 dB duration."""
        return 2 * self.sigma * math.sqrt(2 * math.log(2)) * self.frequency

    def range_resolution(self, sound_speed: float) -> float:
        """The range resolution c / (2 B), m.

        Parameters
        ----------
        sound_speed : float
            Sound speed c, m/s.

        Returns
        -------
        float
            c / (2 B), m.
        """
        return sound_speed / (2 * self.bandwidth)

    def analytic(self, t: ArrayLike) -> np.ndarray:
        """exp(-t^2/2 sigma^2) exp(i 2 pi f0 t) at times ``t`` (s); zero beyond +-4 sigma.

        Parameters
        ----------
        t : array_like
            Times relative to the pulse's centre, s.

        Returns
        -------
        ndarray
            The analytic pulse, complex128, dimensionless (unit peak), of the shape of ``t``.
        """
        t = np.asarray(t, dtype=np.float64)
        value = np.exp(-0.5 * (t / self.sigma) ** 2 + 2j * np.pi * self.frequency * t)
        return np.where(np.abs(t) <= self.half_span, value, 0.0)

    def __call__(self, t: ArrayLike) -> np.ndarray:
        """s(t), the real pulse."""
        return self.analytic(t).real
