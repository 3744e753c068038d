"""Echo synthesis and delay-and-sum kernels against their NumPy twins (random inputs)."""

import math

import numpy as np
import pytest

import sonarsim
from sonarsim import testing as reference
from sonarsim.acoustics.beamforming import delay_and_sum, plane_wave_delays
from sonarsim.acoustics.detection import envelope
from sonarsim.acoustics.echoes import synthesize_echoes
from sonarsim.acoustics.pulse import ToneBurst

pytestmark = pytest.mark.kernel


def test_synthesis_matches_direct_evaluation(rng):
    """At a random RF rate from just above the pulse's Nyquist rate, with echoes inside the
    record and echoes cut by its first and its last sample."""
    array = sonarsim.acoustics.LineArray(n_elements=int(rng.integers(4, 12)))
    pulse = ToneBurst(bandwidth=rng.uniform(50e3, 200e3))
    fs = rng.uniform(1.02, 5.0) * 2 * (pulse.frequency + pulse.bandwidth)
    start, n = 2 * 1.9 / 1500, int(140e-6 * fs)
    end_range = 1.9 + 0.5 * 1500.0 * n / fs  # m, one way
    edge = 0.5 * 1500.0 * pulse.half_span  # m, the pulse's half length in range
    ranges = np.concatenate(
        (
            rng.uniform(1.9 + edge, end_range - edge, 30),
            rng.uniform(1.9 - edge, 1.9 + edge, 5),
            rng.uniform(end_range - edge, end_range + edge, 5),
        )
    )
    bearing = rng.uniform(-0.05, 0.05, ranges.size)  # rad, from below the source at x = 0.3
    sx, sz = 0.3 + ranges * np.sin(bearing), -ranges * np.cos(bearing)
    n_scatterers = ranges.size
    reflectivity = rng.normal(size=n_scatterers) + 1j * rng.normal(size=n_scatterers)
    absorption = rng.uniform(0, 0.3)
    signals = synthesize_echoes(
        sx,
        sz,
        reflectivity,
        vehicle_x=0.3,
        vehicle_z=0.0,
        array=array,
        pulse=pulse,
        sample_rate=fs,
        start_time=start,
        n_samples=n,
        absorption_db_per_m=absorption,
        tvg=False,
        noise_level=0.0,
    )
    expected = reference.synthesize(
        0.3 + array.element_x,
        0.0,
        0.3,
        0.0,
        sx,
        sz,
        reflectivity,
        1500.0,
        absorption,
        pulse.frequency,
        pulse.sigma,
        pulse.half_span,
        start,
        fs,
        n,
    )
    assert np.abs(expected).max() > 0
    np.testing.assert_allclose(signals, expected, rtol=0, atol=1e-9 * np.abs(expected).max())


@pytest.mark.parametrize("dtype, rtol", [(np.float64, 1e-10), (np.float32, 1e-4)])
@pytest.mark.parametrize("n_taps", [2, 6])
def test_delay_and_sum_matches_reference(rng, dtype, rtol, n_taps):
    n_elements, n_samples = 8, 300
    signals = rng.normal(size=(n_elements, n_samples)).astype(dtype)
    element_x = (np.arange(n_elements) - 3.5) * 1.5e-3
    angles = rng.uniform(-np.pi / 2, np.pi / 2, 5)
    beams = delay_and_sum(
        signals,
        sample_rate=5e6,
        element_x=element_x,
        angles=angles,
        sound_speed=1500.0,
        n_taps=n_taps,
        interpolation="lagrange",
    )
    assert beams.dtype == dtype
    delays = plane_wave_delays(element_x, angles, 1500.0) * 5e6
    expected = reference.delay_and_sum(
        signals.astype(np.float64), delays, np.ones(n_elements), n_taps
    )
    scale = np.abs(expected).max()
    np.testing.assert_allclose(beams, expected, rtol=rtol, atol=rtol * scale)


@pytest.mark.parametrize("dtype, rtol", [(np.float64, 1e-10), (np.float32, 1e-4)])
@pytest.mark.parametrize("n_elements, n_taps, upsampling", [(13, 6, 8), (5, 4, 3), (16, 2, 8)])
def test_polyphase_delay_and_sum_matches_reference(
    rng, dtype, rtol, n_elements, n_taps, upsampling
):
    """Element counts off the kernel's groups of 8 and 4, several blocks, delays of both signs."""
    n_samples = 2500
    signals = rng.normal(size=(n_elements, n_samples)).astype(dtype)
    element_x = (np.arange(n_elements) - (n_elements - 1) / 2) * 1.5e-3
    angles = rng.uniform(-np.pi / 2, np.pi / 2, 7)
    weights = rng.uniform(0.5, 1.5, n_elements)
    beams = delay_and_sum(
        signals,
        sample_rate=5e6,
        element_x=element_x,
        angles=angles,
        sound_speed=1500.0,
        weights=weights,
        n_taps=n_taps,
        upsampling=upsampling,
    )
    assert beams.dtype == dtype
    delays = plane_wave_delays(element_x, angles, 1500.0) * 5e6
    expected = reference.delay_and_sum_polyphase(
        signals.astype(np.float64), delays, weights, n_taps, upsampling
    )
    scale = np.abs(expected).max()
    np.testing.assert_allclose(beams, expected, rtol=rtol, atol=rtol * scale)


@pytest.mark.kernel
@pytest.mark.parametrize("group", [8, 4])
def test_polyphase_kernel_matches_reference_for_each_group_size(rng, group):
    """Both element-group layouts (the host picks one: das_polyphase.GROUP), called directly,
    with 11 elements (a short last group either way) and 3 blocks of 1024."""
    from sonarsim._kernels.das_polyphase import delay_and_sum_polyphase as kernel

    signals = rng.normal(size=(11, 2300))
    element_x = np.sort(rng.uniform(-0.05, 0.05, 11))
    delays = plane_wave_delays(element_x, rng.uniform(-1.5, 1.5, 6), 1500.0) * 5e6
    weights = rng.uniform(0.5, 1.5, 11)
    out = np.zeros((6, 2300))
    kernel(signals, np.ascontiguousarray(delays), weights, 6, 8, 1024, group, out)
    expected = reference.delay_and_sum_polyphase(signals, delays, weights, 6, 8)
    np.testing.assert_allclose(out, expected, rtol=0, atol=1e-12 * np.abs(expected).max())


def test_polyphase_agrees_with_lagrange_on_a_band_limited_signal(rng):
    """At 10 samples per carrier period the linear step between phases U = 8 apart adds at
    most (2 pi / 80)^2 / 8 = 7.7e-4 of the amplitude to the Lagrange interpolant."""
    times = np.arange(4000) / 5e6
    element_x = (np.arange(40) - 19.5) * 1.5e-3
    phases = rng.uniform(0, 2 * np.pi, 40)
    signals = np.cos(2 * np.pi * 500e3 * times[None, :] + phases[:, None])
    angles = np.radians(rng.uniform(-45, 45, 9))
    common = dict(sample_rate=5e6, element_x=element_x, angles=angles, sound_speed=1500.0)
    fast = delay_and_sum(signals, interpolation="polyphase", **common)
    exact = delay_and_sum(signals, interpolation="lagrange", **common)
    inside = slice(200, 3800)  # away from the record's edges
    error = np.abs(fast[:, inside] - exact[:, inside]).max()
    assert error <= 7.7e-4 * 40
    assert error > 0  # the two are different schemes


def test_weights_scale_the_sum(rng):
    signals = rng.normal(size=(4, 100))
    element_x = np.array([-1.5, -0.5, 0.5, 1.5]) * 1e-3
    weights = rng.uniform(0.2, 2.0, 4)
    weighted = delay_and_sum(
        signals,
        sample_rate=5e6,
        element_x=element_x,
        angles=[0.0],
        sound_speed=1500.0,
        weights=weights,
    )
    np.testing.assert_allclose(weighted[0], weights @ signals, rtol=1e-12)


def test_focused_beam_of_a_near_point_peaks_at_its_range(rng):
    """Near-field focusing aligns a scatterer at 0.5 m, well inside the Fraunhofer distance."""
    array = sonarsim.acoustics.LineArray()
    fs, c = 5e6, 1500.0
    angle = math.radians(rng.uniform(-20, 20))
    r = 0.5
    sx, sz = r * math.sin(angle), -r * math.cos(angle)
    signals = synthesize_echoes(
        np.array([sx]),
        np.array([sz]),
        np.array([1.0 + 0j]),
        vehicle_x=0.0,
        vehicle_z=0.0,
        sample_rate=fs,
        start_time=0.0,
        n_samples=4000,
        tvg=False,
        noise_level=0.0,
        absorption_db_per_m=0.0,
    )
    assert array.sound_speed == c
    focused = delay_and_sum(signals, sample_rate=fs, array=array, angles=[angle], focus="near")
    plane = delay_and_sum(signals, sample_rate=fs, array=array, angles=[angle])
    focused_envelope = envelope(focused[0])
    peak = np.argmax(focused_envelope)
    assert abs(peak / fs * c / 2 - r) < 1e-3
    assert focused_envelope.max() > envelope(plane[0]).max()  # focusing restores coherent gain
    # Ns elements, each 1 / (r_tx r_rx) with r_rx within 0.2 % of r
    assert focused_envelope.max() == pytest.approx(array.n_elements / (r * r), rel=0.005)


@pytest.mark.parametrize(
    "kwargs, fragment",
    [
        (dict(signals=np.ones((3, 10), dtype=np.int64)), "float32 or float64"),
        (dict(signals=np.ones(10)), "shape"),
        (dict(element_x=np.zeros(2)), "element_x"),
        (dict(angles=[2.0]), "angles"),
        (dict(n_taps=3), "n_taps"),
        (dict(focus="far"), "focus"),
        (dict(interpolation="sinc"), "interpolation"),
        (dict(upsampling=1), "upsampling"),
        (dict(device="tpu"), "device"),
        (dict(signals=np.full((3, 10), np.nan)), "NaN"),
    ],
)
def test_delay_and_sum_rejects_bad_input(kwargs, fragment):
    args = dict(
        signals=np.ones((3, 10)),
        sample_rate=5e6,
        element_x=np.zeros(3),
        angles=[0.0],
        sound_speed=1500.0,
    )
    args.update(kwargs)
    signals = args.pop("signals")
    with pytest.raises(sonarsim.SonarsimInputError, match=fragment):
        delay_and_sum(signals, **args)


@pytest.mark.parametrize("mode", ["beam", "baseband"])
def test_eq2_beam_kernels_match_direct_evaluation(rng, mode):
    from sonarsim.ping.chain import PingConfig, half_beams

    array = sonarsim.acoustics.LineArray()
    n_scatterers = 30
    sx = rng.uniform(-0.5, 0.5, n_scatterers)
    sz = rng.uniform(-1.98, -1.92, n_scatterers)
    reflectivity = rng.normal(size=n_scatterers) + 1j * rng.normal(size=n_scatterers)
    config = PingConfig(
        mode=mode,
        noise_level=0.0,
        angles_deg=(-20, 20, 10.0),
        min_range=1.85,
        max_range=2.1,
        absorption_db_per_m=0.12,
    )
    left, right, start = half_beams(
        (sx, sz, reflectivity), 0.0, 0.0, config=config, array=array, rng=None
    )
    pulse = ToneBurst()
    times = start + np.arange(left.shape[1]) / config.rate
    gain = (0.5 * 1500.0 * times) ** 2 * 10 ** (0.12 * 1500.0 * times / 20)  # the TVG
    for part, offset in ((left, -10.0), (right, 10.0)):
        expected = (
            reference.eq2_beams(
                0.0,
                0.0,
                sx,
                sz,
                reflectivity,
                config.angles,
                n_elements=20,
                spacing=array.spacing,
                frequency=array.frequency,
                sound_speed=1500.0,
                centre_offset=offset,
                absorption_db_per_m=0.12,
                sigma=pulse.sigma,
                half_span=pulse.half_span,
                start_time=start,
                sample_rate=config.rate,
                n_samples=left.shape[1],
                baseband=mode == "baseband",
            )
            * gain[None, :]
        )
        assert np.abs(expected).max() > 0
        np.testing.assert_allclose(part, expected, rtol=0, atol=1e-9 * np.abs(expected).max())


def test_focused_kernel_matches_reference(rng):
    signals = rng.normal(size=(6, 400))
    element_x = (np.arange(6) - 2.5) * 1.5e-3
    angles = rng.uniform(-0.8, 0.8, 3)
    start = 2 * 0.3 / 1500
    beams = delay_and_sum(
        signals,
        sample_rate=5e6,
        element_x=element_x,
        angles=angles,
        sound_speed=1500.0,
        focus="near",
        start_time=start,
    )
    expected = reference.delay_and_sum_focused(
        signals, element_x, angles, np.ones(6), 6, 5e6, 1500.0, start
    )
    np.testing.assert_allclose(beams, expected, rtol=1e-10, atol=1e-10 * np.abs(expected).max())


@pytest.mark.parametrize("mode", ["signal", "iq"])
def test_a_ping_is_the_same_with_either_element_group_layout(mode, rng, monkeypatch):
    """The host picks the element groups of the polyphase kernels (8/4 RF, 4/2 baseband, by
    its vector registers); a run on another CPU uses the other layout. A noisy ping's
    envelopes and triplets must agree within 1e-12 relative either way."""
    import sonarsim.acoustics.baseband as baseband_module
    import sonarsim.acoustics.beamforming as beamforming_module
    from sonarsim.seabed.scatterers import seabed_scatterers

    scatterers = seabed_scatterers((-2.0, 2.0), lambda x: 0.4 * x + 1.0, spacing=1.5e-3, rng=rng)
    config = sonarsim.ping.PingConfig(
        mode=mode, detector="centroid", angles_deg=(-10, 10, 2), min_range=10, max_range=25
    )
    pings = []
    for rf_group, baseband_group in ((8, 4), (4, 2)):
        monkeypatch.setattr(beamforming_module, "POLYPHASE_GROUP", rf_group)
        monkeypatch.setattr(baseband_module, "BASEBAND_GROUP", baseband_group)
        pings.append(
            sonarsim.ping.ping(scatterers, 0.3, 20.0, config=config, rng=np.random.default_rng(7))
        )
    first, second = pings
    scale = np.abs(first.envelopes).max()
    assert scale > 0
    np.testing.assert_allclose(second.envelopes, first.envelopes, rtol=0, atol=1e-12 * scale)
    assert np.array_equal(first.triplets.valid, second.triplets.valid)
    np.testing.assert_allclose(second.triplets.range, first.triplets.range, rtol=1e-12)


def test_baseband_synthesis_matches_its_twin(rng):
    from sonarsim.acoustics.acquisition import Acquisition
    from sonarsim.acoustics.echoes import synthesize_echoes_baseband

    array = sonarsim.acoustics.LineArray(n_elements=int(rng.integers(4, 12)))
    acquisition = Acquisition(
        array=array,
        pulse=ToneBurst(bandwidth=rng.uniform(50e3, 200e3)),
        absorption_db_per_m=rng.uniform(0, 0.3),
    )
    n_scatterers = 40
    sx = rng.uniform(-0.2, 0.2, n_scatterers)
    sz = rng.uniform(-1.98, -1.92, n_scatterers)
    reflectivity = rng.normal(size=n_scatterers) + 1j * rng.normal(size=n_scatterers)
    start, fb, n = 2 * 1.9 / 1500, 1e6, 150
    signals = synthesize_echoes_baseband(
        sx, sz, reflectivity, vehicle_x=0.3, vehicle_z=0.0, acquisition=acquisition,
        sample_rate=fb, start_time=start, n_samples=n, tvg=False, noise_level=0.0,
    )  # fmt: skip
    pulse = acquisition.pulse
    expected = reference.synthesize_baseband(
        0.3 + array.element_x, 0.0, 0.3, 0.0, sx, sz, reflectivity, 1500.0,
        acquisition.absorption_db_per_m, pulse.frequency, pulse.sigma, pulse.half_span, start,
        fb, n,
    )  # fmt: skip
    assert np.abs(expected).max() > 0
    np.testing.assert_allclose(signals, expected, rtol=0, atol=1e-9 * np.abs(expected).max())


@pytest.mark.kernel
def test_vector_exp_and_carrier_phasor_agree_with_numpy_over_their_ranges(rng):
    """The echo kernel's multiply-add exp and (cos, sin) (sonarsim._kernels.vector_math)
    against NumPy's libm on fresh random arguments over the ranges they are used on."""
    from numba import njit

    from sonarsim._kernels.vector_math import (
        EXP_LOWEST,
        NEAR_EXP_REACH,
        bounded_exp,
        carrier_phasor,
        near_exp,
    )

    @njit
    def exps(x, out):
        for i in range(x.shape[0]):
            out[i] = bounded_exp(x[i])

    @njit
    def near_exps(x, out):
        for i in range(x.shape[0]):
            out[i] = near_exp(x[i])

    @njit
    def phasors(cycles, cos_out, sin_out):
        for i in range(cycles.shape[0]):
            cos_out[i], sin_out[i] = carrier_phasor(cycles[i])

    x = np.concatenate((rng.uniform(EXP_LOWEST, 1.0, 100_000), [EXP_LOWEST, 0.0, 1.0]))
    value = np.empty_like(x)
    exps(x, value)
    np.testing.assert_allclose(value, np.exp(x), rtol=5e-14, atol=0)
    reach = NEAR_EXP_REACH
    x = np.concatenate((rng.uniform(-reach, reach, 100_000), [-reach, 0.0, reach]))
    near_exps(x, value)
    np.testing.assert_allclose(value, np.exp(x), rtol=3e-15, atol=0)
    # two-way paths of 0.1-100 m at 500 kHz, and exact half cycles (the reduction's ends)
    cycles = np.concatenate((rng.uniform(30.0, 70_000.0, 100_000), [0.5, -0.5, 1e4 + 0.5]))
    cos_value, sin_value = np.empty_like(cycles), np.empty_like(cycles)
    phasors(cycles, cos_value, sin_value)
    reduced = 2 * np.pi * (cycles - np.round(cycles))  # exact reduction, then libm
    np.testing.assert_allclose(cos_value, np.cos(reduced), rtol=0, atol=2e-15)
    np.testing.assert_allclose(sin_value, np.sin(reduced), rtol=0, atol=2e-15)


@pytest.mark.kernel
def test_vector_array_factor_is_eq3_sin_ratio_with_its_limits(rng):
    """sin(n psi) / sin(psi) by NumPy away from the 0/0 points, and its limits there:
    (-1)^(k (n - 1)) n at psi = k pi (eq. 3's main and grating lobes)."""
    from numba import njit

    from sonarsim._kernels.vector_math import vector_array_factor

    @njit
    def factors(psi, n, out):
        for i in range(psi.shape[0]):
            out[i] = vector_array_factor(psi[i], n)

    for n in (int(rng.integers(2, 9)), 20, 40):
        psi = rng.uniform(-np.pi, np.pi, 50_000)
        psi = psi[np.abs(np.sin(psi)) > 1e-3]
        value = np.empty_like(psi)
        factors(psi, n, value)
        np.testing.assert_allclose(value, np.sin(n * psi) / np.sin(psi), rtol=1e-11, atol=1e-12 * n)
        limits = np.array([0.0, np.pi, -np.pi, 1e-7, np.pi - 1e-7])
        value = np.empty_like(limits)
        factors(limits, n, value)
        expected = n * np.array([1, (-1) ** (n - 1), (-1) ** (n - 1), 1, (-1) ** (n - 1)])
        np.testing.assert_allclose(value, expected, rtol=1e-9)


def test_echo_synthesis_refuses_absorption_outside_its_exact_range():
    """RF and baseband: both kernels take the receive leg's absorption in pulse_start."""
    from sonarsim.acoustics.acquisition import Acquisition
    from sonarsim.acoustics.echoes import synthesize_echoes_baseband

    acquisition = Acquisition(
        array=sonarsim.acoustics.LineArray(n_elements=400, spacing=0.01), absorption_db_per_m=5.0
    )  # 2 m either side of the source at 5 dB/m: 10 dB between the legs
    for synthesis in (synthesize_echoes_baseband, synthesize_echoes):
        with pytest.raises(sonarsim.SonarsimInputError, match="absorption 5 dB/m"):
            synthesis(
                np.array([0.0]), np.array([-10.0]), np.array([1.0 + 0j]), vehicle_x=0.0,
                vehicle_z=0.0, acquisition=acquisition, start_time=0.0, n_samples=100,
                noise_level=0.0,
            )  # fmt: skip
