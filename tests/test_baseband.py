"""Complex baseband: demodulation and phase-corrected delay-and-sum against NumPy twins, and
the same triplets as the RF chain."""

import math

import numpy as np
import pytest

import sonarsim
from sonarsim import testing as reference
from sonarsim.baseband import delay_and_sum_iq, demodulate, lowpass_taps
from sonarsim.beamforming import plane_wave_delays
from sonarsim.echoes import synthesize_echoes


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
    fs, sigma = 5e5, sonarsim.ToneBurst().sigma  # 3.75 us: 1.9 samples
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
    array = sonarsim.LineArray()
    angles = np.radians(np.arange(-45, 46, 1.0))
    resolution = sonarsim.ToneBurst().range_resolution(1500.0)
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
        rf_beams = sonarsim.delay_and_sum(
            signals,
            sample_rate=5e6,
            array=array,
            angles=angles,
        )
        iq_t = sonarsim.detect(
            None,
            envelopes=np.abs(iq_beams),
            angles=angles,
            sample_rate=5e5,
            sound_speed=1500.0,
            start_time=start,
            detector="centroid",
        )
        rf_t = sonarsim.detect(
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
    from sonarsim.imaging import PingConfig, ping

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
