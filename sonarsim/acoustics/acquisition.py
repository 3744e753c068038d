"""What a ping is acquired with: the receiving array, the medium and the transmitted pulse.

One object carries them, so synthesis, beamforming, detection and the ping read the sound
speed, the absorption and the pulse from one place (the array's sound speed is the medium's:
``LineArray`` holds it because the beam pattern of eq. 3 needs it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol

import numpy as np
from numpy.typing import ArrayLike

from sonarsim._kernels.echoes import Recording
from sonarsim.acoustics.absorption import francois_garrison
from sonarsim.acoustics.array import LineArray
from sonarsim.acoustics.pulse import ToneBurst
from sonarsim.checks import nonnegative_real
from sonarsim.errors import SonarsimInputError

if TYPE_CHECKING:
    from sonarsim.acoustics.array import Elements


class PulseSettings(Protocol):
    """What an acquisition reads of a ping's processing (a sonarsim.ping.PingConfig has it).

    Attributes
    ----------
    bandwidth : float
        The tone burst's -6 dB bandwidth, Hz.
    absorption_db_per_m : float or None
        The absorption, dB/m (None: Francois-Garrison at the carrier).
    """

    bandwidth: float
    absorption_db_per_m: float | None


@dataclass(frozen=True)
class Acquisition:
    """The array in its medium, and the pulse it transmits.

    Parameters
    ----------
    array : LineArray or None
        The receiving array (None, the default: the paper's 40 elements, 1.5 mm, 500 kHz,
        1500 m/s); its sound speed is the medium's, m/s.
    pulse : ToneBurst or None
        The transmitted pulse (None, the default: a tone burst at the array's frequency,
        100 kHz bandwidth).
    absorption_db_per_m : float or None
        Absorption of the medium, dB/m, or None (default): Francois-Garrison at the pulse's
        carrier (10 degC, 35 ppt, pH 8, surface); 0 disables absorption. Always a float once
        built.
    """

    array: LineArray | None = None
    pulse: ToneBurst | None = None
    absorption_db_per_m: float | None = None

    def __post_init__(self):
        array = LineArray() if self.array is None else self.array
        if not isinstance(array, LineArray):
            raise SonarsimInputError(f"array = {array!r}: must be a sonarsim.LineArray")
        pulse = ToneBurst(frequency=array.frequency) if self.pulse is None else self.pulse
        if not isinstance(pulse, ToneBurst):
            raise SonarsimInputError(f"pulse = {pulse!r}: must be a sonarsim.ToneBurst")
        absorption = self.absorption_db_per_m
        if absorption is None:
            absorption = float(francois_garrison(pulse.frequency))
        else:
            nonnegative_real("absorption_db_per_m", absorption, " (dB/m), or None")
        object.__setattr__(self, "array", array)
        object.__setattr__(self, "pulse", pulse)
        object.__setattr__(self, "absorption_db_per_m", float(absorption))

    @classmethod
    def for_ping(cls, config: PulseSettings, array: LineArray | None = None) -> Acquisition:
        """The acquisition of a ping processed with ``config`` by ``array``.

        The pulse's carrier is the array's frequency.

        Parameters
        ----------
        config : PulseSettings
            The ping's processing (a PingConfig): its pulse bandwidth (Hz) and absorption
            (dB/m).
        array : LineArray or None
            The receiving array (None, the default: the paper's 40 elements, 1.5 mm,
            500 kHz, 1500 m/s).

        Returns
        -------
        Acquisition
            ``array`` in its medium, with a tone burst at the array's frequency and the
            configured bandwidth and absorption.
        """
        array = LineArray() if array is None else array
        return cls(
            array=array,
            pulse=ToneBurst(frequency=array.frequency, bandwidth=config.bandwidth),
            absorption_db_per_m=config.absorption_db_per_m,
        )

    # What a beamformer or a detector needs (the same names as LineArray and Elements).
    @property
    def sound_speed(self) -> float:
        """c of the medium, m/s."""
        return self.array.sound_speed

    @property
    def frequency(self) -> float:
        """The array's (and by default the pulse's) frequency, Hz."""
        return self.array.frequency

    @property
    def element_x(self) -> np.ndarray:
        """Element positions along the array, m, shape (n_elements,)."""
        return self.array.element_x

    @property
    def n_elements(self) -> int:
        """The number of elements of the array."""
        return self.array.n_elements

    def subarray(self, part: slice | ArrayLike) -> Elements:
        """The elements ``part`` of the array, in this medium.

        Parameters
        ----------
        part : slice or array_like of int
            The elements to keep: a slice or an index array into the array's elements.

        Returns
        -------
        Elements
            Their positions (m), the medium's sound speed (m/s) and the frequency (Hz)
            (an acoustics.array.Elements).
        """
        return self.array.subarray(part)

    def time_varying_gain(self, times: ArrayLike) -> np.ndarray:
        """The time-varying gain g(t) = r^2 10^(alpha 2 r / 20), r = c t / 2.

        It undoes two-way spherical spreading and absorption for a monostatic echo arriving
        at ``times``.

        Parameters
        ----------
        times : array_like
            Arrival times after emission, s.

        Returns
        -------
        ndarray
            g(t) at each of ``times`` (r in m), of the shape of ``times``.
        """
        r = 0.5 * self.sound_speed * np.asarray(times, dtype=np.float64)
        return r * r * 10.0 ** (self.absorption_db_per_m * 2.0 * r / 20.0)

    def recording(self, start_time: float, sample_rate: float) -> Recording:
        """The echo kernels' Recording: medium, pulse, and the record's start and rate.

        Parameters
        ----------
        start_time : float
            Time of the record's first sample after emission, s; finite.
        sample_rate : float
            Sample rate of the record, Hz; finite and > 0.

        Returns
        -------
        Recording
            The sound speed (m/s), absorption (dB/m), the pulse's angular carrier (rad/s),
            sigma and half span (s), and the record's start (s) and rate (Hz).

        Raises
        ------
        SonarsimInputError
            Where ``start_time`` or ``sample_rate`` is not finite, or ``sample_rate`` <= 0.
        """
        if not (math.isfinite(start_time) and math.isfinite(sample_rate) and sample_rate > 0):
            raise SonarsimInputError(
                f"start_time, sample_rate = {start_time!r}, {sample_rate!r}: need finite values "
                "and sample_rate > 0 (s, Hz)"
            )
        return Recording(
            sound_speed=float(self.sound_speed),
            absorption_db_per_m=self.absorption_db_per_m,
            omega=2 * math.pi * self.pulse.frequency,
            sigma=float(self.pulse.sigma),
            half_span=float(self.pulse.half_span),
            start_time=float(start_time),
            sample_rate=float(sample_rate),
        )
