"""The array carries its elements and its medium: beamformers and detectors take it whole, and
a sound speed passed beside it (which could disagree) is refused."""

import numpy as np
import pytest

import sonarsim
from sonarsim import SonarsimInputError
from sonarsim.acoustics import LineArray
from sonarsim.acoustics.baseband import delay_and_sum_iq, demodulate


@pytest.fixture
def signals():
    return np.random.default_rng(17).standard_normal((40, 3000))


def test_array_form_is_the_loose_form(signals):
    array = LineArray(sound_speed=1480.0)
    angles = np.radians([-20.0, 0.0, 7.5])
    whole = sonarsim.acoustics.delay_and_sum(signals, sample_rate=5e6, array=array, angles=angles)
    loose = sonarsim.acoustics.delay_and_sum(
        signals, sample_rate=5e6, element_x=array.element_x, sound_speed=1480.0, angles=angles
    )
    np.testing.assert_array_equal(whole, loose)
    half = array.subarray(slice(20, 40))
    assert half.sound_speed == 1480.0 and half.frequency == array.frequency
    np.testing.assert_array_equal(half.element_x, array.element_x[20:])
    right = sonarsim.acoustics.delay_and_sum(
        signals[20:], sample_rate=5e6, array=half, angles=angles
    )
    np.testing.assert_array_equal(
        right,
        sonarsim.acoustics.delay_and_sum(
            signals[20:], sample_rate=5e6, element_x=array.element_x[20:], sound_speed=1480.0,
            angles=angles,
        ),
    )  # fmt: skip


def test_a_sound_speed_beside_the_array_is_refused(signals):
    array = LineArray()
    with pytest.raises(SonarsimInputError, match="not both"):
        sonarsim.acoustics.delay_and_sum(
            signals, sample_rate=5e6, array=array, sound_speed=1500.0, angles=[0.0]
        )
    with pytest.raises(SonarsimInputError, match="elements are missing"):
        sonarsim.acoustics.delay_and_sum(signals, sample_rate=5e6, angles=[0.0])
    iq = demodulate(signals, sample_rate=5e6, carrier=5e5)
    with pytest.raises(SonarsimInputError, match="differs from the array's frequency"):
        delay_and_sum_iq(iq, sample_rate=5e5, array=array, angles=[0.0], carrier=4e5)
    np.testing.assert_array_equal(
        delay_and_sum_iq(iq, sample_rate=5e5, array=array, angles=[0.0]),
        delay_and_sum_iq(
            iq, sample_rate=5e5, element_x=array.element_x, sound_speed=1500.0, carrier=5e5,
            angles=[0.0],
        ),
    )  # fmt: skip
    beams = np.abs(
        sonarsim.acoustics.delay_and_sum(signals, sample_rate=5e6, array=array, angles=[0.0])
    )
    with pytest.raises(SonarsimInputError, match="one of the two"):
        sonarsim.acoustics.detect(
            beams, angles=[0.0], sample_rate=5e6, sound_speed=1500.0, medium=array
        )
    by_medium = sonarsim.acoustics.detect(beams, angles=[0.0], sample_rate=5e6, medium=array)
    by_speed = sonarsim.acoustics.detect(beams, angles=[0.0], sample_rate=5e6, sound_speed=1500.0)
    np.testing.assert_array_equal(by_medium.range, by_speed.range)


def test_a_ping_knows_its_medium():
    rng = np.random.default_rng(3)
    array = LineArray(sound_speed=1520.0)
    scatterers = sonarsim.seabed.seabed_scatterers((-2, 2), lambda x: 0 * x, spacing=0.005, rng=rng)
    config = sonarsim.ping.PingConfig(mode="baseband", detector="phase", angles_deg=(-10, 10, 5))
    result = sonarsim.ping.ping(scatterers, 0.0, 20.0, config=config, array=array, rng=rng)
    ranges = result.ranges()
    assert result.sound_speed == 1520.0
    # sample k of the window lies at c (t0 + k / fs) / 2, with t0 = 2 min_range / c
    k = np.array([0, 1, ranges.size - 1])
    expected = 0.5 * 1520.0 * (2 * config.min_range / 1520.0 + k / result.sample_rate)
    np.testing.assert_allclose(ranges[k], expected, rtol=1e-12)


def test_an_acquisition_carries_the_medium_and_the_pulse(signals):
    from sonarsim.acoustics.acquisition import Acquisition

    c, r = 1480.0, 9.0
    acquisition = Acquisition(
        array=LineArray(sound_speed=c),
        pulse=sonarsim.acoustics.ToneBurst(bandwidth=80e3),
        absorption_db_per_m=0.0,
    )
    assert acquisition.sound_speed == c and acquisition.pulse.bandwidth == 80e3
    angles = np.radians([-12.0, 0.0, 30.0])
    np.testing.assert_array_equal(
        sonarsim.acoustics.delay_and_sum(
            signals, sample_rate=5e6, array=acquisition, angles=angles
        ),
        sonarsim.acoustics.delay_and_sum(
            signals, sample_rate=5e6, array=acquisition.array, angles=angles
        ),
    )
    # one unit scatterer r below the array centre: its echo on the centre element peaks at
    # the two-way time 2 r / c with amplitude 1 / r^2 (no absorption, no TVG)
    start = 0.0118  # s, the record starts shortly before the echo (2 r / c = 12.16 ms)
    kwargs = dict(vehicle_x=0.0, vehicle_z=r, sample_rate=5e6, start_time=start, n_samples=4000,
                  tvg=False, noise_level=0.0)  # fmt: skip
    echo = sonarsim.acoustics.synthesize_echoes(
        [0.0], [0.0], [1.0], acquisition=acquisition, **kwargs
    )
    centre = np.abs(sonarsim.acoustics.envelope(echo[19:21].mean(axis=0, keepdims=True)))[0]
    t_peak = start + np.argmax(centre) / 5e6
    assert t_peak == pytest.approx(2 * r / c, abs=2 / 5e6)
    assert centre.max() == pytest.approx(1 / r**2, rel=1e-3)
    loose = sonarsim.acoustics.synthesize_echoes(
        [0.0], [0.0], [1.0], array=acquisition.array, pulse=acquisition.pulse,
        absorption_db_per_m=0.0, **kwargs,
    )  # fmt: skip
    np.testing.assert_array_equal(echo, loose)
    with pytest.raises(SonarsimInputError, match="not both"):
        sonarsim.acoustics.synthesize_echoes(
            [0.0], [0.0], [1.0], acquisition=acquisition, array=acquisition.array, **kwargs
        )
    with pytest.raises(SonarsimInputError, match="absorption_db_per_m"):
        Acquisition(absorption_db_per_m=-1.0)
    with pytest.raises(SonarsimInputError, match="LineArray"):
        Acquisition(array="paper")


def test_a_ping_takes_an_acquisition_that_agrees_with_its_config():
    from sonarsim.acoustics.acquisition import Acquisition

    c = 1530.0
    config = sonarsim.ping.PingConfig(mode="signal", noise_level=0.0, angles_deg=(-5, 5, 5))
    acquisition = Acquisition.for_ping(config, LineArray(sound_speed=c))
    depth = 12.0  # a point 12 m straight below: found at R* = 12 m on the 0 deg beam
    result = sonarsim.ping.ping(
        ([0.0], [0.0], [1.0 + 0j]), 0.0, depth, config=config, array=acquisition
    )
    assert result.sound_speed == c
    middle = list(np.degrees(result.triplets.angle).round()).index(0.0)
    resolution = c / (2 * config.bandwidth)
    assert result.triplets.range[middle] == pytest.approx(depth, abs=resolution / 2)
    other = Acquisition(
        array=LineArray(sound_speed=c), pulse=sonarsim.acoustics.ToneBurst(bandwidth=50e3)
    )
    with pytest.raises(SonarsimInputError, match="differ from the ping config"):
        sonarsim.ping.ping(([0.0], [0.0], [1.0 + 0j]), 0.0, depth, config=config, array=other)


def test_delay_and_sum_writes_into_a_given_buffer_and_refuses_a_wrong_one(signals):
    angles = np.radians([-20.0, 0.0, 7.5])
    array = LineArray()
    expected = sonarsim.acoustics.delay_and_sum(
        signals, sample_rate=5e6, array=array, angles=angles
    )
    out = np.zeros((3, signals.shape[1]))
    beams = sonarsim.acoustics.delay_and_sum(
        signals, sample_rate=5e6, array=array, angles=angles, out=out
    )
    assert beams is out
    np.testing.assert_array_equal(out, expected)
    for bad in (np.zeros((3, 10)), np.zeros((3, signals.shape[1]), np.float32),
                np.zeros((signals.shape[1], 3)).T):  # fmt: skip
        with pytest.raises(SonarsimInputError, match="out must be"):
            sonarsim.acoustics.delay_and_sum(
                signals, sample_rate=5e6, array=array, angles=angles, out=bad
            )


def test_ping_buffers_come_zeroed_and_are_per_thread():
    import threading

    from sonarsim.ping import buffers

    first = buffers.zeroed("test buffer", (4, 50))
    first[:] = np.random.default_rng(3).normal(size=first.shape)
    again = buffers.zeroed("test buffer", (2, 30))  # smaller: the same memory, zeroed
    assert np.shares_memory(first, again) and not np.any(again) and again.shape == (2, 30)
    other = {}
    thread = threading.Thread(target=lambda: other.update(b=buffers.zeroed("test buffer", (2, 30))))
    thread.start()
    thread.join()
    assert not np.shares_memory(other["b"], again)
    bigger = buffers.zeroed("test buffer", (10, 50))
    assert bigger.shape == (10, 50) and not np.any(bigger)
