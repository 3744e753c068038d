"""Every kernel against its naive NumPy twin (sonarsim.testing, dyncov.testing), on fresh
random inputs.

Marked ``kernel``: CI runs these once more with NUMBA_DISABLE_JIT=1 (kernel bodies covered as
Python) and with NUMBA_BOUNDSCHECK=1 (an out-of-bounds access fails loudly).
"""

import math

import numpy as np
import pytest

from dyncov import CoverageAccumulator, DyncovInputError
from dyncov import testing as coverage_reference
from dyncov.coverage import BLOCK_SIZE
from sonarsim import SonarsimInputError
from sonarsim import testing as reference
from sonarsim.acoustics import LineArray
from sonarsim.coverage import BeamPatternSensor

pytestmark = pytest.mark.kernel


def random_geometry(rng, n_vehicles, n_points, line_height=30.0):
    vehicle_x = rng.uniform(-10, 10, n_vehicles)
    point_x = np.sort(rng.uniform(-10, 10, n_points))
    point_z = rng.uniform(0, line_height - 1.0, n_points)
    return vehicle_x, point_x, point_z


@pytest.mark.parametrize("steering_deg", [0.0, 17.0])
def test_beam_coverage_rate_matches_reference(rng, steering_deg):
    array = LineArray(n_elements=int(rng.integers(8, 64)))
    sensor = BeamPatternSensor(array, line_height=30.0, steering_angle=math.radians(steering_deg))
    vehicle_x, point_x, point_z = random_geometry(rng, 3, 257)
    rate = np.empty((3, 257))
    gradient = np.empty_like(rate)
    sensor.evaluate(vehicle_x, point_x, point_z, out_rate=rate, out_rate_gradient=gradient)
    ref_rate, ref_gradient = reference.beam_coverage_rate(
        vehicle_x,
        np.full(3, 30.0),
        point_x,
        point_z,
        math.sin(math.radians(steering_deg)),
        array.half_phase,
        array.n_elements,
    )
    np.testing.assert_allclose(rate, ref_rate, rtol=1e-9, atol=1e-9 * array.n_elements**2)
    scale = np.abs(ref_gradient).max()
    np.testing.assert_allclose(gradient, ref_gradient, rtol=1e-7, atol=1e-10 * scale)


def test_rate_gradient_is_the_derivative_in_vehicle_position(rng):
    sensor = BeamPatternSensor(LineArray(), line_height=30.0)
    vehicle_x, point_x, point_z = random_geometry(rng, 4, 300)
    step = 1e-6

    def rates(x):
        rate = np.empty((4, 300))
        gradient = np.empty_like(rate)
        sensor.evaluate(x, point_x, point_z, out_rate=rate, out_rate_gradient=gradient)
        return rate, gradient

    _, gradient = rates(vehicle_x)
    numeric = (rates(vehicle_x + step)[0] - rates(vehicle_x - step)[0]) / (2 * step)
    np.testing.assert_allclose(gradient, numeric, rtol=1e-4, atol=1e-4 * np.abs(numeric).max())


def test_sensor_rejects_points_above_the_line(rng):
    sensor = BeamPatternSensor(LineArray(), line_height=10.0)
    out = np.empty((1, 2))
    with pytest.raises(SonarsimInputError, match="below the vehicles' line"):
        sensor.evaluate(
            np.zeros(1),
            np.zeros(2),
            np.array([0.0, 12.0]),
            out_rate=out,
            out_rate_gradient=out.copy(),
        )
    with pytest.raises(SonarsimInputError, match="out_rate"):
        sensor.evaluate(
            np.zeros(1), np.zeros(3), np.zeros(3), out_rate=out, out_rate_gradient=out.copy()
        )


@pytest.mark.parametrize("n_points", [37, BLOCK_SIZE, 2 * BLOCK_SIZE + 11])
@pytest.mark.parametrize("exponent", [2.0, 2.7])
def test_coverage_step_matches_reference(rng, n_points, exponent):
    n_vehicles = 3
    c_star = 6000.0
    weights = rng.uniform(0.001, 0.02, n_points)
    # a mix of covered and uncovered points, and rates on both sides of the footprint threshold
    coverage = rng.uniform(0, 2 * c_star, n_points)
    rate = rng.uniform(0, 1600, (n_vehicles, n_points))
    rate_gradient = rng.normal(0, 500, (n_vehicles, n_points))
    accumulator = CoverageAccumulator(
        weights, n_vehicles, c_star=c_star, exponent=exponent, footprint_rate=800.0
    )
    accumulator.coverage[:] = coverage
    integrals = accumulator.step(rate, rate_gradient, 0.01)
    accumulator.commit()
    ref_next, ref_error, ref_gradient, ref_open = coverage_reference.coverage_step(
        rate, rate_gradient, weights, coverage, c_star, exponent, 800.0, 0.01
    )
    np.testing.assert_allclose(accumulator.coverage, ref_next, rtol=1e-14)
    assert integrals.error == pytest.approx(ref_error, rel=1e-11)
    np.testing.assert_allclose(integrals.gradient, ref_gradient, rtol=1e-10)
    np.testing.assert_array_equal(integrals.open_in_footprint, ref_open)
    assert ref_open.min() > 0  # the random draw exercised the footprint test


def test_coverage_step_without_commit_keeps_coverage(rng):
    accumulator = CoverageAccumulator(
        np.full(50, 0.1), 2, c_star=10.0, exponent=2.0, footprint_rate=1.0
    )
    accumulator.coverage[:] = rng.uniform(0, 20, 50)
    before = accumulator.coverage.copy()
    accumulator.step(rng.uniform(0, 5, (2, 50)), rng.normal(size=(2, 50)), 0.1)
    np.testing.assert_array_equal(accumulator.coverage, before)


def test_coverage_step_rejects_wrong_shapes():
    accumulator = CoverageAccumulator(
        np.full(10, 0.1), 2, c_star=1.0, exponent=2.0, footprint_rate=1.0
    )
    with pytest.raises(DyncovInputError, match="rate must be float64 of shape"):
        accumulator.step(np.ones((3, 10)), np.ones((3, 10)), 0.1)
    with pytest.raises(DyncovInputError, match="rate_gradient"):
        accumulator.step(np.ones((2, 10)), np.ones((2, 10), dtype=np.float32), 0.1)
