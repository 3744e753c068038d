"""One ping of a vehicle's sonar and its triplets, at one of three levels of fidelity.

- "signal": echo synthesis on every element -> time-varying gain and noise -> delay-and-sum
  -> envelope -> triplets (the reference). With the paper's peak detector the full array is
  beamformed once and the fused envelope/peak kernel finds the maxima; the other detectors
  form the half-array beams and their analytic signals (FFT Hilbert over the gated span only,
  at a fast FFT length: ``detection.analytic_signal``).
- "iq": the same element signals demodulated to complex baseband (mixing, low-pass FIR and
  decimation to ``baseband_rate``), then delay-and-sum with phase-corrected delays; the
  envelope is |b|, no Hilbert transform.
- "beam": the paper's eq. 2, beams synthesised directly as
  sum_m q(t - 2 r_m/c) C_m BP(omega, beta_m, theta); no element signals, no beamforming.
- "baseband": eq. 2 in complex baseband at ``baseband_rate`` (the carrier phase
  e^{-i omega tau} carried by each scatterer's weight), so the pulse spans ~10x fewer samples
  and no Hilbert transform is needed: the fast mode of closed-loop missions.

Every mode but "signal" with the peak detector forms the left- and right-half beams (split
aperture); the full beam is their sum. Modes "signal" and "iq" are range-gated by default:
only the samples where echoes can arrive are synthesised and processed (``echo_gate``).
"""

import math
from dataclasses import dataclass, replace

import numpy as np

from ._kernels.echoes import synthesize_beams, synthesize_beams_baseband
from .absorption import francois_garrison
from .array import LineArray
from .baseband import delay_and_sum_iq, demodulate
from .beamforming import delay_and_sum
from .checks import integer_at_least, is_real, nonnegative_real, positive_real
from .detection import (
    DETECTORS,
    Triplets,
    analytic_signal,
    detect,
    echo_above_noise,
    envelope_peaks,
)
from .echoes import echo_rms, sample_times, synthesize_echoes, time_varying_gain
from .errors import SonarsimInputError
from .noise import add_gaussian_noise
from .pulse import ToneBurst

MODES = ("signal", "iq", "beam", "baseband")


@dataclass(frozen=True)
class PingConfig:
    """How a ping is simulated and processed.

    Parameters
    ----------
    mode : "signal" (element signals + delay-and-sum), "iq" (the same, demodulated to
        complex baseband before beamforming), "beam" (eq. 2) or "baseband" (eq. 2 in baseband)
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

    def phase_smoothing(self, array):
        """Samples in the pulse's -6 dB envelope duration at this mode's rate (at least 1)."""
        pulse = ToneBurst(frequency=array.frequency, bandwidth=self.bandwidth)
        duration = 2 * pulse.sigma * math.sqrt(2 * math.log(2))
        return max(1, int(round(duration * self.rate)))

    @property
    def rate(self):
        """Sample rate of the beams this mode produces, Hz."""
        if self.mode == "iq":
            return self.sample_rate / self.decimation
        return self.baseband_rate if self.mode == "baseband" else self.sample_rate

    @property
    def decimation(self):
        """RF samples per baseband sample in mode "iq"."""
        return max(1, int(round(self.sample_rate / self.baseband_rate)))

    def window(self, sound_speed):
        """(start_time s, n_samples) of the range gate at this mode's rate."""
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
    """

    vehicle_x: float
    vehicle_z: float
    triplets: Triplets
    envelopes: np.ndarray
    start_time: float
    sample_rate: float

    def soundings(self):
        """Seabed points (x*, z*) of the triplets, m."""
        return self.triplets.project(self.vehicle_x, self.vehicle_z)

    def ranges(self, sound_speed):
        """Range of each envelope sample, m, shape (N,)."""
        n = self.envelopes.shape[1]
        return 0.5 * sound_speed * sample_times(self.start_time, n, self.sample_rate)


def _beam_level(
    scatterers,
    vehicle_x,
    vehicle_z,
    angles,
    pulse,
    absorption,
    start,
    n,
    config,
    array,
    *,
    n_elements,
    centre_offsets,
):
    """Eq. 2 beams (K, A, n) of the sub-arrays centred ``centre_offsets`` (K) pitches from the
    array centre, after TVG: in baseband all K from one kernel pass, at RF one pass each."""
    x, z, reflectivity = scatterers
    offsets = np.asarray(centre_offsets, dtype=np.float64)
    baseband = config.mode == "baseband"
    out = np.zeros(
        (offsets.shape[0], angles.shape[0], n), dtype=np.complex128 if baseband else np.float64
    )
    common = (
        float(vehicle_x),
        float(vehicle_z),
        np.ascontiguousarray(x),
        np.ascontiguousarray(z),
        np.ascontiguousarray(reflectivity.real),
        np.ascontiguousarray(reflectivity.imag),
        np.sin(angles),
        array.half_phase,
        n_elements,
    )
    physics = (
        array.sound_speed,
        absorption,
        2 * math.pi * array.frequency,
        pulse.sigma,
        pulse.half_span,
        start,
        config.rate,
    )
    if baseband:
        synthesize_beams_baseband(*common, offsets, *physics, out)
    else:
        for k, offset in enumerate(offsets):
            synthesize_beams(*common, float(offset), *physics, out[k])
    out *= time_varying_gain(sample_times(start, n, config.rate), array.sound_speed, absorption)[
        None, None, :
    ]
    return out


def element_echo_rms(scatterers, vehicle_x, vehicle_z, pulse, absorption, config, array):
    """RMS echo amplitude (after TVG) on one element at the array centre, as ``echo_rms``
    measures it on the element signals of mode "signal": eq. 2 for a one-element "array"
    (BP = 1) in complex baseband, whose RF signal has RMS |b~| / sqrt 2 over the echo."""
    baseband = replace(config, mode="baseband")
    start, n = baseband.window(array.sound_speed)
    element = _beam_level(
        scatterers,
        vehicle_x,
        vehicle_z,
        np.zeros(1),
        pulse,
        absorption,
        start,
        n,
        baseband,
        array,
        n_elements=1,
        centre_offsets=(0.0,),
    )
    return echo_rms(np.abs(element[0]) / math.sqrt(2))


def beam_level_noise_sigma(
    scatterers, vehicle_x, vehicle_z, pulse, absorption, config, array, n_summed=None
):
    """Noise sigma of one half-array beam in modes "beam" and "baseband", calibrated at the
    element level as mode "signal" is (MODEL.md section 3).

    Each element gets white noise of sigma_e = noise_level x (element echo RMS) per RF sample
    at ``sample_rate`` f_s; a beam of ``n_summed`` elements (default Ns // 2) sums that many
    independent noises, so a real RF half-beam carries sigma_e sqrt(n_summed). (Not Ns x the
    beam's echo RMS: seabed speckle arrives from many directions, so the beam echo grows like
    sqrt(Ns), not Ns.) In complex baseband at f_b the same in-band noise density (one-sided
    2 sigma^2 / f_s at RF, i.e. a complex envelope of two-sided density 4 sigma^2 / f_s) needs
    E|n|^2 = 4 sigma^2 f_b / f_s: sigma sqrt(2 f_b / f_s) on each part, the noise that mode
    "iq" measures after its demodulation filter."""
    rms = element_echo_rms(scatterers, vehicle_x, vehicle_z, pulse, absorption, config, array)
    n_summed = array.n_elements // 2 if n_summed is None else n_summed
    sigma = config.noise_level * rms * math.sqrt(n_summed)
    if config.mode == "baseband":
        sigma *= math.sqrt(2.0 * config.baseband_rate / config.sample_rate)
    return sigma


GATE_MARGIN = 256
"""RF samples kept beyond the span where echoes can arrive: more than the largest steering
delay across the array (69 samples at +-45 deg), the interpolation taps and the envelope
filter's half length, so the gated beams equal the ungated ones inside the gate."""


def echo_gate(scatterers, vehicle_x, vehicle_z, *, config, array, align=1):
    """(first, count): the RF samples of the range gate where echoes can arrive.

    Conservative bounds from the geometry: an echo of scatterer m reaches element l at
    (r_tx + r_rx) / c with |r_rx - r_tx| <= max |x_l|, and lasts +- the pulse's half span;
    GATE_MARGIN samples are added on both sides and ``first`` is rounded down to a multiple
    of ``align`` (so decimated samples stay on the ungated grid). Without range gating, or
    when no echo can reach the gate, the whole gate."""
    start, n = config.window(array.sound_speed)
    n_rf = n * config.decimation if config.mode == "iq" else n
    x, z, _ = scatterers
    if not config.range_gating or x.size == 0:
        return 0, n_rf
    r_tx = np.hypot(x - vehicle_x, z - vehicle_z)
    aperture = float(np.max(np.abs(array.element_x)))
    half_span = ToneBurst(frequency=array.frequency, bandwidth=config.bandwidth).half_span
    earliest = (2.0 * r_tx.min() - aperture) / array.sound_speed - half_span
    latest = (2.0 * r_tx.max() + aperture) / array.sound_speed + half_span
    first = math.floor((earliest - start) * config.sample_rate) - GATE_MARGIN
    last = math.ceil((latest - start) * config.sample_rate) + GATE_MARGIN
    first = max(0, first // align * align)
    last = min(n_rf, last)
    if last <= first:
        return 0, n_rf
    return first, last - first


def element_signals(scatterers, vehicle_x, vehicle_z, *, config, array, rng, gate=None):
    """Element signals (Ns, count) of one ping over ``gate`` = (first, count) RF samples of
    the range gate (None: all of it), after TVG and noise."""
    x, z, reflectivity = scatterers
    start, n = config.window(array.sound_speed)
    if gate is None:
        gate = (0, n * config.decimation if config.mode == "iq" else n)
    absorption = config.absorption_db_per_m
    if absorption is None:
        absorption = float(francois_garrison(array.frequency))
    return synthesize_echoes(
        x,
        z,
        reflectivity,
        vehicle_x=vehicle_x,
        vehicle_z=vehicle_z,
        array=array,
        pulse=ToneBurst(frequency=array.frequency, bandwidth=config.bandwidth),
        sample_rate=config.sample_rate,
        start_time=start + gate[0] / config.sample_rate,
        n_samples=gate[1],
        absorption_db_per_m=absorption,
        tvg=True,
        noise_level=config.noise_level,
        rng=rng,
    )


def _peak_ping(scatterers, vehicle_x, vehicle_z, *, config, array, rng):
    """The paper's chain with the peak detector: one full-array delay-and-sum, then the fused
    envelope/peak kernel (no Hilbert transform, no half-array beams); range-gated."""
    decimation = max(1, round(config.sample_rate / array.frequency))
    gate = echo_gate(scatterers, vehicle_x, vehicle_z, config=config, array=array, align=decimation)
    signals = element_signals(
        scatterers, vehicle_x, vehicle_z, config=config, array=array, rng=rng, gate=gate
    )
    start, n = config.window(array.sound_speed)
    beams = delay_and_sum(
        signals,
        sample_rate=config.sample_rate,
        element_x=array.element_x,
        angles=config.angles,
        sound_speed=array.sound_speed,
        n_taps=config.n_taps,
    )
    gated, index, strength = envelope_peaks(
        beams,
        sample_rate=config.sample_rate,
        carrier=array.frequency,
        start_time=start + gate[0] / config.sample_rate,
        decimation=decimation,
    )
    envelopes = np.zeros((beams.shape[0], -(-n // decimation)))
    offset = gate[0] // decimation
    envelopes[:, offset : offset + gated.shape[1]] = gated[:, : envelopes.shape[1] - offset]
    valid = strength > 0
    if config.noise_level > 0:
        valid &= echo_above_noise(strength, gated, samples=gated.shape[1] * decimation)
    t_star = start + (gate[0] + index) / config.sample_rate
    triplets = Triplets(
        angle=config.angles, range=0.5 * array.sound_speed * t_star, strength=strength, valid=valid
    )
    rate = config.sample_rate / decimation
    return Ping(float(vehicle_x), float(vehicle_z), triplets, envelopes, start, rate)


def _embed(gated, offset, length):
    """``gated`` (A, m) placed at ``offset`` in zeros of shape (A, length)."""
    full = np.zeros((gated.shape[0], length), dtype=gated.dtype)
    full[:, offset : offset + gated.shape[1]] = gated[:, : length - offset]
    return full


def check_ping_geometry(scatterers, vehicle_x, vehicle_z):
    """The one geometry check of every ping mode: finite positions, scatterer arrays of one
    length, every scatterer strictly below the array (z < vehicle_z; eq. 2's angle from the
    vertical and the TVG assume it)."""
    if len(scatterers) != 3:
        raise SonarsimInputError("scatterers must be (x, z, reflectivity) from seabed_scatterers")
    x, z, reflectivity = (np.asarray(part) for part in scatterers)
    if not (
        x.ndim == z.ndim == reflectivity.ndim == 1 and x.shape == z.shape == reflectivity.shape
    ):
        raise SonarsimInputError(
            f"scatterers: x, z and reflectivity must be 1-D of one length, got shapes "
            f"{x.shape}, {z.shape}, {reflectivity.shape}"
        )
    if not (math.isfinite(vehicle_x) and math.isfinite(vehicle_z)):
        raise SonarsimInputError(f"vehicle at ({vehicle_x!r}, {vehicle_z!r}): must be finite (m)")
    if not (
        np.all(np.isfinite(x)) and np.all(np.isfinite(z)) and np.all(np.isfinite(reflectivity))
    ):
        raise SonarsimInputError("scatterers: x, z and reflectivity must be finite")
    above = z >= vehicle_z
    if np.any(above):
        raise SonarsimInputError(
            f"scatterers must lie below the array (z < vehicle_z = {vehicle_z:g} m): "
            f"{int(above.sum())} of {z.size} are at or above it (highest z = {z.max():g} m)"
        )


def half_beams(scatterers, vehicle_x, vehicle_z, *, config, array, rng):
    """Beam signals (A, N) of the left and right half-arrays of one ping, and the gate's start.

    Real RF beams for modes "signal" and "beam", complex baseband for "iq" and "baseband". The full
    array's beams are their sum (delay-and-sum is linear). An odd array (amplitude detectors
    only) splits into Ns // 2 elements on the left and the rest on the right.
    """
    check_ping_geometry(scatterers, vehicle_x, vehicle_z)
    x, z, reflectivity = scatterers
    if array.n_elements % 2 and config.detector == "phase":
        raise SonarsimInputError(
            f"n_elements = {array.n_elements}: the split-aperture (phase) detector needs an even "
            "number of elements (the amplitude detectors take any)"
        )
    pulse = ToneBurst(frequency=array.frequency, bandwidth=config.bandwidth)
    absorption = config.absorption_db_per_m
    if absorption is None:
        absorption = float(francois_garrison(array.frequency))
    start, n = config.window(array.sound_speed)
    angles = config.angles
    half = array.n_elements // 2
    if config.mode in ("signal", "iq"):
        align = config.decimation if config.mode == "iq" else 1
        gate = echo_gate(scatterers, vehicle_x, vehicle_z, config=config, array=array, align=align)
        signals = element_signals(
            scatterers, vehicle_x, vehicle_z, config=config, array=array, rng=rng, gate=gate
        )
        parts = (slice(0, half), slice(half, array.n_elements))
        if config.mode == "iq":
            iq = demodulate(
                signals,
                sample_rate=config.sample_rate,
                carrier=array.frequency,
                decimation=config.decimation,
                start_time=start + gate[0] / config.sample_rate,
            )
            return tuple(
                _embed(
                    delay_and_sum_iq(
                        iq[part],
                        sample_rate=config.rate,
                        element_x=array.element_x[part],
                        angles=angles,
                        sound_speed=array.sound_speed,
                        carrier=array.frequency,
                    ),
                    gate[0] // config.decimation,
                    n,
                )
                for part in parts
            ) + (start,)
        return tuple(
            _embed(
                delay_and_sum(
                    signals[part],
                    sample_rate=config.sample_rate,
                    element_x=array.element_x[part],
                    angles=angles,
                    sound_speed=array.sound_speed,
                    n_taps=config.n_taps,
                ),
                gate[0],
                n,
            )
            for part in parts
        ) + (start,)
    # beam level: each half is a sub-array, h_left = Ns // 2 elements centred h_right / 2
    # pitches left of the array centre and h_right = Ns - h_left centred h_left / 2 right of it
    # (Ns / 4 either side for an even array)
    sizes = (half, array.n_elements - half)
    level = (scatterers, vehicle_x, vehicle_z, angles, pulse, absorption, start, n, config, array)
    if sizes[0] == sizes[1]:
        left, right = _beam_level(*level, n_elements=half, centre_offsets=(-0.5 * half, 0.5 * half))
    else:
        (left,) = _beam_level(*level, n_elements=sizes[0], centre_offsets=(-0.5 * sizes[1],))
        (right,) = _beam_level(*level, n_elements=sizes[1], centre_offsets=(0.5 * sizes[0],))
    if config.noise_level > 0:
        sigma = beam_level_noise_sigma(
            scatterers, vehicle_x, vehicle_z, pulse, absorption, config, array, sizes[0]
        )
        for part, size in zip((left, right), sizes, strict=True):  # sigma grows as sqrt(size)
            add_gaussian_noise(part, sigma * math.sqrt(size / sizes[0]), rng)
    return left, right, start


def analytic_halves(scatterers, vehicle_x, vehicle_z, *, config, array, rng):
    """Complex (analytic or baseband) left/right half beams, the gate's start and their rate."""
    left, right, start = half_beams(
        scatterers, vehicle_x, vehicle_z, config=config, array=array, rng=rng
    )
    if config.mode not in ("baseband", "iq"):  # real RF beams: analytic signal by Hilbert
        left, right = analytic_signal(left), analytic_signal(right)
    return (left, right), start, config.rate


def ping(scatterers, vehicle_x, vehicle_z, *, config=None, array=None, rng=None):
    """Simulate and process one ping.

    Parameters
    ----------
    scatterers : (x, z, reflectivity) from seabed_scatterers
    vehicle_x, vehicle_z : float, m, array centre
    config : PingConfig
    array : LineArray
    rng : numpy.random.Generator (noise)

    Returns
    -------
    Ping
    """
    config = config or PingConfig()
    array = array or LineArray()
    if config.noise_level > 0 and rng is None:
        raise SonarsimInputError("a noisy ping needs rng (a numpy.random.Generator)")
    check_ping_geometry(scatterers, vehicle_x, vehicle_z)
    if config.mode == "signal" and config.detector == "peak":
        return _peak_ping(scatterers, vehicle_x, vehicle_z, config=config, array=array, rng=rng)
    halves, start, rate = analytic_halves(
        scatterers, vehicle_x, vehicle_z, config=config, array=array, rng=rng
    )
    envelopes = np.abs(halves[0] + halves[1])
    triplets = detect(
        None,
        envelopes=envelopes,
        angles=config.angles,
        sample_rate=rate,
        sound_speed=array.sound_speed,
        start_time=start,
        detector=config.detector,
        halves=halves,
        phase_smoothing=config.phase_smoothing(array),
        noisy=config.noise_level > 0,
    )
    return Ping(float(vehicle_x), float(vehicle_z), triplets, envelopes, start, rate)
