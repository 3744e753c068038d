"""The beam pattern against eq. 3's closed-form properties (paper Fig. 3, docs/model.md §2)."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq, minimize_scalar

import sonarsim
from sonarsim import SonarsimInputError
from sonarsim import testing as reference
from sonarsim.acoustics import LineArray, beam_pattern, beam_pattern_derivative

NS = 40


def level_db(beta_deg):
    return 20 * np.log10(np.abs(beam_pattern(np.radians(beta_deg))) / NS)


def test_main_lobe_axis_is_ns_exactly():
    assert beam_pattern(0.0) == pytest.approx(NS, rel=1e-15)
    for theta in np.radians([-40.0, -7.3, 0.0, 12.0, 60.0]):
        assert beam_pattern(theta, theta) == pytest.approx(NS, rel=1e-14)


def test_half_wavelength_spacing():
    array = LineArray()
    assert array.spacing == pytest.approx(array.wavelength / 2)


def test_first_null_at_2_866_degrees():
    # closed form: sin(beta_null) = lambda / (Ns d) = 0.05
    null = brentq(lambda b: beam_pattern(math.radians(b)), 1.0, 4.0, xtol=1e-12)
    assert null == pytest.approx(math.degrees(math.asin(0.05)), abs=1e-9)
    assert null == pytest.approx(2.866, abs=5e-4)
    assert beam_pattern(-math.radians(null)) == pytest.approx(0.0, abs=1e-9)


def test_minus_3db_full_width_is_the_closed_form_2_5388_degrees():
    # closed form, written here: d = lambda / 2, so psi = (pi / 2) sin(beta) and
    # |BP| / Ns = |sin(Ns psi) / (Ns sin psi)| = 1 / sqrt(2) at the -3 dB edge
    def half_power(psi):
        return math.sin(NS * psi) / (NS * math.sin(psi)) - 1 / math.sqrt(2)

    psi_edge = brentq(half_power, 1e-6, math.pi / NS, xtol=1e-15)
    width_closed_form = 2 * math.degrees(math.asin(2 * psi_edge / math.pi))
    assert width_closed_form == pytest.approx(2.5388, abs=1e-4)
    edge = brentq(lambda b: level_db(b) + 10 * math.log10(2), 0.1, 2.8, xtol=1e-13)
    assert 2 * edge == pytest.approx(width_closed_form, abs=1e-9)


def test_highest_sidelobe_minus_13_24_db():
    grid = np.linspace(3.0, 90.0, 200_001)
    peak = grid[np.argmax(level_db(grid))]
    refined = minimize_scalar(
        lambda b: -level_db(b),
        bounds=(peak - 0.01, peak + 0.01),
        method="bounded",
        options={"xatol": 1e-10},
    )
    assert -refined.fun == pytest.approx(-13.24, abs=0.01)
    assert 3.0 < refined.x < 6.0  # the first sidelobe is the highest


def test_no_grating_lobe_within_90_degrees():
    grid = np.linspace(3.0, 90.0, 100_001)
    assert level_db(grid).max() < -13.0


def test_grating_lobe_at_full_wavelength_spacing():
    # d = lambda: sin beta - sin theta = 1 gives psi = pi, a second main lobe of height Ns
    value = beam_pattern(math.pi / 2, 0.0, spacing=3e-3)
    assert abs(value) == pytest.approx(NS, rel=1e-12)


def test_matches_element_sum_on_random_angles(rng):
    for _ in range(5):
        n = int(rng.integers(2, 80))
        spacing = rng.uniform(0.5e-3, 4e-3)
        frequency = rng.uniform(100e3, 900e3)
        theta = rng.uniform(-1.0, 1.0)
        beta = rng.uniform(-np.pi / 2, np.pi / 2, 500)
        beta[:3] = theta  # the 0/0 points
        kwargs = dict(n_elements=n, spacing=spacing, frequency=frequency, sound_speed=1500.0)
        value = beam_pattern(beta, theta, **kwargs)
        derivative = beam_pattern_derivative(beta, theta, **kwargs)
        ref_value, ref_derivative = reference.beam_pattern(beta, theta, **kwargs)
        np.testing.assert_allclose(value, ref_value, rtol=1e-9, atol=1e-10 * n)
        scale = n**3 * spacing * frequency / 1500.0
        np.testing.assert_allclose(derivative, ref_derivative, rtol=1e-7, atol=1e-9 * scale)


def test_near_singular_angles_are_smooth(rng):
    # both sides of the series band around psi = 0
    offsets = np.concatenate([-np.logspace(-12, -2, 60), np.logspace(-12, -2, 60)])
    value = beam_pattern(offsets)
    ref_value, _ = reference.beam_pattern(
        offsets, 0.0, n_elements=NS, spacing=1.5e-3, frequency=500e3, sound_speed=1500.0
    )
    np.testing.assert_allclose(value, ref_value, rtol=1e-12)


def test_derivative_matches_finite_differences(rng):
    beta = rng.uniform(-1.4, 1.4, 300)
    step = 1e-6
    numeric = (beam_pattern(beta + step) - beam_pattern(beta - step)) / (2 * step)
    np.testing.assert_allclose(beam_pattern_derivative(beta), numeric, rtol=1e-5, atol=1e-3)


def test_shape_is_preserved(rng):
    beta = rng.uniform(-1, 1, (3, 4, 5))
    assert beam_pattern(beta).shape == (3, 4, 5)
    assert np.ndim(beam_pattern(0.3)) == 0


@pytest.mark.parametrize(
    "kwargs, fragment",
    [
        (dict(n_elements=1), "n_elements"),
        (dict(n_elements=40.5), "n_elements"),
        (dict(spacing=-1e-3), "spacing"),
        (dict(frequency=0.0), "frequency"),
        (dict(sound_speed=float("nan")), "sound_speed"),
    ],
)
def test_bad_parameters_name_the_parameter(kwargs, fragment):
    with pytest.raises(SonarsimInputError, match=fragment):
        beam_pattern(0.1, **kwargs)


def test_nan_angle_is_rejected():
    with pytest.raises(SonarsimInputError, match="beta"):
        beam_pattern(np.array([0.0, np.nan]))
    with pytest.raises(SonarsimInputError, match="theta"):
        beam_pattern(0.0, float("inf"))


def test_public_names():
    assert sonarsim.acoustics.beam_pattern is beam_pattern


@pytest.mark.kernel
def test_sensors_refuse_mismatched_arguments_before_the_kernel_reads_them(rng):
    """3 z values for 5 points, or an output of the wrong shape, is a clear error for every
    SensorModel (the kernel would otherwise read or write past the arrays: under
    NUMBA_BOUNDSCHECK=1 this test also proves no kernel was reached)."""
    from sonarsim.coverage.imaging import ImagingSensor

    vehicle_x = rng.uniform(-5, 5, 2)
    point_x = np.sort(rng.uniform(-10, 10, 5))
    point_z = rng.uniform(0, 2, 5)
    beam_sensor = sonarsim.coverage.BeamPatternSensor(LineArray(), line_height=30.0)
    imaging = ImagingSensor(
        (point_x, point_z, np.ones(5)),
        array=LineArray(),
        ping_config=sonarsim.ping.PingConfig(mode="baseband", detector="phase"),
        line_height=30.0,
        ping_every=1,
        cell_edges=np.linspace(-10, 10, 5),
        prior_elevation=1.0,
        rng=rng,
    )
    imaging._set_estimate(point_z.copy(), None)  # an estimate without pinging
    good = dict(out_rate=np.empty((2, 5)), out_rate_gradient=np.empty((2, 5)))
    for model in (beam_sensor, imaging.coverage_model()):
        model.evaluate(vehicle_x, point_x, point_z, **good)
        assert np.all(np.isfinite(good["out_rate"])) and np.all(good["out_rate"] >= 0)
    for model in (beam_sensor, imaging, imaging.coverage_model()):
        with pytest.raises(SonarsimInputError, match="point_z has 3 values for 5 points"):
            model.evaluate(vehicle_x, point_x, point_z[:3], **good)
        with pytest.raises(SonarsimInputError, match="out_rate_gradient"):
            bad_gradient = dict(out_rate=good["out_rate"], out_rate_gradient=np.empty(5))
            model.evaluate(vehicle_x, point_x, point_z, **bad_gradient)
        with pytest.raises(SonarsimInputError, match="point_x contains NaN"):
            model.evaluate(vehicle_x, np.full(5, np.nan), point_z, **good)
