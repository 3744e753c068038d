"""One ping of a vehicle's sonar and its triplets, in one of four modes (see ping_modes).

- "signal": element signals -> delay-and-sum -> envelope -> triplets (the reference); with
  the paper's peak detector one full-array beamformer and the fused envelope/peak kernel.
- "iq": the same element signals, synthesised directly in complex baseband (as the sonar's
  demodulator would give them) and beamformed there.
- "beam": the paper's eq. 2, beams synthesised directly (no element signals).
- "baseband": eq. 2 in complex baseband: the fast mode of closed-loop missions.

Every mode but "signal" with the peak detector forms the left- and right-half beams (split
aperture); the full beam is their sum. This module holds the ping's configuration, its result
and the one entry point; the pipelines are in ping_elements and ping_eq2, chosen by the table
in ping_modes.
"""

import math
from dataclasses import dataclass

import numpy as np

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

__all__ = ["MODES", "Ping", "PingConfig", "analytic_halves", "half_beams", "ping"]


@dataclass(frozen=True)
class PingConfig:
    """How a ping is simulated and processed.

    Parameters
    ----------
    mode : "signal" (element signals + delay-and-sum), "iq" (the same in complex baseband:
        element signals synthesised at sample_rate / D, IQ delay-and-sum), "beam" (eq. 2) or
        "baseband" (eq. 2 in baseband)
    sample_rate : float, Hz. Default 5 MHz = 10 samples per carrier period: the RF signal's
        band reaches f0 + B = 600 kHz (Nyquist 1.2 MHz), and 6-point Lagrange delays at 10
        samples per period keep the beam pattern within 0.02 dB of eq. 3 down to -30 dB.
    bandwidth : float, Hz, the tone burst's -6 dB bandwidth (range resolution c / 2B)
    angles_deg : (start, stop, step), deg, the steering fan (stop included)
    min_range, max_range : float, m, the range gate
    noise_level : float, noise sigma as a fraction of the RMS echo (MODEL.md §3: 0.5)
    detector : "peak" (the paper's envelope maximum), "centroid" or "phase" (split aperture)
    absorption_db_per_m : float or None (None: Francois-Garrison at f0)
    n_taps : int, Lagrange points of the fractional delays
    baseband_rate : float, Hz, complex sample rate of mode "baseband" (default 500 kHz,
        5 x the pulse bandwidth: 1.5 mm range samples)
    range_gating : bool, modes "signal" and "iq": synthesise, beamform and detect only the
        part of the range gate where echoes can arrive (see ``echo_gate``); the beams and
        envelopes are zero elsewhere, where without gating they would hold noise only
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
    def angles(self):
        """Steering angles, rad, shape (A,)."""
        start, stop, step = self.angles_deg
        count = int(math.floor((stop - start) / step + 1e-9)) + 1
        return np.radians(start + step * np.arange(count))

    @property
    def phase_smoothing(self):
        """Samples in the pulse's -6 dB envelope duration at this mode's beam rate (at least
        1); see smoothing_samples."""
        return self.smoothing_samples(self.rate)

    def smoothing_samples(self, rate):
        """Samples in the pulse's -6 dB envelope duration at ``rate`` Hz (at least 1): the
        phase detector's smoothing at the rate it runs at (the envelope's width depends on
        the bandwidth only, ToneBurst.sigma)."""
        duration = 2 * ToneBurst(bandwidth=self.bandwidth).sigma * math.sqrt(2 * math.log(2))
        return max(1, int(round(duration * rate)))

    @property
    def rate(self):
        """Sample rate of the beams this mode produces, Hz."""
        return MODE_TABLE[self.mode].rate(self)

    @property
    def decimation(self):
        """D: RF samples per baseband sample of the element signals in mode "iq" (its rate is
        sample_rate / D; the noise is that of the RF sensor at sample_rate)."""
        return max(1, int(round(self.sample_rate / self.baseband_rate)))

    @property
    def rf_per_sample(self):
        """RF samples per beam sample: the decimation in mode "iq", else 1."""
        return MODE_TABLE[self.mode].rf_per_sample(self)

    def window(self, medium):
        """(start_time s, n_samples) of the range gate at this mode's rate, in ``medium`` (an
        Acquisition or a LineArray: its sound speed)."""
        sound_speed = medium.sound_speed
        start = 2.0 * self.min_range / sound_speed
        n = int(math.ceil(2.0 * (self.max_range - self.min_range) / sound_speed * self.rate))
        return start, n


@dataclass(frozen=True)
class Ping:
    """What one ping measured.

    Attributes
    ----------
    vehicle_x, vehicle_z : float, m
    triplets : Triplets (theta, R*, s*) per steering direction
    envelopes : ndarray, shape (A, N), beam envelopes (after TVG)
    start_time : float, s; sample_rate : float, Hz
    sound_speed : float, m/s, of the medium the ping travelled in (the array's)
    """

    vehicle_x: float
    vehicle_z: float
    triplets: Triplets
    envelopes: np.ndarray
    start_time: float
    sample_rate: float
    sound_speed: float

    def soundings(self):
        """Seabed points (x*, z*) of the triplets, m."""
        return self.triplets.project(self.vehicle_x, self.vehicle_z)

    def ranges(self):
        """Range of each envelope sample, m, shape (N,) (two-way time x c / 2)."""
        n = self.envelopes.shape[1]
        return 0.5 * self.sound_speed * sample_times(self.start_time, n, self.sample_rate)


def half_beams(scatterers, vehicle_x, vehicle_z, *, config, array, rng):
    """Beam signals (A, N) of the left and right half-arrays of one ping, and the gate's start.

    Real RF beams for modes "signal" and "beam", complex baseband for "iq" and "baseband". The full
    array's beams are their sum (delay-and-sum is linear). An odd array (amplitude detectors
    only) splits into Ns // 2 elements on the left and the rest on the right. ``array`` is a
    LineArray (the pulse and absorption then come from ``config``) or an Acquisition.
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


def analytic_halves(scatterers, vehicle_x, vehicle_z, *, config, array, rng):
    """The complex left/right half beams the detectors receive (complex baseband: as the mode
    makes them, or demodulated from real RF beams), over the window at their rate, the gate's
    start and that rate (Hz): count the phase detector's smoothing at it,
    ``config.smoothing_samples(rate)``."""
    scatterers, acquisition = ping_scene(
        scatterers, vehicle_x, vehicle_z, config=config, array=array
    )
    left, right, offset = _scene_half_beams(
        scatterers, vehicle_x, vehicle_z, config, acquisition, rng
    )
    left, right, offset, rate = _complex_halves(left, right, offset, config, acquisition)
    start, n = _window_at(config, acquisition, rate)
    return (_in_window(left, offset, n), _in_window(right, offset, n)), start, rate


def ping(scatterers, vehicle_x, vehicle_z, *, config=None, array=None, rng=None):
    """Simulate and process one ping.

    Parameters
    ----------
    scatterers : (x, z, reflectivity) from seabed_scatterers
    vehicle_x, vehicle_z : float, m, array centre
    config : PingConfig
    array : LineArray (default: the paper's), or an Acquisition that agrees with ``config``
    rng : numpy.random.Generator (noise)

    Returns
    -------
    Ping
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
