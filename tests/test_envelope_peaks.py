"""The fused envelope/peak kernel: closed-form envelopes, its NumPy twin, the Hilbert envelope."""

import numpy as np
import pytest

from sonarsim import testing as reference
from sonarsim.acoustics.detection import envelope, envelope_filter, envelope_peaks
from sonarsim.errors import SonarsimInputError

pytestmark = pytest.mark.kernel

FS, F0 = 5e6, 500e3


def gaussian_bursts(rng, n_beams, n_samples, start_time=0.0):
    """One Gaussian tone burst per beam (100 kHz -6 dB bandwidth) at a random time, phase and
    amplitude; returns the beams, the burst times and amplitudes."""
    t = start_time + np.arange(n_samples) / FS
    sigma = np.sqrt(2 * np.log(2)) / (np.pi * 100e3)  # envelope sigma of a 100 kHz -6 dB band
    centre = rng.uniform(t[0] + 8 * sigma, t[-1] - 8 * sigma, n_beams)
    amplitude = rng.uniform(0.5, 3.0, n_beams)
    phase = rng.uniform(0, 2 * np.pi, n_beams)
    shape = np.exp(-0.5 * ((t[None, :] - centre[:, None]) / sigma) ** 2)
    beams = amplitude[:, None] * shape * np.cos(2 * np.pi * F0 * t[None, :] + phase[:, None])
    return beams, t, centre, amplitude, amplitude[:, None] * shape


def test_envelope_and_peak_of_gaussian_bursts_match_the_closed_form(rng):
    start = 2e-3
    beams, t, centre, amplitude, exact = gaussian_bursts(rng, 12, 6000, start_time=start)
    coarse, index, value = envelope_peaks(beams, sample_rate=FS, carrier=F0, start_time=start)
    assert coarse.shape == (12, 600)
    np.testing.assert_allclose(coarse, exact[:, ::10], atol=1e-3 * amplitude.max())
    # the peak: within one sample of the burst centre (the Gaussian's top is flat to 1e-4)
    assert np.all(np.abs(t[index] - centre) <= 1.0 / FS)
    np.testing.assert_allclose(value, amplitude, rtol=1e-3)


def test_kernel_matches_its_numpy_twin_on_noise(rng):
    beams = rng.normal(size=(7, 1234))
    start = rng.uniform(0, 1e-3)
    coarse, index, value = envelope_peaks(
        beams, sample_rate=FS, carrier=F0, start_time=start, decimation=7
    )
    taps = envelope_filter(FS, F0)
    expected = reference.envelope_peaks(beams, taps, 7, F0, FS, start)
    np.testing.assert_allclose(coarse, expected[0], rtol=1e-10, atol=1e-12)
    np.testing.assert_array_equal(index, expected[1])
    np.testing.assert_allclose(value, expected[2], rtol=1e-10)


def test_agrees_with_the_hilbert_envelope_on_band_limited_beams(rng):
    beams, *_ = gaussian_bursts(rng, 20, 8000)
    beams += 0.3 * np.roll(gaussian_bursts(rng, 20, 8000)[0], 1, axis=0)  # a weaker second echo
    _, index, value = envelope_peaks(beams, sample_rate=FS, carrier=F0)
    hilbert_envelope = envelope(beams)
    hilbert_index = np.argmax(hilbert_envelope, axis=1)
    assert np.all(np.abs(index - hilbert_index) <= 1)
    np.testing.assert_allclose(value, hilbert_envelope.max(axis=1), rtol=2e-3)


def test_filter_has_unit_gain_and_stops_the_mixing_image():
    taps = envelope_filter(FS, F0)
    assert taps.size == 37 and taps.size % 2 == 1
    assert taps.sum() == pytest.approx(1.0, rel=1e-12)
    response = np.abs(np.fft.rfft(taps, 1 << 16))
    freq = np.fft.rfftfreq(1 << 16, 1 / FS)
    assert response[freq <= 150e3].min() > 0.99  # the pulse's band passes
    assert response[(freq >= 850e3) & (freq <= 1.15e6)].max() < 1e-3  # the 2 f0 image stops


@pytest.mark.parametrize(
    "kwargs, fragment",
    [
        (dict(beams=np.ones(10)), "shape"),
        (dict(carrier=3e6), "carrier"),
        (dict(carrier=float("nan")), "carrier"),
        (dict(decimation=0), "decimation"),
    ],
)
def test_rejects_bad_input(kwargs, fragment):
    args = dict(beams=np.ones((2, 50)), sample_rate=FS, carrier=F0) | kwargs
    with pytest.raises(SonarsimInputError, match=fragment):
        envelope_peaks(**args)


def test_analytic_signal_of_gated_bursts_in_a_prime_length_window(rng):
    """Gaussian tone bursts g(t) cos(w t + p) in a window of prime length (20,011 samples),
    zero outside a gate: b + i H b is g(t) e^{i (w t + p)} (the closed form, exact to
    e^{-(w sigma)^2 / 2} ~ 1e-29 here), and zero outside the transformed span."""
    from sonarsim.acoustics.detection import ANALYTIC_MARGIN, analytic_signal

    fs, f0, sigma, n = 5e6, 500e3, 3.7e-6, 20_011
    t = np.arange(n) / fs
    centres = rng.uniform(0.3, 0.5, size=3) * n / fs
    phases = rng.uniform(0, 2 * np.pi, size=3)
    expected = np.exp(-0.5 * ((t[None, :] - centres[:, None]) / sigma) ** 2) * np.exp(
        1j * (2 * np.pi * f0 * t[None, :] + phases[:, None])
    )
    gate = np.abs(expected) > 1e-12
    beams = np.where(gate, expected.real, 0.0)
    result = analytic_signal(beams)
    np.testing.assert_allclose(result, np.where(gate, expected, result), atol=1e-9)
    first, last = np.flatnonzero(gate.any(axis=0))[[0, -1]]
    assert np.all(result[:, : first - ANALYTIC_MARGIN] == 0)
    assert np.all(result[:, last + ANALYTIC_MARGIN + 1 :] == 0)
    np.testing.assert_allclose(envelope(beams)[gate], np.abs(expected)[gate], atol=1e-9)


def test_a_beam_of_noise_alone_has_no_echo_and_an_echo_above_it_has(rng):
    """Complex Gaussian noise: its envelope is Rayleigh, median s sqrt(2 ln 2), largest of N
    samples near s sqrt(2 ln N) (closed forms written here). No beam of noise alone passes the
    6 dB margin; an echo 3 times the largest noise sample does, gated or not."""
    from sonarsim.acoustics.detection import echo_above_noise

    n, beams, s = 20_000, 40, rng.uniform(0.5, 2.0)
    noise = np.abs(rng.normal(0, s, (beams, n)) + 1j * rng.normal(0, s, (beams, n)))
    assert np.median(noise) == pytest.approx(s * np.sqrt(2 * np.log(2)), rel=0.02)
    assert np.median(noise.max(axis=1)) == pytest.approx(s * np.sqrt(2 * np.log(n)), rel=0.1)
    assert not np.any(echo_above_noise(noise.max(axis=1), noise))
    echo = 3 * s * np.sqrt(2 * np.log(n))
    with_echo = noise.copy()
    with_echo[:, rng.integers(0, n, beams)] = echo
    assert np.all(echo_above_noise(with_echo.max(axis=1), with_echo))
    gated = np.zeros((beams, 3 * n))  # zeros outside the gate do not lower the floor
    gated[:, n : 2 * n] = with_echo
    assert np.all(echo_above_noise(gated.max(axis=1), gated))
    gated[:, n : 2 * n] = noise
    assert not np.any(echo_above_noise(gated.max(axis=1), gated))
