"""Bottom detection on beam signals: envelope, peak, triplets (theta, R*, s*), seabed points.

Three detectors (paper §3.2 and beyond), rows of one table (DETECTOR_TABLE):
- "peak" (the paper's): t* = time of the envelope's maximum, s* = the maximum;
- "centroid": t* = the energy centroid of envelope^2 over the contiguous samples around the
  peak where the envelope is above half of it (-6 dB). On an oblique beam the echo is
  spread in time by the footprint on the seabed; the centroid averages the speckle that makes
  the maximum jump within the spread, as multibeam echosounders' amplitude detection does.
- "phase" (split aperture): the beam is formed twice, by the left and the right half of the
  array. Their phase difference is omega D (sin beta - sin theta) / c (D = Ns d / 2), zero when
  the echo arrives exactly along the beam axis; t* is the zero of a line fitted to the phase
  over the echo's main lobe (the samples around the envelope peak above ECHO_FLOOR of it, with
  the phase inside the beam's main lobe; fades shorter than two pulse lengths are bridged).
  Where the zero does not fall inside that span the beam's triplet is invalid (no fallback).
  This fixes the angle error of the amplitude detectors, which credit the echo of the
  strongest speckle anywhere in the beam to the axis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import scipy.fft
from numpy.typing import ArrayLike
from scipy.fft import next_fast_len
from scipy.signal import firwin

from sonarsim._kernels.envelope import envelope_peaks as _envelope_peaks_kernel
from sonarsim.acoustics.baseband import carrier_mixer
from sonarsim.acoustics.detection_timing import centroid_index, zero_crossing_indices
from sonarsim.checks import integer_at_least, is_real, positive_real
from sonarsim.errors import SonarsimInputError

if TYPE_CHECKING:
    from sonarsim.acoustics.acquisition import Acquisition
    from sonarsim.acoustics.array import LineArray

ANALYTIC_MARGIN = 256
"""Samples of zeros kept on each side of the signal's span by ``analytic_signal``: the
Hilbert transform of a band-pass echo decays like its envelope, within about 5 pulse sigmas
(100 samples at 5 MHz for the 100 kHz tone burst)."""


def analytic_signal(beams: ArrayLike) -> np.ndarray:
    """b + i H b along the last axis, by FFT (scipy.fft, all cores), over the span that holds
    the signal only.

    Range-gated beams are zero outside the gate, so the transform is taken over the columns
    from the first to the last non-zero one (ANALYTIC_MARGIN zeros either side), zero-padded to
    a fast FFT length (scipy.fft.next_fast_len); the result is embedded in zeros. A whole
    window of a length with a large prime factor (219,999 samples) made the FFT 3x slower;
    zero padding also keeps the end of the echo from wrapping round onto its start.

    Parameters
    ----------
    beams : array_like, shape (..., n_samples)
        Real beam signals, at least 2 samples along the last axis (units of the beams).

    Returns
    -------
    ndarray, shape of ``beams``
        The analytic signal b + i H b, complex128, in the units of ``beams``; zero outside
        the span that holds the signal.
    """
    beams = np.asarray(beams)
    if beams.ndim < 1 or beams.shape[-1] < 2:
        raise SonarsimInputError(f"beams must have samples along the last axis, got {beams.shape}")
    n = beams.shape[-1]
    occupied = np.flatnonzero(np.any(beams.reshape(-1, n) != 0, axis=0))
    result = np.zeros(beams.shape, dtype=np.complex128)
    if occupied.size == 0:
        return result
    low = max(0, int(occupied[0]) - ANALYTIC_MARGIN)
    high = min(n, int(occupied[-1]) + 1 + ANALYTIC_MARGIN)
    length = next_fast_len(high - low + ANALYTIC_MARGIN, real=True)
    spectrum = scipy.fft.rfft(beams[..., low:high], n=length, axis=-1, workers=-1)
    one_sided = np.zeros(spectrum.shape[:-1] + (length,), dtype=np.complex128)
    nyquist = length // 2  # rfft's last bin is Nyquist when length is even
    positive = nyquist if length % 2 == 0 else nyquist + 1
    one_sided[..., 0] = spectrum[..., 0]
    one_sided[..., 1:positive] = 2.0 * spectrum[..., 1:positive]
    if length % 2 == 0:
        one_sided[..., nyquist] = spectrum[..., nyquist]
    result[..., low:high] = scipy.fft.ifft(one_sided, axis=-1, workers=-1)[..., : high - low]
    return result


def envelope(beams: ArrayLike) -> np.ndarray:
    """``|analytic signal|`` of each beam along its last axis (``analytic_signal``).

    Parameters
    ----------
    beams : array_like, shape (..., n_samples)
        Real beam signals, at least 2 samples along the last axis (units of the beams).

    Returns
    -------
    ndarray, shape of ``beams``
        The envelope ``abs(b + i H b)``, float64, in the units of ``beams``.
    """
    return np.abs(analytic_signal(beams))


def envelope_filter(sample_rate, carrier):
    """The fused detector's low-pass FIR, gain 1: cut-off at the carrier (midway between the
    baseband signal and the mixing image at 2 f0), Kaiser beta 6 (60 dB), transition about
    one carrier wide: 2 ceil(1.8 fs / f0) + 1 taps (37 at 10 samples per carrier period)."""
    n_taps = 2 * math.ceil(1.8 * sample_rate / carrier) + 1
    return firwin(n_taps, carrier, window=("kaiser", 6.0), fs=sample_rate)


def envelope_decimation(sample_rate, carrier):
    """The default D of the envelope filter's output: one carrier period, round(fs / f0)."""
    return max(1, round(sample_rate / carrier))


def envelope_peaks(
    beams: ArrayLike,
    *,
    sample_rate: float,
    carrier: float,
    start_time: float = 0.0,
    decimation: int | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Envelope (every D-th sample) and the full-rate peak of real RF beams, in one kernel.

    The envelope is ``2 |h * (b e^{-i omega t})|`` (``envelope_filter``), which equals the
    Hilbert envelope ``|b + i H b|`` for beams whose band lies within f0 +- f0/2; out-of-band
    noise is filtered out instead of kept. The peak is the exact full-rate maximum, searched
    within D samples of the maximum of the decimated envelope.

    Parameters
    ----------
    beams : array_like, shape (A, N)
        Real RF beam signals, N >= 2 samples each (units of the beams).
    sample_rate : float
        Sample rate of ``beams``, Hz.
    carrier : float
        The carrier f0, Hz, in (0, sample_rate / 2).
    start_time : float, default 0.0
        Time of sample 0, s (the mixing phase is referred to t = 0).
    decimation : int or None
        D, a positive integer (None, the default: one carrier period, round(fs / f0)).

    Returns
    -------
    envelope : ndarray, shape (A, ceil(N / D))
        The envelope at sample_rate / D, float64, in the units of ``beams``.
    peak_index : ndarray, shape (A,)
        The full-rate sample index of each beam's peak, int64.
    peak_value : ndarray, shape (A,)
        The envelope at that peak, float64, in the units of ``beams``.
    """
    beams = np.ascontiguousarray(beams, dtype=np.float64)
    if beams.ndim != 2 or beams.shape[1] < 2:
        raise SonarsimInputError(f"beams must have shape (n_angles, n_samples), got {beams.shape}")
    if not (math.isfinite(carrier) and 0 < carrier < 0.5 * sample_rate):
        raise SonarsimInputError(
            f"carrier = {carrier!r} Hz: must be in (0, sample_rate / 2 = {0.5 * sample_rate!r})"
        )
    if decimation is None:
        decimation = envelope_decimation(sample_rate, carrier)
    if not (isinstance(decimation, int) and decimation >= 1):
        raise SonarsimInputError(f"decimation = {decimation!r}: must be a positive integer")
    mixer = carrier_mixer(beams.shape[1], sample_rate, carrier, start_time)
    envelope_out = np.empty((beams.shape[0], -(-beams.shape[1] // decimation)))
    peak_index = np.empty(beams.shape[0], dtype=np.int64)
    peak_value = np.empty(beams.shape[0])
    _envelope_peaks_kernel(
        beams,
        envelope_filter(sample_rate, carrier),
        decimation,
        np.ascontiguousarray(mixer.real),
        np.ascontiguousarray(mixer.imag),
        envelope_out,
        peak_index,
        peak_value,
    )
    return envelope_out, peak_index, peak_value


@dataclass(frozen=True)
class Triplets:
    """One detection per steering direction.

    Attributes
    ----------
    angle : ndarray, shape (A,)
        The steering angle theta of each beam, rad.
    range : ndarray, shape (A,)
        R* = c t* / 2, m.
    strength : ndarray, shape (A,)
        s*, the envelope maximum (units of the beams).
    valid : ndarray of bool, shape (A,)
        The detector succeeded (the phase detector marks the beams where it found no
        main-lobe zero crossing; the amplitude detectors, beams with no echo at all; in a
        noisy ping, every detector the beams whose peak does not stand above their noise,
        ``echo_above_noise``).
    phase_residual : ndarray, shape (A,), or None
        The phase detector's RMS residual about its line fit, rad (NaN where no fit was
        made; None, the default, for the amplitude detectors).
    """

    angle: np.ndarray
    range: np.ndarray
    strength: np.ndarray
    valid: np.ndarray
    phase_residual: np.ndarray | None = None

    def project(self, vehicle_x: float, vehicle_z: float) -> tuple[np.ndarray, np.ndarray]:
        """Seabed points x* = q_x + R* sin theta, z* = q_z - R* cos theta, m (NaN if invalid).

        Parameters
        ----------
        vehicle_x : float
            q_x, the array centre's horizontal position, m.
        vehicle_z : float
            q_z, the array centre's elevation, m.

        Returns
        -------
        x : ndarray, shape (A,)
            x* of each beam's seabed point, m; NaN where the triplet is invalid.
        z : ndarray, shape (A,)
            z* of each beam's seabed point, m; NaN where the triplet is invalid.
        """
        r = np.where(self.valid, self.range, np.nan)
        return vehicle_x + r * np.sin(self.angle), vehicle_z - r * np.cos(self.angle)


ECHO_MARGIN = 2.0
"""A beam's envelope peak must exceed the largest sample noise alone would give by this factor
(6 dB), when a ping is noisy (``echo_above_noise``)."""


FLOOR_SAMPLES = 4096
"""The noise floor's median is taken over at most about this many evenly spaced samples."""


def echo_above_noise(strength, envelopes, margin=ECHO_MARGIN, samples=None):
    """bool, shape (A,): the beam's peak ``strength`` stands above its noise.

    The noise floor is the median of the beam's non-zero envelope samples (every k-th, about
    FLOOR_SAMPLES of them at most; range-gated beams are zero outside the gate; the echo of
    one beam fills a small part of the window, so the median is the noise's). For N samples
    of Gaussian noise the envelope is Rayleigh: its median is s sqrt(2 ln 2) and its largest
    sample about s sqrt(2 ln N), so the peak must exceed margin x sqrt(ln N / ln 2) medians.
    (A beam aimed where no echo reaches the gate, e.g. at 44 deg past its far end, otherwise
    gave a "sounding" of noise: 15 m off on a sine seabed.) ``samples``: N where the peak was
    searched over more samples than ``envelopes`` holds (a decimated envelope).
    """
    envelopes = np.asarray(envelopes)
    stride = max(1, envelopes.shape[1] // FLOOR_SAMPLES)
    sparse = envelopes[:, ::stride]
    live = sparse > 0
    count = np.count_nonzero(live, axis=1) * stride  # N, to within one stride
    if np.all(live):  # gated beams: noise in every sample, the medians in one call
        floor = np.median(sparse, axis=1)
    else:
        floor = np.array(
            [
                np.median(row[keep]) if np.any(keep) else 0.0
                for row, keep in zip(sparse, live, strict=True)
            ]
        )
    n = np.maximum(2, count if samples is None else samples)
    return np.asarray(strength) > margin * np.sqrt(np.log(n) / math.log(2.0)) * floor


def detect(
    beams: ArrayLike | None,
    *,
    angles: ArrayLike,
    sample_rate: float,
    sound_speed: float | None = None,
    medium: Acquisition | LineArray | None = None,
    start_time: float = 0.0,
    detector: str = "peak",
    envelopes: ArrayLike | None = None,
    halves: tuple[ArrayLike, ArrayLike] | None = None,
    phase_smoothing: int = 1,
    noisy: bool = False,
) -> Triplets:
    """Triplets (theta, R*, s*) from beam signals.

    Parameters
    ----------
    beams : array_like, shape (A, N), or None
        Beam signals (ignored when ``envelopes`` is given).
    angles : array_like, shape (A,)
        Steering angles, rad.
    sample_rate : float
        Sample rate of the beams, Hz.
    sound_speed : float or None
        Sound speed, m/s; or None and ``medium`` (one of the two).
    medium : Acquisition, LineArray or None
        An object with ``sound_speed`` (m/s; an Acquisition or a LineArray: the medium its
        echoes crossed); or None and ``sound_speed``.
    start_time : float, default 0.0
        Time of sample 0 after emission, s.
    detector : {"peak", "centroid", "phase"}, default "peak"
        "peak" (the paper's), "centroid" or "phase" (one of DETECTORS; see the module
        docstring).
    envelopes : array_like, shape (A, N), or None
        The beams' envelopes (units of the beams), or None to compute them from ``beams``.
    halves : tuple of two ndarray, each shape (A, N), or None
        Complex analytic signals of the left- and right-half beams; required by
        detector="phase".
    phase_smoothing : int, default 1
        Samples: the cross product of the halves is averaged over this many samples before
        its phase is taken (about one pulse length: less phase noise).
    noisy : bool, default False
        The beams hold noise (a ping with noise_level > 0): a beam whose peak does not stand
        above its noise (``echo_above_noise``) has no triplet. Leave False for noise-free
        beams, whose floor is the echo's own tail.

    Returns
    -------
    Triplets
        One detection (theta, R*, s*) per steering direction.
    """
    if detector not in DETECTORS:
        raise SonarsimInputError(f"detector = {detector!r}: must be one of {', '.join(DETECTORS)}")
    positive_real("sample_rate", sample_rate, "Hz")
    if (sound_speed is None) == (medium is None):
        raise SonarsimInputError("pass sound_speed (m/s) or medium=array, one of the two")
    if medium is not None:
        sound_speed = medium.sound_speed
    positive_real("sound_speed", sound_speed, "m/s")
    if not (is_real(start_time) and math.isfinite(start_time)):
        raise SonarsimInputError(f"start_time = {start_time!r}: must be a finite number (s)")
    integer_at_least("phase_smoothing", phase_smoothing, 1)
    env = envelope(beams) if envelopes is None else np.asarray(envelopes)
    angles = np.asarray(angles, dtype=np.float64)
    if env.ndim != 2 or env.shape[0] != angles.shape[0]:
        raise SonarsimInputError(
            f"beams must have shape (n_angles, n_samples) = ({angles.shape[0]}, N), got {env.shape}"
        )
    peak = np.argmax(env, axis=1)
    strength = env[np.arange(env.shape[0]), peak]
    chosen = DETECTOR_TABLE[detector]
    if chosen.split_aperture and halves is None:
        raise SonarsimInputError(f"detector={detector!r} needs the half-array beams (halves)")
    index, residual = chosen.timing(env, peak, strength, halves, phase_smoothing)
    valid = (strength > 0) & np.isfinite(index)
    if noisy:
        valid &= echo_above_noise(strength, env)
    t_star = start_time + np.where(valid, index, peak) / sample_rate
    return Triplets(
        angle=angles,
        range=0.5 * sound_speed * t_star,
        strength=strength,
        valid=valid,
        phase_residual=residual,
    )


def _peak_time(env, peak, strength, halves, phase_smoothing):
    return peak.astype(np.float64), None


def _centroid_time(env, peak, strength, halves, phase_smoothing):
    index = np.array(
        [centroid_index(env[a], peak[a]) if strength[a] > 0 else np.nan
         for a in range(env.shape[0])]
    )  # fmt: skip
    return index, None


def _phase_time(env, peak, strength, halves, phase_smoothing):
    return zero_crossing_indices(halves, env, peak, phase_smoothing, max(2, 2 * phase_smoothing))


@dataclass(frozen=True)
class Detector:
    """One row of the table of detectors.

    Attributes
    ----------
    name : str
        The detector's name (``PingConfig.detector``, ``[imaging] detector``).
    summary : str
        One line for people.
    split_aperture : bool
        It needs the left- and right-half beams (``detect``'s ``halves``).
    fused_peak : bool
        It reads nothing but the envelope's maximum, so a ping mode's fused envelope/peak
        kernel can serve it (``PingMode.fast_peak``).
    refusal : str
        Why a beam may give no triplet besides the noise test (for figure legends), or "".
    timing : callable
        ``timing(envelopes, peak, strength, halves, phase_smoothing)`` -> (sub-sample index
        of t* per beam, NaN where the detector refuses; the fit residual per beam or None).
    """

    name: str
    summary: str
    split_aperture: bool
    fused_peak: bool
    refusal: str
    timing: object


DETECTOR_TABLE = {
    detector.name: detector
    for detector in (
        Detector("peak", "the envelope's maximum (the paper's)", False, True, "", _peak_time),
        Detector(
            "centroid",
            "the energy centroid of the envelope above -6 dB",
            False,
            False,
            "",
            _centroid_time,
        ),  # fmt: skip
        Detector(
            "phase",
            "the split-aperture zero crossing of the half-array phase difference",
            True,
            False,
            "no phase zero in the main lobe",
            _phase_time,
        ),  # fmt: skip
    )
}
"""Every detector by name; see the module docstring. Nothing else in sonarsim switches on a
detector's name."""
DETECTORS = tuple(DETECTOR_TABLE)
