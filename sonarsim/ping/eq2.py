"""The beam-level ping pipelines, modes "beam" and "baseband" (see sonarsim.ping.modes).

The paper's eq. 2: beams synthesised directly as sum_m q(t - 2 r_m/c) C_m BP(omega, beta_m,
theta), with no element signals and no beamforming; mode "baseband" evaluates it in complex
baseband at ``baseband_rate`` (the carrier phase e^{-i omega tau} carried by each scatterer's
weight), so the pulse spans ~10x fewer samples and no Hilbert transform is needed. The noise
is calibrated at the element level as mode "signal" adds it (docs/model.md section 3).
"""

import math

import numpy as np

from sonarsim._kernels.echoes import Beams, synthesize_beams
from sonarsim._kernels.echoes_baseband import synthesize_beams_baseband
from sonarsim.acoustics.echoes import echo_rms, sample_times, scatterer_set
from sonarsim.acoustics.noise import add_gaussian_noise


def gate_window(config, sound_speed, rate):
    """(start time s, n samples) of the range gate at ``rate`` Hz."""
    start = 2.0 * config.min_range / sound_speed
    n = int(math.ceil(2.0 * (config.max_range - config.min_range) / sound_speed * rate))
    return start, n


def _beam_level(scatterers, vehicle_x, vehicle_z, angles, acquisition, start, n, rate, *,
                baseband, n_elements, centre_offsets):  # fmt: skip
    """Eq. 2 beams (K, A, n) at ``rate`` of the sub-arrays centred ``centre_offsets`` (K)
    pitches from the array centre, after TVG: in baseband all K from one kernel pass, at RF
    one pass each."""
    x, z, reflectivity = scatterers
    offsets = np.asarray(centre_offsets, dtype=np.float64)
    out = np.zeros(
        (offsets.shape[0], angles.shape[0], n), dtype=np.complex128 if baseband else np.float64
    )
    beams = Beams(
        source_x=float(vehicle_x),
        source_z=float(vehicle_z),
        sin_angles=np.sin(angles),
        half_phase=float(acquisition.array.half_phase),
        n_elements=int(n_elements),
    )
    points = scatterer_set(x, z, reflectivity)
    record = acquisition.recording(start, rate)
    if baseband:
        synthesize_beams_baseband(beams, offsets, points, record, out)
    else:
        for k, offset in enumerate(offsets):
            synthesize_beams(beams, float(offset), points, record, out[k])
    out *= acquisition.time_varying_gain(sample_times(start, n, rate))[None, None, :]
    return out


def element_echo_rms(scatterers, vehicle_x, vehicle_z, config, acquisition):
    """RMS echo amplitude (after TVG) on one element at the array centre, as ``echo_rms``
    measures it on the element signals of mode "signal": eq. 2 for a one-element "array"
    (BP = 1) in complex baseband, whose RF signal has RMS |b~| / sqrt 2 over the echo."""
    start, n = gate_window(config, acquisition.sound_speed, config.baseband_rate)
    element = _beam_level(scatterers, vehicle_x, vehicle_z, np.zeros(1), acquisition, start, n,
                          config.baseband_rate, baseband=True, n_elements=1,
                          centre_offsets=(0.0,))  # fmt: skip
    return echo_rms(element[0]) / math.sqrt(2)


def beam_level_noise_sigma(scatterers, vehicle_x, vehicle_z, config, acquisition, n_summed=None,
                           *, baseband):  # fmt: skip
    """Noise sigma of one half-array beam in modes "beam" and "baseband", calibrated at the
    element level as mode "signal" is (docs/model.md section 3).

    Each element gets white noise of sigma_e = noise_level x (element echo RMS) per RF sample
    at ``sample_rate`` f_s; a beam of ``n_summed`` elements (default Ns // 2) sums that many
    independent noises, so a real RF half-beam carries sigma_e sqrt(n_summed). (Not Ns x the
    beam's echo RMS: seabed speckle arrives from many directions, so the beam echo grows like
    sqrt(Ns), not Ns.) In complex baseband (``baseband``) at f_b the same in-band noise density
    (one-sided 2 sigma^2 / f_s at RF, i.e. a complex envelope of two-sided density
    4 sigma^2 / f_s) needs E|n|^2 = 4 sigma^2 f_b / f_s: sigma sqrt(2 f_b / f_s) on each part,
    the noise that mode "iq" measures after its demodulation filter."""
    rms = element_echo_rms(scatterers, vehicle_x, vehicle_z, config, acquisition)
    n_summed = acquisition.n_elements // 2 if n_summed is None else n_summed
    sigma = config.noise_level * rms * math.sqrt(n_summed)
    if baseband:
        sigma *= math.sqrt(2.0 * config.baseband_rate / config.sample_rate)
    return sigma


def eq2_half_beams(scatterers, vehicle_x, vehicle_z, *, config, acquisition, rng, baseband):
    """Left and right half-array beams (A, n) by eq. 2 over the whole window, and their offset
    in it, 0: real at ``sample_rate``, or (``baseband``) complex at ``baseband_rate``; with
    element-calibrated noise.

    Each half is a sub-array: h_left = Ns // 2 elements centred h_right / 2 pitches left of
    the array centre and h_right = Ns - h_left centred h_left / 2 right of it (Ns / 4 either
    side for an even array)."""
    start, n = config.window(acquisition)
    half = acquisition.n_elements // 2
    sizes = (half, acquisition.n_elements - half)
    level = (scatterers, vehicle_x, vehicle_z, config.angles, acquisition, start, n, config.rate)
    if sizes[0] == sizes[1]:
        left, right = _beam_level(*level, baseband=baseband, n_elements=half,
                                  centre_offsets=(-0.5 * half, 0.5 * half))  # fmt: skip
    else:
        (left,) = _beam_level(*level, baseband=baseband, n_elements=sizes[0],
                              centre_offsets=(-0.5 * sizes[1],))  # fmt: skip
        (right,) = _beam_level(*level, baseband=baseband, n_elements=sizes[1],
                               centre_offsets=(0.5 * sizes[0],))  # fmt: skip
    if config.noise_level > 0:
        sigma = beam_level_noise_sigma(scatterers, vehicle_x, vehicle_z, config, acquisition,
                                       sizes[0], baseband=baseband)  # fmt: skip
        for part, size in zip((left, right), sizes, strict=True):  # sigma grows as sqrt(size)
            add_gaussian_noise(part, sigma * math.sqrt(size / sizes[0]), rng)
    return left, right, 0
