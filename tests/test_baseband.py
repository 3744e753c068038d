"""Complex baseband: demodulation and phase-corrected delay-and-sum against NumPy twins, and
the same triplets as the RF chain."""

import math

import numpy as np
import pytest

import sonarsim
from sonarsim import testing as reference
from sonarsim.acoustics.baseband import delay_and_sum_iq, demodulate, lowpass_taps
from sonarsim.acoustics.beamforming import plane_wave_delays
from sonarsim.acoustics.echoes import synthesize_echoes


@pytest.mark.kernel
def test_demodulation_matches_reference(rng):
    signals = rng.normal(size=(3, 205))
    iq = demodulate(signals, sample_rate=5e6, carrier=500e3, decimation=10, start_time=1e-3)
    expected = reference.demodulate(signals, lowpass_taps(5e6, 10), 10, 500e3, 1e-3, 5e6)
    np.testing.assert_allclose(iq, expected, rtol=0, atol=1e-12 * np.abs(expected).max())


@pytest.mark.kernel
def test_baseband_lagrange_das_matches_reference(rng):
    iq = rng.normal(size=(6, 120)) + 1j * rng.normal(size=(6, 120))
    element_x = (np.arange(6) - 2.5) * 1.5e-3
    angles = rng.uniform(-1.0, 1.0, 4)
    beams = delay_and_sum_iq(
        iq,
        sample_rate=5e5,
        element_x=element_x,
        angles=angles,
        sound_speed=1500.0,
        carrier=500e3,
        interpolation="lagrange",
    )
    tau = plane_wave_delays(element_x, angles, 1500.0)
    expected = reference.delay_and_sum_iq(
        iq, tau * 5e5, np.exp(2j * np.pi * 500e3 * tau), np.ones(6), 4
    )
    np.testing.assert_allclose(beams, expected, rtol=1e-12, atol=1e-12 * np.abs(expected).max())


@pytest.mark.kernel
@pytest.mark.parametrize("n_elements, n_samples", [(9, 2500), (4, 130), (40, 1100)])
def test_baseband_polyphase_das_matches_reference(rng, n_elements, n_samples):
    """Several time blocks (block 1024), a short last element group, random weights and
    steering angles over the whole half-space, delays of many samples."""
    iq = rng.normal(size=(n_elements, n_samples)) + 1j * rng.normal(size=(n_elements, n_samples))
    element_x = np.sort(rng.uniform(-0.2, 0.2, n_elements))
    angles = rng.uniform(-1.5, 1.5, 5)
    weights = rng.uniform(0.5, 1.5, n_elements)
    beams = delay_and_sum_iq(
        iq,
        sample_rate=5e5,
        element_x=element_x,
        angles=angles,
        sound_speed=1500.0,
        carrier=500e3,
        weights=weights,
    )
    tau = plane_wave_delays(element_x, angles, 1500.0)
    expected = reference.delay_and_sum_iq_polyphase(
        iq, tau * 5e5, np.exp(2j * np.pi * 500e3 * tau), weights, 6, 8
    )
    np.testing.assert_allclose(beams, expected, rtol=0, atol=1e-12 * np.abs(expected).max())


@pytest.mark.kernel
@pytest.mark.parametrize("group", [4, 2])
def test_baseband_polyphase_kernel_for_each_group_size(rng, group):
    """Both element-group layouts (the host picks one: das_baseband_polyphase.GROUP), called
    directly, with 7 elements (a short last group either way) and 2 blocks of 1024."""
    from sonarsim._kernels.das_baseband_polyphase import (
        delay_and_sum_baseband_polyphase as kernel,
    )

    iq = rng.normal(size=(7, 1500)) + 1j * rng.normal(size=(7, 1500))
    element_x = np.sort(rng.uniform(-0.3, 0.3, 7))
    tau = plane_wave_delays(element_x, rng.uniform(-1.5, 1.5, 5), 1500.0)
    phases = np.exp(2j * np.pi * 500e3 * tau)
    weights = rng.uniform(0.5, 1.5, 7)
    out = np.zeros((5, 1500), dtype=complex)
    kernel(
        np.ascontiguousarray(iq.real),
        np.ascontiguousarray(iq.imag),
        np.ascontiguousarray(tau * 5e5),
        np.ascontiguousarray(phases.real),
        np.ascontiguousarray(phases.imag),
        weights,
        6,
        8,
        1024,
        group,
        out,
    )
    expected = reference.delay_and_sum_iq_polyphase(iq, tau * 5e5, phases, weights, 6, 8)
    np.testing.assert_allclose(out, expected, rtol=0, atol=1e-12 * np.abs(expected).max())


def test_baseband_polyphase_is_close_to_the_band_limited_delay(rng):
    """A band-limited complex envelope (Gaussian, 100 kHz bandwidth at 500 kHz) delayed by
    random fractions: polyphase and 4-point Lagrange beams against the exact delayed envelope
    (closed form), the polyphase one at least as close."""
    fs, sigma = 5e5, sonarsim.acoustics.ToneBurst().sigma  # 3.75 us: 1.9 samples
    t = np.arange(400) / fs
    element_x = (np.arange(8) - 3.5) * 1.5e-3
    angle = rng.uniform(-0.8, 0.8)
    tau = plane_wave_delays(element_x, np.array([angle]), 1500.0)[0] * 40  # several samples
    centre = 200 / fs
    # element l holds the envelope arriving tau_l early: q_l(t) = g(t - centre + tau_l)
    rotation = np.exp(1j * rng.uniform(-np.pi, np.pi))
    iq = rotation * np.exp(-0.5 * ((t[None, :] - centre + tau[:, None]) / sigma) ** 2)
    exact = rotation * np.exp(-0.5 * ((t - centre + 2 * tau[:, None]) / sigma) ** 2)
    errors = {}
    for interpolation in ("polyphase", "lagrange"):
        beams = delay_and_sum_iq(
            iq,
            sample_rate=fs,
            element_x=element_x * 40,
            angles=np.array([angle]),
            sound_speed=1500.0,
            carrier=1.0,  # phases ~ 1: this checks the envelope's interpolation
            interpolation=interpolation,
        )
        expected = (exact * np.exp(2j * np.pi * 1.0 * tau)[:, None]).sum(axis=0)
        errors[interpolation] = np.abs(beams[0] - expected).max() / np.abs(expected).max()
    assert errors["polyphase"] < 3e-3  # measured 0.2-1.7e-3; 4-point Lagrange 0.5-5e-3
    assert errors["polyphase"] <= errors["lagrange"]


def test_baseband_das_rejects_bad_input(rng):
    iq = rng.normal(size=(4, 50)) + 0j
    element_x = (np.arange(4) - 1.5) * 1.5e-3
    kwargs = dict(sample_rate=5e5, element_x=element_x, angles=[0.1], sound_speed=1500.0)
    bad = iq.copy()
    bad[1, 3] = np.nan
    cases = [
        (dict(iq=bad, carrier=5e5), "NaN"),
        (dict(iq=iq, carrier=5e5, interpolation="cubic"), "interpolation"),
        (dict(iq=iq, carrier=5e5, n_taps=3), "n_taps"),
        (dict(iq=iq, carrier=5e5, upsampling=1), "upsampling"),
        (dict(iq=iq, carrier=-1.0), "carrier"),
        (dict(iq=iq, carrier=5e5, weights=np.ones(3)), "weights"),
        (dict(iq=iq[:3], carrier=5e5), "shape"),
    ]
    for extra, message in cases:
        with pytest.raises(sonarsim.SonarsimInputError, match=message):
            delay_and_sum_iq(**{**kwargs, **extra})
    with pytest.raises(sonarsim.SonarsimInputError, match="angles"):
        delay_and_sum_iq(iq, **{**kwargs, "angles": [2.0]}, carrier=5e5)


def test_tone_demodulates_to_its_amplitude_and_phase(rng):
    amplitude, phase = rng.uniform(0.5, 2.0), rng.uniform(-np.pi, np.pi)
    t = np.arange(4000) / 5e6
    tone = amplitude * np.cos(2 * np.pi * 500e3 * t + phase)
    iq = demodulate(tone[None, :], sample_rate=5e6, carrier=500e3, decimation=10)
    middle = iq[0, 50:350]
    np.testing.assert_allclose(np.abs(middle), amplitude, rtol=1e-3)
    np.testing.assert_allclose(np.angle(middle * np.exp(-1j * phase)), 0.0, atol=1e-3)


def test_iq_path_gives_the_rf_triplets(rng):
    array = sonarsim.acoustics.LineArray()
    angles = np.radians(np.arange(-45, 46, 1.0))
    resolution = sonarsim.acoustics.ToneBurst().range_resolution(1500.0)
    for _ in range(3):
        r, angle = rng.uniform(6, 25), math.radians(rng.uniform(-40, 40))
        start = 2 * (r - 1.0) / 1500.0
        signals = synthesize_echoes(
            np.array([1.0 + r * math.sin(angle)]),
            np.array([30.0 - r * math.cos(angle)]),
            np.array([1 + 0j]),
            vehicle_x=1.0,
            vehicle_z=30.0,
            start_time=start,
            n_samples=int(4.0 / 1500 * 5e6),
            noise_level=0.0,
        )
        iq = demodulate(
            signals, sample_rate=5e6, carrier=array.frequency, decimation=10, start_time=start
        )
        iq_beams = delay_and_sum_iq(
            iq,
            sample_rate=5e5,
            array=array,
            angles=angles,
        )
        rf_beams = sonarsim.acoustics.delay_and_sum(
            signals,
            sample_rate=5e6,
            array=array,
            angles=angles,
        )
        iq_t = sonarsim.acoustics.detect(
            None,
            envelopes=np.abs(iq_beams),
            angles=angles,
            sample_rate=5e5,
            sound_speed=1500.0,
            start_time=start,
            detector="centroid",
        )
        rf_t = sonarsim.acoustics.detect(
            rf_beams,
            angles=angles,
            sample_rate=5e6,
            sound_speed=1500.0,
            start_time=start,
            detector="centroid",
        )
        best = np.argmax(rf_t.strength)
        assert np.argmax(iq_t.strength) == best
        assert abs(iq_t.range[best] - rf_t.range[best]) < resolution
        assert iq_t.strength[best] == pytest.approx(rf_t.strength[best], rel=0.05)


def test_iq_ping_mode_matches_signal_mode_on_a_slope(right_slope):
    from sonarsim.ping.chain import PingConfig, ping

    ranges = {}
    for mode in ("signal", "iq"):
        config = PingConfig(
            mode=mode,
            noise_level=0.0,
            angles_deg=(-5, 15, 5.0),
            min_range=12,
            max_range=22,
            detector="phase",
        )
        result = ping(right_slope, 5.0, 30.0, config=config)
        ranges[mode] = np.where(result.triplets.valid, result.triplets.range, np.nan)
    both = np.isfinite(ranges["signal"]) & np.isfinite(ranges["iq"])
    assert both.sum() >= 3
    assert np.max(np.abs(ranges["signal"][both] - ranges["iq"][both])) < 0.0075


def test_baseband_synthesis_of_one_scatterer_is_the_closed_form(rng):
    """e~(t) = a C e^{-i omega tau} g(t - tau) for one scatterer, on every element: the delay,
    the 1 / (r_tx r_rx) spreading, the absorption and the carrier phase, written here."""
    from sonarsim.acoustics.acquisition import Acquisition
    from sonarsim.acoustics.echoes import synthesize_echoes_baseband

    acquisition = Acquisition(absorption_db_per_m=0.2)
    c, f0 = acquisition.sound_speed, acquisition.pulse.frequency
    sigma = acquisition.pulse.sigma
    sx, sz = rng.uniform(-3, 3), rng.uniform(-2, 2)
    vx, vz = rng.uniform(-1, 1), 12.0
    reflectivity = complex(rng.normal(), rng.normal())
    fb, start, n = 500e3, 2 * 9.0 / c, 4000
    out = synthesize_echoes_baseband(
        [sx], [sz], [reflectivity], vehicle_x=vx, vehicle_z=vz, acquisition=acquisition,
        sample_rate=fb, start_time=start, n_samples=n, tvg=False, noise_level=0.0,
    )  # fmt: skip
    t = start + np.arange(n) / fb
    for element in (0, 17, 39):
        ex = vx + acquisition.element_x[element]
        r_tx, r_rx = math.hypot(sx - vx, sz - vz), math.hypot(sx - ex, sz - vz)
        tau = (r_tx + r_rx) / c
        amplitude = 10 ** (-0.2 * (r_tx + r_rx) / 20) / (r_tx * r_rx)
        u = t - tau
        expected = amplitude * reflectivity * np.exp(-2j * np.pi * f0 * tau - u**2 / (2 * sigma**2))
        expected[np.abs(u) > acquisition.pulse.half_span] = 0
        np.testing.assert_allclose(out[element], expected, rtol=0, atol=1e-9 * amplitude)


def test_baseband_synthesis_is_rf_synthesis_demodulated(rng):
    """On a patch of seabed: direct baseband synthesis = RF synthesis followed by the reference
    demodulator, within the demodulator's own error (its FIR passes the pulse's band with
    ripple; checked against the demodulated RF on the same samples)."""
    from sonarsim.acoustics.acquisition import Acquisition
    from sonarsim.acoustics.echoes import synthesize_echoes_baseband

    acquisition = Acquisition()
    x, z, refl = sonarsim.seabed.seabed_scatterers(
        (-0.6, 0.6), lambda x: 0.4 * x, spacing=3e-3, rng=rng
    )
    fs, decimation = 5e6, 10
    start, n_rf = 2 * 16.5 / 1500.0, 20_000  # 16.5 m to 19.5 m: the echo (18-18.3 m) inside
    common = dict(vehicle_x=0.1, vehicle_z=18.0, acquisition=acquisition, tvg=True,
                  noise_level=0.0)  # fmt: skip
    rf = synthesize_echoes(x, z, refl, sample_rate=fs, start_time=start, n_samples=n_rf, **common)
    demodulated = reference.demodulate(
        rf, lowpass_taps(fs, decimation), decimation, 500e3, start, fs
    )
    direct = synthesize_echoes_baseband(
        x, z, refl, sample_rate=fs / decimation, start_time=start,
        n_samples=n_rf // decimation, **common,
    )  # fmt: skip
    peak = np.abs(demodulated).max()
    assert peak > 0
    error = np.abs(direct - demodulated).max() / peak
    assert error < 0.01, error
    # and the echo's energy is the same to 0.1 %
    assert np.sum(np.abs(direct) ** 2) == pytest.approx(np.sum(np.abs(demodulated) ** 2), rel=1e-3)


def test_baseband_synthesis_noise_has_the_rf_in_band_density(rng):
    from sonarsim.acoustics.acquisition import Acquisition
    from sonarsim.acoustics.echoes import echo_rms, synthesize_echoes_baseband

    x, z, refl = sonarsim.seabed.seabed_scatterers(
        (-0.5, 0.5), lambda x: 0 * x, spacing=3e-3, rng=rng
    )
    common = dict(vehicle_x=0.0, vehicle_z=10.0, acquisition=Acquisition(), sample_rate=5e5,
                  start_time=2 * 8.0 / 1500.0, n_samples=3000)  # fmt: skip
    clean = synthesize_echoes_baseband(x, z, refl, noise_level=0.0, **common)
    noisy = synthesize_echoes_baseband(x, z, refl, noise_level=0.5, rng=rng, **common)
    sigma_rf = 0.5 * echo_rms(np.abs(clean) / math.sqrt(2))
    noise = noisy - clean
    # E|n|^2 = 4 sigma_rf^2 f_b / f_s: the RF noise's one-sided density 2 sigma^2 / f_s over f_b
    assert np.mean(np.abs(noise) ** 2) == pytest.approx(4 * sigma_rf**2 * 5e5 / 5e6, rel=0.03)
    with pytest.raises(sonarsim.SonarsimInputError, match="2 B"):
        synthesize_echoes_baseband(x, z, refl, **dict(common, sample_rate=1e5), noise_level=0.0)
