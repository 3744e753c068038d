"""Element signals of one ping: echo synthesis, time-varying gain and sensor noise."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from sonarsim._kernels.echo_level import present_power
from sonarsim._kernels.echoes import Receivers, Scatterers, synthesize
from sonarsim._kernels.echoes_baseband import synthesize_baseband
from sonarsim.acoustics.acquisition import Acquisition
from sonarsim.acoustics.noise import add_gaussian_noise
from sonarsim.errors import SonarsimInputError

if TYPE_CHECKING:
    from sonarsim.acoustics.array import LineArray
    from sonarsim.acoustics.pulse import ToneBurst


def sample_times(start_time: float, n_samples: int, sample_rate: float) -> np.ndarray:
    """t_n = start_time + n / sample_rate, s, shape (n_samples,).

    Parameters
    ----------
    start_time : float
        Time of sample 0, s.
    n_samples : int
        Number of samples.
    sample_rate : float
        Sample rate, Hz.

    Returns
    -------
    ndarray, shape (n_samples,)
        The sample times t_n, s.
    """
    return start_time + np.arange(n_samples) / sample_rate


def synthesize_echoes(
    scatterer_x: ArrayLike,
    scatterer_z: ArrayLike,
    reflectivity: ArrayLike,
    *,
    vehicle_x: float,
    vehicle_z: float,
    acquisition: Acquisition | None = None,
    array: LineArray | None = None,
    pulse: ToneBurst | None = None,
    sample_rate: float = 5e6,
    start_time: float = 0.0,
    n_samples: int,
    absorption_db_per_m: float | None = None,
    tvg: bool = True,
    noise_level: float = 0.5,
    rng: np.random.Generator | None = None,
) -> np.ndarray:
    """Received time series of every element for one ping (paper §3.1).

    An ideal point source at the array centre (vehicle_x, vehicle_z) emits ``pulse``; each
    scatterer m returns it with two-way travel time, spherical spreading 1/(r_tx r_rx) and
    absorption, times its complex reflectivity C_m.

    Parameters
    ----------
    scatterer_x : array_like, shape (M,)
        Horizontal positions of the scatterers, m.
    scatterer_z : array_like, shape (M,)
        Elevations of the scatterers, m, below ``vehicle_z``.
    reflectivity : array_like, shape (M,)
        Complex reflectivities C_m (dimensionless; see seabed_scatterers).
    vehicle_x : float
        Horizontal position of the array centre, m.
    vehicle_z : float
        Elevation of the array centre, m.
    acquisition : Acquisition or None
        The array, its medium and the pulse; or None: built from ``array``, ``pulse`` and
        ``absorption_db_per_m`` (pass either it or those, not both).
    array : LineArray or None
        The receiving array (None, the default: the paper's 40 elements, 1.5 mm, 500 kHz,
        1500 m/s).
    pulse : ToneBurst or None
        The transmitted pulse (None, the default: 500 kHz, 100 kHz bandwidth).
    sample_rate : float, default 5e6
        Sample rate, Hz; above 2 (f0 + B) of the pulse.
    start_time : float, default 0.0
        Time of sample 0 after emission, s (range gating).
    n_samples : int
        Number of samples per element, 1 to 1e8.
    absorption_db_per_m : float or None
        Absorption, dB/m; None (the default) = Francois-Garrison at the pulse's carrier
        (10 degC, 35 ppt, pH 8, surface); 0 disables absorption.
    tvg : bool, default True
        Apply the acquisition's time-varying gain (Acquisition.time_varying_gain).
    noise_level : float, default 0.5
        >= 0: additive white Gaussian noise with standard deviation noise_level x the RMS
        seabed echo amplitude on one element (after TVG, over the samples where the echo is
        present; docs/model.md §3: 0.5). Dimensionless.
    rng : numpy.random.Generator or None
        The noise's generator, required when noise_level > 0.

    Returns
    -------
    ndarray, shape (n_elements, n_samples)
        float64: pressure, arbitrary units (1 = a unit-reflectivity scatterer at 1 m
        without absorption, before TVG).
    """
    acquisition, x, z, c_m = _checked_synthesis(
        scatterer_x, scatterer_z, reflectivity, vehicle_x=vehicle_x, vehicle_z=vehicle_z,
        acquisition=acquisition, array=array, pulse=pulse,
        absorption_db_per_m=absorption_db_per_m, start_time=start_time, n_samples=n_samples,
        noise_level=noise_level, rng=rng,
    )  # fmt: skip
    pulse = acquisition.pulse
    if not (math.isfinite(sample_rate) and sample_rate > 2 * (pulse.frequency + pulse.bandwidth)):
        raise SonarsimInputError(
            f"sample_rate = {sample_rate!r}: must exceed 2 (f0 + B) = "
            f"{2 * (pulse.frequency + pulse.bandwidth):g} Hz for the RF pulse"
        )
    out = _synthesized(synthesize, np.float64, acquisition, (x, z, c_m), vehicle_x, vehicle_z,
                       start_time, sample_rate, n_samples, tvg)  # fmt: skip
    if noise_level > 0:
        add_gaussian_noise(out, noise_level * echo_rms(out), rng)
    return out


def synthesize_echoes_baseband(
    scatterer_x: ArrayLike,
    scatterer_z: ArrayLike,
    reflectivity: ArrayLike,
    *,
    vehicle_x: float,
    vehicle_z: float,
    acquisition: Acquisition | None = None,
    sample_rate: float = 500e3,
    start_time: float = 0.0,
    n_samples: int,
    rf_sample_rate: float = 5e6,
    tvg: bool = True,
    noise_level: float = 0.5,
    rng: np.random.Generator | None = None,
) -> np.ndarray:
    """Complex baseband of every element's signal for one ping, synthesised directly at the
    baseband rate: what ``synthesize_echoes`` gives at RF, demodulated at the pulse's carrier
    f0 (the RF signal is Re{e~(t) e^{i 2 pi f0 t}}).

    For each element and scatterer the complex envelope of the delayed, attenuated pulse,
    a C_m e^{-i omega tau} g(t - tau), is evaluated at the baseband samples (exact for the
    Gaussian tone burst, whose complex envelope is g); no RF samples are made.

    Parameters
    ----------
    scatterer_x : array_like, shape (M,)
        Horizontal positions of the scatterers, m (as in synthesize_echoes).
    scatterer_z : array_like, shape (M,)
        Elevations of the scatterers, m, below ``vehicle_z`` (as in synthesize_echoes).
    reflectivity : array_like, shape (M,)
        Complex reflectivities C_m, dimensionless (as in synthesize_echoes).
    vehicle_x : float
        Horizontal position of the array centre, m (as in synthesize_echoes).
    vehicle_z : float
        Elevation of the array centre, m (as in synthesize_echoes).
    acquisition : Acquisition or None
        The array, its medium and the pulse (None, the default: the paper's array, pulse
        and absorption).
    sample_rate : float, default 500e3
        The complex sample rate, Hz (at least twice the pulse bandwidth).
    start_time : float, default 0.0
        Time of sample 0 after emission, s, on the baseband grid (as in synthesize_echoes).
    n_samples : int
        Number of samples per element on the baseband grid (as in synthesize_echoes).
    rf_sample_rate : float, default 5e6
        The RF rate of the sensor whose noise is modelled, Hz, >= sample_rate: white noise
        of sigma_e per RF sample (sigma_e = noise_level x the element's RMS echo at RF, as
        synthesize_echoes draws it) has, in complex baseband at f_b, the same in-band
        density with sigma_e sqrt(2 f_b / f_s) on each part.
    tvg : bool, default True
        Apply the acquisition's time-varying gain (as in synthesize_echoes).
    noise_level : float, default 0.5
        >= 0, dimensionless, as in synthesize_echoes.
    rng : numpy.random.Generator or None
        The noise's generator, required when noise_level > 0 (as in synthesize_echoes).

    Returns
    -------
    ndarray, shape (n_elements, n_samples)
        complex128: the complex envelope, in the units of synthesize_echoes (its modulus is
        the RF signal's envelope).
    """
    acquisition, x, z, c_m = _checked_synthesis(
        scatterer_x, scatterer_z, reflectivity, vehicle_x=vehicle_x, vehicle_z=vehicle_z,
        acquisition=acquisition, array=None, pulse=None, absorption_db_per_m=None,
        start_time=start_time, n_samples=n_samples, noise_level=noise_level, rng=rng,
    )  # fmt: skip
    bandwidth = acquisition.pulse.bandwidth
    if not (math.isfinite(sample_rate) and sample_rate >= 2 * bandwidth):
        raise SonarsimInputError(
            f"sample_rate = {sample_rate!r}: must be at least 2 B = {2 * bandwidth:g} Hz for the "
            "complex envelope of the pulse"
        )
    if not (math.isfinite(rf_sample_rate) and rf_sample_rate >= sample_rate):
        raise SonarsimInputError(
            f"rf_sample_rate = {rf_sample_rate!r}: must be finite and >= sample_rate (Hz)"
        )
    out = _synthesized(synthesize_baseband, np.complex128, acquisition, (x, z, c_m), vehicle_x,
                       vehicle_z, start_time, sample_rate, n_samples, tvg)  # fmt: skip
    if noise_level > 0:
        sigma_rf = noise_level * echo_rms(out) / math.sqrt(2.0)  # RF RMS = |e~| / sqrt 2
        add_gaussian_noise(out, sigma_rf * math.sqrt(2.0 * sample_rate / rf_sample_rate), rng)
    return out


def _synthesized(kernel, dtype, acquisition, scatterers, vehicle_x, vehicle_z, start_time,
                 sample_rate, n_samples, tvg):  # fmt: skip
    """The element signals that ``kernel`` (the RF or the baseband echo kernel) writes for
    ``scatterers`` = (x, z, C_m), after the acquisition's time-varying gain when ``tvg``."""
    array = acquisition.array
    out = np.zeros((array.n_elements, int(n_samples)), dtype=dtype)
    kernel(
        Receivers(
            vehicle_x + array.element_x, float(vehicle_z), float(vehicle_x), float(vehicle_z)
        ),
        scatterer_set(*scatterers),
        acquisition.recording(start_time, sample_rate),
        out,
    )
    if tvg:
        times = sample_times(start_time, n_samples, sample_rate)
        out *= acquisition.time_varying_gain(times)[None, :]
    return out


def _checked_synthesis(scatterer_x, scatterer_z, reflectivity, *, vehicle_x, vehicle_z,
                       acquisition, array, pulse, absorption_db_per_m, start_time, n_samples,
                       noise_level, rng):  # fmt: skip
    """The checks shared by RF and baseband synthesis: (acquisition, x, z, C_m) as arrays."""
    if acquisition is None:
        acquisition = Acquisition(array=array, pulse=pulse, absorption_db_per_m=absorption_db_per_m)
    elif not (array is None and pulse is None and absorption_db_per_m is None):
        raise SonarsimInputError(
            "pass acquisition=... or array, pulse and absorption_db_per_m, not both: the "
            "acquisition carries them"
        )
    x = np.ascontiguousarray(scatterer_x, dtype=np.float64)
    z = np.ascontiguousarray(scatterer_z, dtype=np.float64)
    c_m = np.asarray(reflectivity, dtype=np.complex128)
    if x.ndim != 1 or z.shape != x.shape or c_m.shape != x.shape:
        raise SonarsimInputError(
            f"scatterer_x, scatterer_z, reflectivity must be 1-D of one length, got "
            f"{x.shape}, {z.shape}, {c_m.shape}"
        )
    for name, value in (("scatterer_x", x), ("scatterer_z", z)):
        if not np.all(np.isfinite(value)):
            raise SonarsimInputError(f"{name} contains NaN or infinite values")
    if not np.all(np.isfinite(c_m)):
        raise SonarsimInputError("reflectivity contains NaN or infinite values")
    if not (isinstance(n_samples, (int, np.integer)) and 0 < n_samples <= 100_000_000):
        raise SonarsimInputError(f"n_samples = {n_samples!r}: must be an integer in [1, 1e8]")
    if not (math.isfinite(vehicle_x) and math.isfinite(vehicle_z) and math.isfinite(start_time)):
        raise SonarsimInputError("vehicle_x, vehicle_z and start_time must be finite")
    if not (math.isfinite(noise_level) and noise_level >= 0):
        raise SonarsimInputError(f"noise_level = {noise_level!r}: must be >= 0")
    if noise_level > 0 and rng is None:
        raise SonarsimInputError("noise_level > 0 needs rng (a numpy.random.Generator)")
    if np.any(z >= vehicle_z):
        raise SonarsimInputError("scatterers must lie below the array (z < vehicle_z)")
    # both echo kernels take the receive leg's absorption as exp(-alpha (r_rx - r_tx)) in
    # their multiply-add exp (echoes.pulse_start), exact for alpha |r_rx - r_tx| <= 1
    reach = np.max(np.abs(acquisition.array.element_x))  # m, element from the source
    if acquisition.absorption_db_per_m * math.log(10.0) / 20.0 * reach > 1.0:
        raise SonarsimInputError(
            f"absorption {acquisition.absorption_db_per_m:g} dB/m over the array's half-length "
            f"{reach:g} m exceeds 8.7 dB: outside the echo kernels' exact range"
        )
    return acquisition, x, z, c_m


def echo_rms(signals):
    """RMS echo amplitude on one element, over the samples where each element's echo is
    present (first to last non-zero sample), averaged over elements: sqrt of the mean over
    the elements that have an echo of mean |x|^2 over that span (real or complex signals)."""
    signals = np.ascontiguousarray(signals)
    if signals.ndim == 1:
        signals = signals[None, :]
    power = np.zeros(signals.shape[0])
    present = np.zeros(signals.shape[0], dtype=np.bool_)
    present_power(signals, power, present)
    return math.sqrt(np.mean(power[present])) if present.any() else 0.0


def scatterer_set(x, z, reflectivity):
    """The kernels' Scatterers: contiguous float64 positions (m) and reflectivity parts."""
    reflectivity = np.asarray(reflectivity)
    return Scatterers(
        np.ascontiguousarray(x, dtype=np.float64),
        np.ascontiguousarray(z, dtype=np.float64),
        np.ascontiguousarray(reflectivity.real, dtype=np.float64),
        np.ascontiguousarray(reflectivity.imag, dtype=np.float64),
    )
