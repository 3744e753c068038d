"""One ping of a vehicle's sonar and its triplets, in one of four modes (see sonarsim.ping.modes).

- "signal": element signals -> delay-and-sum -> envelope -> triplets (the reference); with
  the paper's peak detector one full-array beamformer and the fused envelope/peak kernel.
- "iq": the same element signals, synthesised directly in complex baseband (as the sonar's
  demodulator would give them) and beamformed there.
- "beam": the paper's eq. 2, beams synthesised directly (no element signals).
- "baseband": eq. 2 in complex baseband: the fast mode of closed-loop missions.

Every mode but "signal" with the peak detector forms the left- and right-half beams (split
aperture); the full beam is their sum. This module holds the ping's configuration, its result
and the one entry point; the pipelines are in ping.elements and ping.eq2, chosen by the table
in ping.modes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from sonarsim.acoustics.baseband import demodulate
from sonarsim.acoustics.detection import (
    DETECTOR_TABLE,
    DETECTORS,
    Triplets,
    detect,
    envelope_decimation,
)
from sonarsim.acoustics.echoes import sample_times
from sonarsim.acoustics.pulse import ToneBurst
from sonarsim.checks import integer_at_least, is_real, nonnegative_real, positive_real
from sonarsim.errors import SonarsimInputError
from sonarsim.ping.modes import MODE_TABLE, MODES
from sonarsim.ping.scene import ping_scene

if TYPE_CHECKING:
    from sonarsim.acoustics.acquisition import Acquisition
    from sonarsim.acoustics.array import LineArray

__all__ = ["MODES", "Ping", "PingConfig", "analytic_halves", "half_beams", "ping"]


@dataclass(frozen=True)
class PingConfig:
    """How a ping is simulated and processed.

    Parameters
    ----------
    mode : str
        "signal" (element signals + delay-and-sum), "iq" (the same in complex baseband:
        element signals synthesised at sample_rate / D, IQ delay-and-sum), "beam" (eq. 2) or
        "baseband" (eq. 2 in baseband). Default "signal".
    sample_rate : float
        Sample rate of the element signals, Hz. Default 5 MHz = 10 samples per carrier
        period: the RF signal's band reaches f0 + B = 600 kHz (Nyquist 1.2 MHz), and 6-point
        Lagrange delays at 10 samples per period keep the beam pattern within 0.02 dB of
        eq. 3 down to -30 dB.
    bandwidth : float
        The tone burst's -6 dB bandwidth, Hz (range resolution c / 2B). Default 100 kHz.
    angles_deg : tuple of float
        (start, stop, step), deg, the steering fan (stop included). Default (-45, 45, 1).
    min_range : float
        Start of the range gate, m. Default 2 m.
    max_range : float
        End of the range gate, m. Default 35 m.
    noise_level : float
        Noise sigma as a fraction of the RMS echo (docs/model.md §3: 0.5), dimensionless.
    detector : str
        "peak" (the paper's envelope maximum, the default), "centroid" or "phase" (split
        aperture).
    absorption_db_per_m : float or None
        Absorption, dB/m (None, the default: Francois-Garrison at f0).
    n_taps : int
        Lagrange points of the fractional delays. Default 6.
    baseband_rate : float
        Complex sample rate of mode "baseband", Hz (default 500 kHz, 5 x the pulse
        bandwidth: 1.5 mm range samples).
    range_gating : bool
        Modes "signal" and "iq": synthesise, beamform and detect only the part of the range
        gate where echoes can arrive (see ``echo_gate``); the beams and envelopes are zero
        elsewhere, where without gating they would hold noise only. Default True.
    """

    mode: str = "signal"
    sample_rate: float = 5e6
    bandwidth: float = 100e3
    angles_deg: tuple = (-45.0, 45.0, 1.0)
    min_range: float = 2.0
    max_range: float = 35.0
    noise_level: float = 0.5
    detector: str = "peak"
    absorption_db_per_m: float | None = None
    n_taps: int = 6
    baseband_rate: float = 500e3
    range_gating: bool = True

    def __post_init__(self):
        if self.mode not in MODES:
            raise SonarsimInputError(f"mode = {self.mode!r}: must be one of {', '.join(MODES)}")
        if self.detector not in DETECTORS:
            raise SonarsimInputError(
                f"detector = {self.detector!r}: must be one of {', '.join(DETECTORS)}"
            )
        for name, unit in (
            ("sample_rate", "Hz"),
            ("bandwidth", "Hz"),
            ("baseband_rate", "Hz"),
            ("min_range", "m"),
            ("max_range", "m"),
        ):
            positive_real(name, getattr(self, name), unit)
        if not (
            isinstance(self.angles_deg, (tuple, list))
            and len(self.angles_deg) == 3
            and all(is_real(v) and math.isfinite(v) for v in self.angles_deg)
        ):
            raise SonarsimInputError(
                f"angles_deg = {self.angles_deg!r}: must be three finite numbers (start, stop, "
                "step), deg"
            )
        start, stop, step = self.angles_deg
        if not (step > 0 and -90 < start <= stop < 90):
            raise SonarsimInputError(
                f"angles_deg = {self.angles_deg!r}: need -90 < start <= stop < 90 and step > 0"
            )
        nonnegative_real(
            "noise_level",
            self.noise_level,
            " (a fraction of the element echo RMS; 0 for no noise)",
        )
        if self.absorption_db_per_m is not None:
            nonnegative_real("absorption_db_per_m", self.absorption_db_per_m, " (dB/m), or None")
        integer_at_least("n_taps", self.n_taps, 2)
        if not isinstance(self.range_gating, (bool, np.bool_)):
            raise SonarsimInputError(f"range_gating = {self.range_gating!r}: must be true or false")
        if not (self.min_range < self.max_range):
            raise SonarsimInputError(
                f"min_range, max_range = {self.min_range!r}, {self.max_range!r}: need "
                "0 < min_range < max_range (m)"
            )

    @property
    def angles(self) -> np.ndarray:
        """Steering angles, rad, shape (A,)."""
        start, stop, step = self.angles_deg
        count = int(math.floor((stop - start) / step + 1e-9)) + 1
        return np.radians(start + step * np.arange(count))

    @property
    def phase_smoothing(self) -> int:
        """Samples in the pulse's -6 dB envelope duration at this mode's beam rate (at least
        1); see smoothing_samples."""
        return self.smoothing_samples(self.rate)

    def smoothing_samples(self, rate: float) -> int:
        """Samples in the pulse's -6 dB envelope duration at ``rate`` (at least 1).

        The phase detector's smoothing at the rate it runs at (the envelope's width depends on
        the bandwidth only, ToneBurst.sigma).

        Parameters
        ----------
        rate : float
            Sample rate the smoothing runs at, Hz.

        Returns
        -------
        int
            Samples in the pulse's -6 dB envelope duration at ``rate``, at least 1.
        """
        duration = 2 * ToneBurst(bandwidth=self.bandwidth).sigma * math.sqrt(2 * math.log(2))
        return max(1, int(round(duration * rate)))

    @property
    def rate(self) -> float:
        """Sample rate of the beams this mode produces, Hz."""
        return MODE_TABLE[self.mode].rate(self)

    @property
    def decimation(self) -> int:
        """D: RF samples per baseband sample of the element signals in mode "iq".

        Its rate is sample_rate / D; the noise is that of the RF sensor at sample_rate.
        """
        return max(1, int(round(self.sample_rate / self.baseband_rate)))

    @property
    def rf_per_sample(self) -> int:
        """RF samples per beam sample: the decimation in mode "iq", else 1."""
        return MODE_TABLE[self.mode].rf_per_sample(self)

    def window(self, medium: Acquisition | LineArray) -> tuple[float, int]:
        """(start_time s, n_samples) of the range gate at this mode's rate, in ``medium``.

        Parameters
        ----------
        medium : Acquisition or LineArray
            What the ping travels in: its sound speed, m/s, is used.

        Returns
        -------
        start_time : float
            Two-way time of the gate's start, 2 min_range / c, s.
        n_samples : int
            Samples of the gate at this mode's rate (``rate``).
        """
        sound_speed = medium.sound_speed
        start = 2.0 * self.min_range / sound_speed
        n = int(math.ceil(2.0 * (self.max_range - self.min_range) / sound_speed * self.rate))
        return start, n


@dataclass(frozen=True)
class Ping:
    """What one ping measured.

    Attributes
    ----------
    vehicle_x : float
        x of the array centre, m.
    vehicle_z : float
        z of the array centre, m.
    triplets : Triplets
        (theta, R*, s*) per steering direction.
    envelopes : ndarray, shape (A, N)
        Beam envelopes (after TVG), in the units of the beams.
    start_time : float
        Two-way time of the first envelope sample, s.
    sample_rate : float
        Sample rate of the envelopes, Hz.
    sound_speed : float
        Speed of sound of the medium the ping travelled in (the array's), m/s.
    """

    vehicle_x: float
    vehicle_z: float
    triplets: Triplets
    envelopes: np.ndarray
    start_time: float
    sample_rate: float
    sound_speed: float

    def soundings(self) -> tuple[np.ndarray, np.ndarray]:
        """Seabed points (x*, z*) of the triplets, m.

        Returns
        -------
        x : ndarray, shape (A,)
            x* of each steering direction, m (NaN where the detection is invalid).
        z : ndarray, shape (A,)
            z* of each steering direction, m (NaN where the detection is invalid).
        """
        return self.triplets.project(self.vehicle_x, self.vehicle_z)

    def ranges(self) -> np.ndarray:
        """Range of each envelope sample, m (two-way time x c / 2).

        Returns
        -------
        ndarray, shape (N,)
            Range of each envelope sample, m.
        """
        n = self.envelopes.shape[1]
        return 0.5 * self.sound_speed * sample_times(self.start_time, n, self.sample_rate)


def half_beams(
    scatterers: tuple[ArrayLike, ArrayLike, ArrayLike],
    vehicle_x: float,
    vehicle_z: float,
    *,
    config: PingConfig,
    array: LineArray | Acquisition | None,
    rng: np.random.Generator | None,
) -> tuple[np.ndarray, np.ndarray, float]:
    """Beam signals (A, N) of the left and right half-arrays of one ping, and the gate's start.

    Real RF beams for modes "signal" and "beam", complex baseband for "iq" and "baseband". The
    full array's beams are their sum (delay-and-sum is linear). An odd array (amplitude
    detectors only) splits into Ns // 2 elements on the left and the rest on the right.

    Parameters
    ----------
    scatterers : tuple of array_like
        (x, z, reflectivity) from seabed_scatterers: x and z in m, shape (M,) each.
    vehicle_x : float
        x of the array centre, m.
    vehicle_z : float
        z of the array centre, m.
    config : PingConfig
        How the ping is simulated and processed.
    array : LineArray or Acquisition or None
        A LineArray (the pulse and absorption then come from ``config``; None: the paper's)
        or an Acquisition that agrees with ``config``.
    rng : numpy.random.Generator or None
        Draws the noise (needed when ``config.noise_level`` > 0).

    Returns
    -------
    left : ndarray, shape (A, N)
        Beams of the left half-array over the window, real RF or complex baseband.
    right : ndarray, shape (A, N)
        Beams of the right half-array over the window, real RF or complex baseband.
    start_time : float
        Two-way time of the gate's start, s.
    """
    scatterers, acquisition = ping_scene(
        scatterers, vehicle_x, vehicle_z, config=config, array=array
    )
    left, right, offset = _scene_half_beams(
        scatterers, vehicle_x, vehicle_z, config, acquisition, rng
    )
    start, n = config.window(acquisition)
    return _in_window(left, offset, n), _in_window(right, offset, n), start


def _in_window(gated, offset, length):
    """``gated`` (A, m), window samples offset.., placed in zeros of shape (A, length) (cut at
    the window's end)."""
    full = np.zeros((gated.shape[0], length), dtype=gated.dtype)
    kept = gated[:, : max(0, length - offset)]
    full[:, offset : offset + kept.shape[1]] = kept
    return full


def _scene_half_beams(scatterers, vehicle_x, vehicle_z, config, acquisition, rng):
    """The mode's (left, right, offset) half beams of a scene already prepared by
    ``ping_scene`` (see PingMode.half_beams)."""
    if acquisition.n_elements % 2 and DETECTOR_TABLE[config.detector].split_aperture:
        raise SonarsimInputError(
            f"n_elements = {acquisition.n_elements}: the split-aperture (phase) detector needs "
            "an even number of elements (the amplitude detectors take any)"
        )
    pipeline = MODE_TABLE[config.mode].half_beams
    return pipeline(
        scatterers, vehicle_x, vehicle_z, config=config, acquisition=acquisition, rng=rng
    )


def _window_at(config, acquisition, rate):
    """(start s, samples) of the range gate at ``rate`` (config.rate / an integer D)."""
    start, n = config.window(acquisition)
    return start, -(-n // round(config.rate / rate))


def _complex_halves(left, right, offset, config, acquisition):
    """The half beams as the detectors receive them, (left, right, offset, rate): complex
    beams as they are; real RF beams demodulated to complex baseband at rate / D, D one
    carrier period (``baseband.demodulate``, the element demodulator of mode "iq": mixing,
    Kaiser FIR, decimation; no FFT), from window sample offset / D of that rate (gates start
    on multiples of D)."""
    rate = config.rate
    if MODE_TABLE[config.mode].complex_beams:
        return left, right, offset, rate
    decimation = envelope_decimation(rate, acquisition.frequency)
    start, _ = config.window(acquisition)
    left, right = (
        demodulate(
            part,
            sample_rate=rate,
            carrier=acquisition.frequency,
            decimation=decimation,
            start_time=start + offset / rate,
        )
        for part in (left, right)
    )
    return left, right, offset // decimation, rate / decimation


def analytic_halves(
    scatterers: tuple[ArrayLike, ArrayLike, ArrayLike],
    vehicle_x: float,
    vehicle_z: float,
    *,
    config: PingConfig,
    array: LineArray | Acquisition | None,
    rng: np.random.Generator | None,
) -> tuple[tuple[np.ndarray, np.ndarray], float, float]:
    """The complex left/right half beams the detectors receive, the gate's start and their rate.

    Complex baseband: as the mode makes them, or demodulated from real RF beams, over the
    window at their rate. Count the phase detector's smoothing at that rate,
    ``config.smoothing_samples(rate)``.

    Parameters
    ----------
    scatterers : tuple of array_like
        (x, z, reflectivity) from seabed_scatterers: x and z in m, shape (M,) each.
    vehicle_x : float
        x of the array centre, m.
    vehicle_z : float
        z of the array centre, m.
    config : PingConfig
        How the ping is simulated and processed.
    array : LineArray or Acquisition or None
        A LineArray (the pulse and absorption then come from ``config``; None: the paper's)
        or an Acquisition that agrees with ``config``.
    rng : numpy.random.Generator or None
        Draws the noise (needed when ``config.noise_level`` > 0).

    Returns
    -------
    halves : tuple of ndarray
        (left, right), complex, shape (A, n) each: the half beams over the window at ``rate``.
    start_time : float
        Two-way time of the gate's start, s.
    rate : float
        Sample rate of the half beams, Hz.
    """
    scatterers, acquisition = ping_scene(
        scatterers, vehicle_x, vehicle_z, config=config, array=array
    )
    left, right, offset = _scene_half_beams(
        scatterers, vehicle_x, vehicle_z, config, acquisition, rng
    )
    left, right, offset, rate = _complex_halves(left, right, offset, config, acquisition)
    start, n = _window_at(config, acquisition, rate)
    return (_in_window(left, offset, n), _in_window(right, offset, n)), start, rate


def ping(
    scatterers: tuple[ArrayLike, ArrayLike, ArrayLike],
    vehicle_x: float,
    vehicle_z: float,
    *,
    config: PingConfig | None = None,
    array: LineArray | Acquisition | None = None,
    rng: np.random.Generator | None = None,
) -> Ping:
    """Simulate and process one ping.

    Parameters
    ----------
    scatterers : tuple of array_like
        (x, z, reflectivity) from seabed_scatterers: x and z in m, shape (M,) each.
    vehicle_x : float
        x of the array centre, m.
    vehicle_z : float
        z of the array centre, m.
    config : PingConfig or None
        How the ping is simulated and processed (None: ``PingConfig()``).
    array : LineArray or Acquisition or None
        A LineArray (default: the paper's), or an Acquisition that agrees with ``config``.
    rng : numpy.random.Generator or None
        Draws the noise (needed when ``config.noise_level`` > 0).

    Returns
    -------
    Ping
        What the ping measured.
    """
    config = config or PingConfig()
    if config.noise_level > 0 and rng is None:
        raise SonarsimInputError("a noisy ping needs rng (a numpy.random.Generator)")
    scatterers, acquisition = ping_scene(
        scatterers, vehicle_x, vehicle_z, config=config, array=array
    )
    fast_peak = MODE_TABLE[config.mode].fast_peak
    if fast_peak is not None and DETECTOR_TABLE[config.detector].fused_peak:
        triplets, envelopes, start, rate = fast_peak(
            scatterers, vehicle_x, vehicle_z, config=config, acquisition=acquisition, rng=rng
        )
        return Ping(float(vehicle_x), float(vehicle_z), triplets, envelopes, start, rate,
                    acquisition.sound_speed)  # fmt: skip
    left, right, offset = _scene_half_beams(
        scatterers, vehicle_x, vehicle_z, config, acquisition, rng
    )
    left, right, offset, rate = _complex_halves(left, right, offset, config, acquisition)
    start, n = _window_at(config, acquisition, rate)
    halves = (left, right)
    gated = np.abs(left + right)  # detected where the echoes are, placed after
    triplets = detect(
        None,
        envelopes=gated,
        angles=config.angles,
        sample_rate=rate,
        medium=acquisition,
        start_time=start + offset / rate,
        detector=config.detector,
        halves=halves,
        phase_smoothing=config.smoothing_samples(rate),
        noisy=config.noise_level > 0,
    )
    envelopes = gated if gated.shape[1] == n else _in_window(gated, offset, n)
    return Ping(
        float(vehicle_x), float(vehicle_z), triplets, envelopes, start, rate,
        acquisition.sound_speed,
    )  # fmt: skip
