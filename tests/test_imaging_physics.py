"""The signal-level chain against closed forms: eq. 3, geometry, spreading and absorption."""

import math

import numpy as np
import pytest

import sonarsim
from sonarsim.acoustics.absorption import francois_garrison
from sonarsim.acoustics.acquisition import Acquisition
from sonarsim.acoustics.beamforming import delay_and_sum
from sonarsim.acoustics.detection import detect, envelope
from sonarsim.acoustics.echoes import echo_rms, synthesize_echoes
from sonarsim.acoustics.pulse import ToneBurst
from sonarsim.seabed.scatterers import seabed_scatterers

ARRAY = sonarsim.acoustics.LineArray()
FS = 5e6
C = 1500.0


FAR = 1.0e6
"""m: the source of the test's plane waves, far enough that the wavefront's curvature over the
6 cm array, x^2 / (2 FAR) = 4.5e-10 m, is 3e-13 s (1.5e-6 of a sample at 5 MHz)."""


def plane_wave(angle, times, pulse=None):
    """Element signals of a far-field wave from a source in direction ``angle`` (rad from the
    downward vertical, positive towards +x), from geometry: a source at (FAR sin angle,
    -FAR cos angle) from the array centre reaches element l, at (x_l, 0), after its distance
    / c; tau_l is that minus the centre's. (Not the package's plane_wave_delays: a sign error
    there would cancel on both sides.)"""
    source_x, source_z = FAR * math.sin(angle), -FAR * math.cos(angle)
    distance = np.hypot(source_x - ARRAY.element_x, source_z)
    tau = (distance - FAR) / C
    u = times[None, :] - tau[:, None]
    if pulse is None:
        return np.cos(2 * np.pi * ARRAY.frequency * u)
    return pulse(u)


def test_narrowband_plane_wave_reproduces_eq3_within_0_1_db(rng):
    phi = math.radians(rng.uniform(-50, 50))
    times = np.arange(3000) / FS
    signals = plane_wave(phi, times)
    angles = np.radians(np.linspace(-90, 90, 721))
    beams = delay_and_sum(
        signals,
        sample_rate=FS,
        array=ARRAY,
        angles=angles,
    )
    amplitude = np.sqrt(2 * np.mean(beams[:, 400:2600] ** 2, axis=1))  # steady state
    expected = np.abs(sonarsim.acoustics.beam_pattern(angles, phi))  # BP is even in sin b - sin t
    level = 20 * np.log10(amplitude / ARRAY.n_elements)
    expected_level = 20 * np.log10(expected / ARRAY.n_elements)
    above = expected_level > -30
    assert above.sum() > 20
    assert np.max(np.abs(level - expected_level)[above]) < 0.1


def test_linear_interpolation_is_not_enough():
    """The docs/model.md warning, checked: 2-tap interpolation misses eq. 3 by dB near the nulls."""
    phi = math.radians(20.0)
    signals = plane_wave(phi, np.arange(3000) / FS)
    angles = np.radians(np.linspace(-90, 90, 361))
    beams = delay_and_sum(
        signals,
        sample_rate=FS,
        array=ARRAY,
        angles=angles,
        n_taps=2,
        interpolation="lagrange",
    )
    amplitude = np.sqrt(2 * np.mean(beams[:, 400:2600] ** 2, axis=1))
    expected = np.abs(sonarsim.acoustics.beam_pattern(angles, phi))
    error = np.abs(20 * np.log10(amplitude / expected))
    assert np.max(error[expected > ARRAY.n_elements * 10 ** (-30 / 20)]) > 1.0


def test_broadband_pulse_peaks_at_the_nearest_steering_angle(rng):
    pulse = ToneBurst()
    angles = np.radians(np.arange(-45, 46, 1.0))
    for _ in range(4):
        phi_deg = off_grid_angle_deg(rng, -44, 44)
        times = (np.arange(600) - 300) / FS
        signals = plane_wave(math.radians(phi_deg), times, pulse)
        beams = delay_and_sum(
            signals,
            sample_rate=FS,
            array=ARRAY,
            angles=angles,
        )
        best = np.degrees(angles[np.argmax(envelope(beams).max(axis=1))])
        assert best == pytest.approx(round(phi_deg), abs=1e-9)


def single_scatterer(range_m, angle, *, tvg, absorption=None, vehicle=(2.0, 30.0)):
    qx, qz = vehicle
    sx, sz = qx + range_m * math.sin(angle), qz - range_m * math.cos(angle)
    start = 2 * (range_m - 1.0) / C
    n = int(4.0 / C * FS)
    signals = synthesize_echoes(
        np.array([sx]),
        np.array([sz]),
        np.array([1.0 + 0j]),
        vehicle_x=qx,
        vehicle_z=qz,
        sample_rate=FS,
        start_time=start,
        n_samples=n,
        tvg=tvg,
        noise_level=0.0,
        absorption_db_per_m=absorption,
    )
    return signals, start


def off_grid_angle_deg(rng, low, high):
    """A random angle at least 0.1 deg from a midpoint between 1-deg beams, so that the nearest
    beam is never decided by luck."""
    return rng.integers(low, high + 1) + rng.uniform(-0.4, 0.4)


def test_point_scatterer_range_and_angle(rng):
    angles = np.radians(np.arange(-45, 46, 1.0))
    for _ in range(3):
        r = rng.uniform(5, 30)
        angle_deg = off_grid_angle_deg(rng, -40, 40)
        signals, start = single_scatterer(r, math.radians(angle_deg), tvg=True)
        beams = delay_and_sum(
            signals,
            sample_rate=FS,
            array=ARRAY,
            angles=angles,
        )
        for detector in ("peak", "centroid"):
            triplets = detect(
                beams,
                angles=angles,
                sample_rate=FS,
                sound_speed=C,
                start_time=start,
                detector=detector,
            )
            best = np.argmax(triplets.strength)
            assert np.degrees(triplets.angle[best]) == pytest.approx(round(angle_deg), abs=1e-9)
            # noise-free, R* is the scatterer's range from the array centre, where the
            # transmitter is (the elements' extra path x_l^2 / 2r < 0.1 mm is symmetric about
            # the centre and cancels in the sum); one sample is c / 2 fs = 0.15 mm of range
            assert abs(triplets.range[best] - r) < 0.5e-3, (detector, r, angle_deg)


def test_echo_amplitude_follows_spreading_and_absorption(rng):
    alpha = float(francois_garrison(500e3))
    for _ in range(3):
        r = rng.uniform(3, 30)
        signals, _ = single_scatterer(r, 0.0, tvg=False)
        centre = ARRAY.n_elements // 2
        r_rx = math.hypot(r, ARRAY.element_x[centre])
        expected = 10 ** (-alpha * (r + r_rx) / 20) / (r * r_rx)
        # the sampled envelope peak is within exp(-dt^2 / 8 sigma^2) of the true peak
        assert envelope(signals[centre]).max() == pytest.approx(expected, rel=2e-3)
    near, _ = single_scatterer(5.0, 0.0, tvg=False, absorption=0.0)
    far, _ = single_scatterer(10.0, 0.0, tvg=False, absorption=0.0)
    ratio = envelope(near[20]).max() / envelope(far[20]).max()
    assert ratio == pytest.approx(4.0, rel=2e-3)  # 1/r^2 two-way spreading


def test_time_varying_gain_equalises_ranges():
    levels = []
    for r in (6.0, 12.0, 24.0):
        signals, _ = single_scatterer(r, 0.0, tvg=True)
        levels.append(envelope(signals[20]).max())
    np.testing.assert_allclose(levels, levels[0], rtol=5e-3)
    medium = Acquisition(array=sonarsim.acoustics.LineArray(sound_speed=C), absorption_db_per_m=0.0)
    assert medium.time_varying_gain(np.array([2 * 10.0 / C]))[0] == pytest.approx(100.0)


def test_noise_is_half_the_echo_rms(rng):
    x, z, c_m = seabed_scatterers((-1.0, 1.0), lambda x: 2.5 * np.abs(x), spacing=1.5e-3, rng=rng)
    kwargs = dict(vehicle_x=0.0, vehicle_z=12.0, start_time=2 * 9.0 / C, n_samples=20000)
    clean = synthesize_echoes(x, z, c_m, noise_level=0.0, **kwargs)
    noisy = synthesize_echoes(x, z, c_m, noise_level=0.5, rng=np.random.default_rng(1), **kwargs)
    assert np.std(noisy - clean) == pytest.approx(0.5 * echo_rms(clean), rel=0.01)


def test_echo_rms_is_the_mean_power_over_each_echo_span(rng):
    """Rows whose echoes occupy different spans (zeros before and after, and inside), a row
    with no echo (left out of the mean), real and complex: against the spans written here."""
    signals = np.zeros((4, 500))
    spans = [(10, 200), (0, 500), (480, 481)]  # [first, last + 1): the row's non-zero extent
    for row, (first, end) in zip(signals[:3], spans, strict=True):  # row 3 stays silent
        row[first:end] = rng.normal(size=end - first)
        row[first] = row[end - 1] = 1.0 + rng.uniform()  # the extent's ends are non-zero
    signals[0, 50:60] = 0.0  # zeros inside an echo stay in its span
    powers = [np.mean(r[a:b] ** 2) for r, (a, b) in zip(signals[:3], spans, strict=True)]
    assert echo_rms(signals) == pytest.approx(np.sqrt(np.mean(powers)), rel=1e-14)
    phase = np.exp(1j * rng.uniform(0, 2 * np.pi, signals.shape))
    assert echo_rms(signals * phase) == pytest.approx(np.sqrt(np.mean(powers)), rel=1e-14)
    assert echo_rms(np.zeros((3, 10))) == 0.0


def test_francois_garrison_values():
    # hand-computed from Francois & Garrison (1982) at 500 kHz, 10 degC, 35 ppt, pH 8, surface:
    # c = 1412 + 3.21 T + 1.19 S = 1485.75 m/s; boric acid f1 = 1.117 kHz, 0.116 dB/km;
    # MgSO4 f2 = 75.93 kHz, A2 = 21.44 S / c (1 + 0.025 T) = 0.6313, 46.857 dB/km;
    # pure water A3 = 3.108e-4 dB/(km kHz^2) x 500^2 = 77.700 dB/km; total 124.673 dB/km
    assert francois_garrison(500e3) == pytest.approx(0.124673, abs=1e-6)
    # about 1 dB/km at 10 kHz (the same water)
    assert 0.7e-3 < francois_garrison(10e3) < 1.3e-3
    f = np.logspace(3, 6, 50)
    assert np.all(np.diff(francois_garrison(f)) > 0)
    # above both relaxations, alpha tends to the f^2 law of pure water plus a constant
    ratio = francois_garrison(1e6) / francois_garrison(500e3)
    assert 2.0 < ratio < 4.0


def test_scatterers_are_evenly_spaced_with_unit_density_power(rng):
    x, z, c_m = seabed_scatterers((-10, 10), lambda x: 2.5 * np.abs(x), spacing=2e-3, rng=rng)
    steps = np.hypot(np.diff(x), np.diff(z))
    kink = np.argmin(np.abs(x[:-1]))  # the V's apex cuts one step short
    steps = np.delete(steps, kink)
    np.testing.assert_allclose(steps, 2e-3, rtol=1e-3)
    length = 2 * math.hypot(10, 25)
    assert x.shape[0] == pytest.approx(length / 2e-3, abs=1)
    assert np.mean(np.abs(c_m) ** 2) == pytest.approx(2e-3, rel=0.03)  # E|C|^2 = spacing
    again = seabed_scatterers(
        (-10, 10), lambda x: 2.5 * np.abs(x), spacing=2e-3, rng=np.random.default_rng(5)
    )[2]
    np.testing.assert_array_equal(
        again,
        seabed_scatterers(
            (-10, 10), lambda x: 2.5 * np.abs(x), spacing=2e-3, rng=np.random.default_rng(5)
        )[2],
    )


def test_pulse_properties():
    pulse = ToneBurst()
    assert pulse.range_resolution(1500.0) == pytest.approx(7.5e-3)
    f = np.fft.rfftfreq(1 << 16, 1 / 50e6)
    t = (np.arange(1 << 16) - (1 << 15)) / 50e6
    spectrum = np.abs(np.fft.rfft(pulse(t)))
    spectrum /= spectrum.max()
    band = f[spectrum >= 0.5]
    assert band.max() - band.min() == pytest.approx(100e3, rel=0.01)  # -6 dB width
    with pytest.raises(sonarsim.SonarsimInputError, match="bandwidth"):
        ToneBurst(bandwidth=2e6)


def test_synthesis_rejects_bad_input():
    with pytest.raises(sonarsim.SonarsimInputError, match="sample_rate"):
        synthesize_echoes(
            np.zeros(1),
            -np.ones(1),
            np.ones(1),
            vehicle_x=0.0,
            vehicle_z=0.0,
            sample_rate=1e6,
            n_samples=10,
            noise_level=0.0,
        )
    with pytest.raises(sonarsim.SonarsimInputError, match="rng"):
        synthesize_echoes(
            np.zeros(1), -np.ones(1), np.ones(1), vehicle_x=0.0, vehicle_z=0.0, n_samples=10
        )
    with pytest.raises(sonarsim.SonarsimInputError, match="below the array"):
        synthesize_echoes(
            np.zeros(1),
            np.ones(1),
            np.ones(1),
            vehicle_x=0.0,
            vehicle_z=0.0,
            n_samples=10,
            noise_level=0.0,
        )
    with pytest.raises(sonarsim.SonarsimInputError, match="NaN"):
        synthesize_echoes(
            np.array([np.nan]),
            -np.ones(1),
            np.ones(1),
            vehicle_x=0.0,
            vehicle_z=0.0,
            n_samples=10,
            noise_level=0.0,
        )
