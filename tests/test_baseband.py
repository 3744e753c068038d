"""Complex baseband: demodulation and phase-corrected delay-and-sum against NumPy twins, and
the same triplets as the RF chain."""

import math

import numpy as np
import pytest

import sonarsim
from sonarsim.baseband import delay_and_sum_iq, demodulate, lowpass_taps
from sonarsim.beamforming import plane_wave_delays
from sonarsim.echoes import synthesize_echoes

from . import reference


@pytest.mark.kernel
def test_demodulation_matches_reference(rng):
    signals = rng.normal(size=(3, 205))
    iq = demodulate(signals, sample_rate=5e6, carrier=500e3, decimation=10, start_time=1e-3)
    expected = reference.demodulate(signals, lowpass_taps(5e6, 10), 10, 500e3, 1e-3, 5e6)
    np.testing.assert_allclose(iq, expected, rtol=0, atol=1e-12 * np.abs(expected).max())


@pytest.mark.kernel
def test_baseband_das_matches_reference(rng):
    iq = rng.normal(size=(6, 120)) + 1j * rng.normal(size=(6, 120))
    element_x = (np.arange(6) - 2.5) * 1.5e-3
    angles = rng.uniform(-1.0, 1.0, 4)
    beams = delay_and_sum_iq(
        iq, sample_rate=5e5, element_x=element_x, angles=angles, sound_speed=1500.0, carrier=500e3
    )
    tau = plane_wave_delays(element_x, angles, 1500.0)
    expected = reference.delay_and_sum_iq(
        iq, tau * 5e5, np.exp(2j * np.pi * 500e3 * tau), np.ones(6), 4
    )
    np.testing.assert_allclose(beams, expected, rtol=1e-12, atol=1e-12 * np.abs(expected).max())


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
            element_x=array.element_x,
            angles=angles,
            sound_speed=1500.0,
            carrier=array.frequency,
        )
        rf_beams = sonarsim.delay_and_sum(
            signals, sample_rate=5e6, element_x=array.element_x, angles=angles, sound_speed=1500.0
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
