"""The transmitted pulse s(t): a Gaussian-windowed tone burst (MODEL.md §4 default).

s(t) = exp(-t^2 / (2 sigma^2)) cos(2 pi f0 t), centred on t = 0. Its amplitude spectrum is a
Gaussian around f0 with -6 dB full width B = sqrt(2 ln 2) / (pi sigma), so the range
resolution is c / (2 B). Default: f0 = 500 kHz, B = 100 kHz (20 % fractional bandwidth,
sigma = 3.75 us, -6 dB envelope duration 8.8 us = 4.4 cycles, range resolution 7.5 mm).
"""

import math
from dataclasses import dataclass

import numpy as np

from sonarsim.checks import positive_real
from sonarsim.errors import SonarsimInputError

SPAN_SIGMAS = 4.0
"""The pulse is truncated at +-4 sigma (the envelope is -69 dB there)."""


@dataclass(frozen=True)
class ToneBurst:
    """Gaussian-windowed tone burst.

    Parameters
    ----------
    frequency : float, Hz, carrier f0
    bandwidth : float, Hz, -6 dB full width B of the amplitude spectrum (< 2 f0)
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
    def sigma(self):
        """Standard deviation of the Gaussian envelope, s."""
        return math.sqrt(2 * math.log(2)) / (math.pi * self.bandwidth)

    @property
    def half_span(self):
        """Half of the truncated pulse's duration, s."""
        return SPAN_SIGMAS * self.sigma

    @property
    def cycles(self):
        """Carrier cycles within the envelope's -6 dB duration."""
        return 2 * self.sigma * math.sqrt(2 * math.log(2)) * self.frequency

    def range_resolution(self, sound_speed):
        """c / (2 B), m."""
        return sound_speed / (2 * self.bandwidth)

    def analytic(self, t):
        """exp(-t^2/2 sigma^2) exp(i 2 pi f0 t) at times ``t`` (s); zero beyond +-4 sigma."""
        t = np.asarray(t, dtype=np.float64)
        value = np.exp(-0.5 * (t / self.sigma) ** 2 + 2j * np.pi * self.frequency * t)
        return np.where(np.abs(t) <= self.half_span, value, 0.0)

    def __call__(self, t):
        """s(t), the real pulse."""
        return self.analytic(t).real
