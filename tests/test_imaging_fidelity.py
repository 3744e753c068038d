"""Imaging fidelity (issue 10): the same noise in every ping mode, one geometry check, and a
phase detector whose span is the echo. In-band beam noise = sigma_e sqrt(Ns), sigma_e = noise_level
x the element echo RMS measured on the signal-level element signals (docs/model.md section 3).

The expected level is built here from the element signals and a periodogram written in the test:
for a real RF beam of white noise with variance s^2 at f_s the one-sided density is 2 s^2 / f_s;
a complex envelope z (RF = Re z e^{i omega t}) maps to one-sided RF density S_z / 2. Either way
the equivalent RF variance is (one-sided in-band density) x f_s / 2.
"""

import math

import numpy as np
import pytest

import sonarsim
from sonarsim.ping.chain import PingConfig, half_beams
from sonarsim.seabed.scatterers import seabed_scatterers

ARRAY = sonarsim.acoustics.LineArray()
VEHICLE_Z = 10.0
BAND = 50e3  # Hz either side of the carrier: well inside the pulse's -6 dB band (100 kHz)


def _config(mode, noise_level):
    return PingConfig(
        mode=mode,
        noise_level=noise_level,
        angles_deg=(-30.0, 30.0, 3.0),
        min_range=8.0,
        max_range=13.0,
        detector="phase",
    )


def _equivalent_rf_variance(noise, rate, *, complex_envelope, sample_rate, carrier):
    """In-band noise of beams (A, n) as the variance of white RF noise at ``sample_rate``
    with the same density within +-BAND of the carrier."""
    spectrum = np.abs(np.fft.fft(noise, axis=-1)) ** 2 / (noise.shape[-1] * rate)  # two-sided
    freqs = np.fft.fftfreq(noise.shape[-1], 1.0 / rate)
    if complex_envelope:
        one_sided = 0.5 * spectrum[:, np.abs(freqs) < BAND].mean()
    else:
        one_sided = 2.0 * spectrum[:, np.abs(freqs - carrier) < BAND].mean()
    return one_sided * sample_rate / 2.0


def test_in_band_beam_noise_is_the_same_in_all_four_modes(rng):
    scatterers = seabed_scatterers(
        (-4.0, 4.0), lambda x: 0.3 * x, spacing=1.5e-3, rng=np.random.default_rng(11)
    )
    x, z, reflectivity = scatterers
    noise_level = rng.uniform(0.3, 0.8)
    # sigma_e from the signal-level element signals (noise-free, after TVG), per element over
    # its echo (first to last non-zero sample), as docs/model.md defines it
    clean_signal = _config("signal", 0.0)
    start, n = clean_signal.window(ARRAY)
    elements = sonarsim.acoustics.synthesize_echoes(
        x,
        z,
        reflectivity,
        vehicle_x=0.0,
        vehicle_z=VEHICLE_Z,
        array=ARRAY,
        sample_rate=clean_signal.sample_rate,
        start_time=start,
        n_samples=n,
        tvg=True,
        noise_level=0.0,
    )
    power = []
    for row in elements:
        present = np.flatnonzero(row)
        power.append(np.mean(row[present[0] : present[-1] + 1] ** 2))
    sigma_e = noise_level * math.sqrt(np.mean(power))
    expected = sigma_e**2 * ARRAY.n_elements
    # the span where every mode has its noise (inside the signal modes' range gate)
    r = np.hypot(x, z - VEHICLE_Z)
    t_low, t_high = 2 * r.min() / ARRAY.sound_speed, 2 * r.max() / ARRAY.sound_speed
    levels = {}
    for mode in ("signal", "iq", "beam", "baseband"):
        noisy_config, clean_config = _config(mode, noise_level), _config(mode, 0.0)
        seed = int(rng.integers(2**32))
        noisy = half_beams(
            scatterers,
            0.0,
            VEHICLE_Z,
            config=noisy_config,
            array=ARRAY,
            rng=np.random.default_rng(seed),
        )
        clean = half_beams(scatterers, 0.0, VEHICLE_Z, config=clean_config, array=ARRAY, rng=None)
        noise = (noisy[0] + noisy[1]) - (clean[0] + clean[1])
        rate = noisy_config.rate
        first = int(math.ceil((t_low - noisy[2]) * rate))
        last = int(math.floor((t_high - noisy[2]) * rate))
        levels[mode] = _equivalent_rf_variance(
            noise[:, first:last],
            rate,
            complex_envelope=mode in ("iq", "baseband"),
            sample_rate=noisy_config.sample_rate,
            carrier=ARRAY.frequency,
        )
    decibels = {mode: 10 * math.log10(level / expected) for mode, level in levels.items()}
    for mode, db in decibels.items():
        assert abs(db) < 0.5, (
            f"{mode}: in-band beam noise {db:+.2f} dB re sigma_e sqrt(Ns) {decibels}"
        )


def test_noise_scales_the_beam_noise_not_the_echo(rng):
    """Twice the noise level: twice the beam-noise amplitude (+6.02 dB) in the beam-level modes."""
    scatterers = seabed_scatterers(
        (-2.0, 2.0), lambda x: np.zeros_like(x), spacing=1.5e-3, rng=np.random.default_rng(5)
    )
    for mode in ("beam", "baseband"):
        clean = half_beams(
            scatterers, 0.0, VEHICLE_Z, config=_config(mode, 0.0), array=ARRAY, rng=None
        )
        powers = []
        for level in (0.25, 0.5):
            noisy = half_beams(
                scatterers,
                0.0,
                VEHICLE_Z,
                config=_config(mode, level),
                array=ARRAY,
                rng=np.random.default_rng(int(rng.integers(2**32))),
            )
            powers.append(np.mean(np.abs(noisy[0] - clean[0]) ** 2))
        assert 10 * math.log10(powers[1] / powers[0]) == pytest.approx(6.02, abs=0.1)


@pytest.mark.parametrize("mode", ["signal", "iq", "beam", "baseband"])
def test_every_mode_refuses_scatterers_at_or_above_the_array(mode, rng):
    x = rng.uniform(-2.0, 2.0, 50)
    z = rng.uniform(0.0, 5.0, 50)
    z[int(rng.integers(50))] = VEHICLE_Z + rng.uniform(0.0, 1.0)  # one at or above the array
    reflectivity = rng.normal(size=50) + 1j * rng.normal(size=50)
    for detector in ("peak", "phase"):
        config = PingConfig(
            mode=mode, detector=detector, noise_level=0.0, min_range=2.0, max_range=15.0
        )
        with pytest.raises(sonarsim.SonarsimInputError, match="below the array"):
            sonarsim.ping.ping((x, z, reflectivity), 0.0, VEHICLE_Z, config=config, array=ARRAY)


def test_ping_config_refuses_a_negative_or_nan_noise_level():
    for bad in (-0.1, float("nan"), float("inf")):
        with pytest.raises(sonarsim.SonarsimInputError, match="noise_level"):
            PingConfig(noise_level=bad)
    assert PingConfig(noise_level=np.float32(0.25)).noise_level == pytest.approx(0.25)


def test_config_classes_take_numpy_scalars_and_name_a_bad_value():
    array = sonarsim.acoustics.LineArray(n_elements=np.int64(40), spacing=np.float32(1.5e-3))
    assert array.n_elements == 40 and array.spacing == pytest.approx(1.5e-3)
    pulse = sonarsim.acoustics.ToneBurst(frequency=np.float64(500e3), bandwidth=np.int64(100_000))
    assert pulse.bandwidth == 100_000
    config = PingConfig(sample_rate=np.int64(4_000_000), angles_deg=(np.float32(-30), 30, 2))
    assert config.angles.shape == (31,)
    bad_values = [
        (sonarsim.acoustics.LineArray, "n_elements", True),
        (sonarsim.acoustics.LineArray, "spacing", np.float64("nan")),
        (sonarsim.acoustics.ToneBurst, "bandwidth", -1.0),
        (PingConfig, "sample_rate", 0),
        (PingConfig, "bandwidth", float("inf")),
        (PingConfig, "baseband_rate", "5e5"),
        (PingConfig, "n_taps", 1.5),
        (PingConfig, "absorption_db_per_m", -0.1),
        (PingConfig, "angles_deg", (-45, 45)),
        (PingConfig, "range_gating", "yes"),
    ]
    for config_class, key, value in bad_values:
        with pytest.raises(sonarsim.SonarsimInputError, match=key):
            config_class(**{key: value})


def test_detect_names_a_bad_sample_rate_sound_speed_or_start_time(rng):
    envelopes = rng.random((3, 200))
    good = dict(angles=np.zeros(3), sample_rate=1e6, sound_speed=1500.0, start_time=0.0)
    assert sonarsim.acoustics.detect(None, envelopes=envelopes, **good).valid.all()
    for key, value in (
        ("sample_rate", 0.0),
        ("sample_rate", float("nan")),
        ("sound_speed", -1500.0),
        ("start_time", float("inf")),
    ):
        with pytest.raises(sonarsim.SonarsimInputError, match=key):
            sonarsim.acoustics.detect(None, envelopes=envelopes, **(good | {key: value}))


def _phase_detection(envelope, phase, rate, c):
    """The phase detector on one beam whose halves have the given envelope and split-aperture
    phase difference (right x conj(left) = (envelope / 2)^2 e^{i phase})."""
    left = 0.5 * envelope * np.exp(-0.5j * phase)
    right = 0.5 * envelope * np.exp(0.5j * phase)
    return sonarsim.acoustics.detect(
        None,
        envelopes=envelope[None, :],
        angles=np.zeros(1),
        sample_rate=rate,
        sound_speed=c,
        start_time=0.0,
        detector="phase",
        halves=(left[None, :], right[None, :]),
        phase_smoothing=1,
    )


def test_phase_detector_ignores_zero_crossings_away_from_the_echo():
    """One echo at 0.30 m whose split-aperture phase never crosses zero, and two isolated
    samples at 6 % of its peak 1 and 2 m further whose phase would pull a line fit through
    zero: the beam has no valid sounding (before the fix: R* = 1.261 m, valid)."""
    rate, c = 500e3, 1500.0
    n = 4000
    samples = np.arange(n)
    echo = int(round(2 * 0.30 / c * rate))
    envelope = np.exp(-0.5 * ((samples - echo) / 3.0) ** 2)
    phase = np.full(n, 0.6)  # inside the main lobe, no zero
    for distance, value in ((1.0, -1.0), (2.0, -1.2)):
        k = echo + int(round(2 * distance / c * rate))
        envelope[k] = 0.06
        phase[k] = value
    triplets = _phase_detection(envelope, phase, rate, c)
    assert not triplets.valid[0] or abs(triplets.range[0] - 0.30) < 7.5e-3


def test_phase_detector_finds_a_crossing_inside_the_echo(rng):
    rate, c = 500e3, 1500.0
    samples = np.arange(2000)
    centre = rng.uniform(800, 1200)
    envelope = np.exp(-0.5 * ((samples - centre) / 4.0) ** 2)
    phase = 0.05 * (samples - centre)  # crosses zero at the echo's centre
    triplets = _phase_detection(envelope, phase, rate, c)
    assert triplets.valid[0]
    assert triplets.range[0] == pytest.approx(0.5 * c * centre / rate, abs=1e-6)
    assert triplets.phase_residual[0] < 1e-9  # an exact line
    # a phase bent into a parabola b u^2 + k u: still the zero at the centre (a line fitted
    # under the symmetric weights envelope^2, variance v = (s / sqrt 2)^2, would put it b v / k
    # samples early: 1.6 samples, 2.4 mm, for b = 0.01), and nothing left over
    s, bend = 4.0, rng.uniform(0.005, 0.01)
    variance = (s / math.sqrt(2)) ** 2
    bent = phase + bend * (samples - centre) ** 2
    curved = _phase_detection(envelope, bent, rate, c)
    assert curved.range[0] == pytest.approx(0.5 * c * centre / rate, abs=1e-6)
    assert curved.phase_residual[0] < 1e-9
    assert bend * variance / 0.05 > 0.5  # the bias removed is more than half a sample
    # a cubic bend b u^3 is what a parabola leaves: b (u^3 - 3 v u) under Gaussian weights
    # (weighted RMS b sqrt(6) v^(3/2)); here over the samples the fit uses (the envelope at
    # least 5 % of its peak, |u| <= 9.8), by least squares written here
    cubic = rng.uniform(2e-4, 4e-4)
    residual = _phase_detection(envelope, phase + cubic * (samples - centre) ** 3, rate, c)
    u = samples[envelope >= 0.05] - centre
    weight = np.exp(-((u / s) ** 2))
    design = np.stack([np.ones_like(u), u, u**2], axis=1) * np.sqrt(weight)[:, None]
    left_over = cubic * u**3 * np.sqrt(weight)
    left_over -= design @ np.linalg.lstsq(design, left_over, rcond=None)[0]
    expected = math.sqrt(np.sum(left_over**2) / np.sum(weight))
    assert expected == pytest.approx(cubic * math.sqrt(6) * variance**1.5, rel=0.1)
    assert residual.phase_residual[0] == pytest.approx(expected, rel=1e-6)


def test_phase_detector_smoothing_window_is_centred(rng):
    """An even moving mean (4 samples) labels sample i with the mean over [i - 2, i + 1],
    centred at i - 1/2: the zero of a phase ramp under a long echo is read at the true time,
    not half a sample (0.75 mm at 500 kHz) late."""
    rate, c = 500e3, 1500.0
    samples = np.arange(2000)
    centre = rng.uniform(800, 1200)
    envelope = np.exp(-0.5 * ((samples - centre) / 20.0) ** 2)
    phase = 0.02 * (samples - centre)
    left = 0.5 * envelope * np.exp(-0.5j * phase)
    right = 0.5 * envelope * np.exp(0.5j * phase)
    for smoothing in (3, 4):
        triplets = sonarsim.acoustics.detect(
            None, envelopes=envelope[None, :], angles=np.zeros(1), sample_rate=rate,
            sound_speed=c, start_time=0.0, detector="phase", halves=(left[None], right[None]),
            phase_smoothing=smoothing,
        )  # fmt: skip
        assert triplets.range[0] == pytest.approx(0.5 * c * centre / rate, abs=0.02 * c / rate)


def test_phase_detector_is_unbiased_on_a_flat_seabed_away_from_nadir():
    """A flat seabed 25 m below the array, beams from 5 to 44 deg either side, no noise,
    16 scatterer draws: in every 10 deg band the median sounding is within 0.5 mm of the depth
    written here (the straight line fitted over the echo read 2-7 mm deep). Below 5 deg the
    arrival angle sweeps as the square root of time after the specular echo and the soundings
    read up to about 1 mm deep (not tested here; see docs/imaging.md)."""
    depth, height = 5.0, 30.0
    angles = np.arange(-44.0, 45.0, 1.0)
    config = PingConfig(mode="iq", detector="phase", angles_deg=(-44.0, 44.0, 1.0), noise_level=0.0)
    errors = []
    for seed in range(16):
        rng = np.random.default_rng(7000 + seed)
        scatterers = seabed_scatterers(
            (-40.0, 40.0), lambda x: np.full_like(x, depth), spacing=ARRAY.wavelength / 2, rng=rng
        )
        x, z = sonarsim.ping.ping(scatterers, 0.0, height, config=config, array=ARRAY).soundings()
        # each sounding lies on its beam's axis: x = (height - z) tan(theta) (geometry here)
        hit = np.isfinite(x)
        np.testing.assert_allclose(
            x[hit], (height - z[hit]) * np.tan(np.radians(angles[hit])), atol=1e-9
        )
        errors.append(z - depth)
    errors = np.array(errors)
    for low in range(5, 45, 10):
        band = (np.abs(angles) >= low) & (np.abs(angles) < low + 10)
        found = errors[:, band][np.isfinite(errors[:, band])]
        assert found.size >= 0.9 * errors[:, band].size  # nearly every beam sounds
        assert abs(np.median(found)) <= 0.5e-3, (low, np.median(found))


def test_mosaic_of_a_constant_envelope_is_that_constant_up_to_the_fan_border(rng):
    """The border band of a fan is weighted once: a constant envelope c gives a mosaic equal to
    c wherever any ping reached, not c x weight (the border was weighted twice before)."""
    from sonarsim.products.range_image import ImageGrid, Mosaic, scan_convert

    level = rng.uniform(0.5, 2.0)
    angles = np.radians(np.arange(-30.0, 30.5, 2.0))
    ranges = np.linspace(2.0, 12.0, 2001)
    local = ImageGrid.covering((-8.0, 8.0), (-13.0, 0.0), 0.05)
    world = ImageGrid.covering((-12.0, 12.0), (5.0, 31.0), 0.05)
    mosaic = Mosaic(world)
    for q in rng.uniform(-3.0, 3.0, 3):
        image, weight = scan_convert(
            np.full((angles.size, ranges.size), level), angles=angles, ranges=ranges, grid=local
        )
        assert np.any((weight > 0.05) & (weight < 0.95))  # the border band exists
        mosaic.add(image, weight, local_grid=local, vehicle_x=float(q), vehicle_z=30.0)
    blended = mosaic.image()
    reached = mosaic.weight_sum > 1e-3
    np.testing.assert_allclose(blended[reached], level, rtol=1e-4)


@pytest.mark.slow
def test_one_pass_over_the_v_profiles_its_apex_within_5_cm(rng):
    """The paper's V (z = 2.5 |x|, scatterers below the array out to x = +-11 m), one
    vehicle at z = 30 m pinging every 0.5 m from -10 to 10 m in the closed loop's mode
    (complex-baseband eq. 2, phase detector, +-45 deg in 1 deg) at the documented noise 0.5:
    the profile line's vertical RMSE over every cell of [-10, 10] m is at most 5 cm, and its
    kink lies within 5 cm of the apex (0, 0), both from geometry written here."""
    scatterers = seabed_scatterers(
        (-11.0, 11.0), lambda x: 2.5 * np.abs(x), spacing=ARRAY.wavelength / 2, rng=rng
    )
    config = PingConfig(mode="baseband", detector="phase", noise_level=0.5)
    xs, zs = [], []
    for q in np.arange(-10.0, 10.0 + 1e-9, 0.5):
        x, z = sonarsim.ping.ping(
            scatterers, q, 30.0, config=config, array=ARRAY, rng=rng
        ).soundings()
        xs.append(x)
        zs.append(z)
    from sonarsim.products.profile import grid_profile

    profile = grid_profile(np.concatenate(xs), np.concatenate(zs), edges=np.linspace(-10, 10, 81))
    assert profile.rmse(lambda x: 2.5 * np.abs(x)) <= 0.05
    kink_x, kink_z = profile.kinks
    assert kink_x.size == 1 and abs(kink_x[0]) < 0.05 and abs(kink_z[0]) < 0.05


@pytest.mark.kernel
def test_phase_zero_crossing_kernel_matches_its_twin(rng):
    """The kernel walks out from each peak; the twin computes the phase over every sample:
    the same indices and residuals, on a real noisy ping and on random records."""
    from sonarsim import testing as reference
    from sonarsim.acoustics.detection_timing import zero_crossing_indices
    from sonarsim.ping.chain import analytic_halves

    scatterers = sonarsim.seabed.seabed_scatterers(
        (-4.0, 4.0), lambda x: 2.5 * np.abs(x), spacing=0.005, rng=rng
    )
    config = PingConfig(mode="baseband", detector="phase", angles_deg=(-40, 40, 4))
    halves, _, _ = analytic_halves(scatterers, 0.3, 15.0, config=config, array=ARRAY, rng=rng)
    envelopes = np.abs(halves[0] + halves[1])
    cases = [(halves, envelopes, config.phase_smoothing)]
    # random records: a Gaussian echo with a linear phase ramp in noise, smoothing 1..5
    for smoothing in (1, 2, 5):
        n = 600
        t = np.arange(n)
        centre = rng.uniform(100, 500, 7)
        echo = np.exp(-(((t[None, :] - centre[:, None]) / 25.0) ** 2))
        ramp = rng.uniform(0.01, 0.05, 7)[:, None] * (t[None, :] - centre[:, None])
        noise = 0.05 * (rng.standard_normal((2, 7, n)) + 1j * rng.standard_normal((2, 7, n)))
        left = echo * np.exp(-0.5j * ramp) + noise[0]
        right = echo * np.exp(0.5j * ramp) + noise[1]
        cases.append(((left, right), np.abs(left + right), smoothing))
    valid = 0
    for (left, right), env, smoothing in cases:
        peaks = np.argmax(env, axis=1)
        gap = max(2, 2 * smoothing)
        index, residual = zero_crossing_indices((left, right), env, peaks, smoothing, gap)
        expected_index, expected_residual = reference.zero_crossing_indices(
            (left, right), env, peaks, smoothing, gap
        )
        np.testing.assert_array_equal(np.isnan(index), np.isnan(expected_index))
        np.testing.assert_allclose(index, expected_index, rtol=0, atol=1e-8)
        np.testing.assert_allclose(residual, expected_residual, rtol=1e-9, atol=1e-12)
        valid += np.count_nonzero(np.isfinite(index))
    assert valid > 20  # the comparison is not only of refusals
    with pytest.raises(sonarsim.SonarsimInputError, match="halves"):
        zero_crossing_indices((left[:, :10], right), env, peaks, 1, 2)
