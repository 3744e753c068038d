"""Imaging in the loop credits coverage conservatively: the least rate over the plausible
depths of each point, with the plausible depth error taken from the soundings."""

import math

import numpy as np
import pytest

import sonarsim
from sonarsim.acoustics import LineArray
from sonarsim.coverage.imaging import ImagingSensor
from sonarsim.products.profile import depth_uncertainty, grid_profile


def test_depth_uncertainty_from_spread_gaps_and_floor():
    rng = np.random.default_rng(8)
    edges = np.linspace(0.0, 4.0, 9)  # cells of 0.5 m
    x, z = [], []
    for cell, sigma in enumerate([0.001, 0.05, 0.001, None, 0.001, 0.001, 0.001, 0.001]):
        if sigma is None:
            continue  # cell 3 (x in [1.5, 2)) has no sounding
        centre = 0.25 + 0.5 * cell
        x.append(rng.uniform(centre - 0.2, centre + 0.2, 400))
        z.append(2.0 + rng.normal(0.0, sigma, 400))
    profile = grid_profile(np.concatenate(x), np.concatenate(z), edges=edges)
    points = np.array([0.25, 0.75, 1.75, 3.25, -1.0, 9.0])
    bound = depth_uncertainty(profile, points, floor=0.02)
    spread_1 = profile.spread[1]
    assert 0.6745 * 0.05 * 0.8 < spread_1 < 0.6745 * 0.05 * 1.2  # the MAD of N(0, 0.05)
    assert bound[0] == 0.02  # a tight cell: the floor
    assert bound[1] == spread_1  # a noisy cell: its spread
    assert math.isclose(bound[2], 0.02 + 0.25)  # the empty cell: its neighbours' + half a cell
    assert bound[3] == 0.02
    assert bound[4] == bound[0] and bound[5] == 0.02  # beyond the cells: the end cells'
    empty = grid_profile(np.empty(0), np.empty(0), edges=edges)
    assert np.all(depth_uncertainty(empty, points, floor=0.03) == 0.03)


@pytest.mark.parametrize("height", [0.5, 1.0, 2.0, 3.0])
def test_an_unsounded_gap_over_a_step_bounds_either_level(height):
    """A step somewhere inside an unsounded gap (cells 3-4 of 0.5 m): wherever the step lies,
    the truth in the gap is one of the two levels; the estimate +- bound must hold both."""
    rng = np.random.default_rng(int(10 * height))
    edges = np.linspace(0.0, 4.0, 9)
    low, high = 2.0, 2.0 + height
    x, z = [], []
    for cell in (0, 1, 2, 5, 6, 7):
        centre = 0.25 + 0.5 * cell
        x.append(rng.uniform(centre - 0.2, centre + 0.2, 200))
        z.append((low if cell < 3 else high) + rng.normal(0.0, 0.003, 200))
    profile = grid_profile(np.concatenate(x), np.concatenate(z), edges=edges)
    gap = rng.uniform(1.5, 2.5, 50)
    estimate = profile.elevation_at(gap, fallback=np.nan)
    bound = depth_uncertainty(profile, gap, floor=0.02)
    for level in (low, high):
        assert np.all(np.abs(estimate - level) <= bound + 0.01)  # the medians' own noise


def _sensor_with_estimate(point_x, estimate_z, delta, array, line_height, rng):
    """An ImagingSensor given the estimate ``estimate_z`` +- ``delta`` without pinging."""
    sensor = ImagingSensor(
        (point_x, estimate_z, np.ones(point_x.size)),
        array=array,
        ping_config=sonarsim.ping.PingConfig(mode="baseband", detector="phase"),
        line_height=line_height,
        ping_every=1,
        cell_edges=np.linspace(point_x[0], point_x[-1], 41),
        prior_elevation=0.0,
        rng=rng,
    )
    sensor._set_estimate(estimate_z.copy(), delta)
    return sensor


def test_credited_rate_is_the_least_over_the_plausible_depths():
    """Against the paper's BP^2 sensor on the seabeds delta above and below the estimate
    (an independent evaluation): never above either, equal to the lesser."""
    rng = np.random.default_rng(21)
    array = LineArray()
    point_x = np.linspace(-6.0, 6.0, 241)
    estimate_z = 3.0 + 0.5 * np.sin(point_x)
    delta = rng.uniform(0.02, 0.3, point_x.size)
    sensor = _sensor_with_estimate(point_x, estimate_z, delta, array, 30.0, rng)
    vehicle_x = rng.uniform(-6.0, 6.0, 3)
    rate, gradient = np.empty((3, point_x.size)), np.empty((3, point_x.size))
    sensor.coverage_model().evaluate(
        vehicle_x, point_x, estimate_z, out_rate=rate, out_rate_gradient=gradient
    )
    beam = sonarsim.coverage.BeamPatternSensor(array, line_height=30.0)
    ends = []
    for z in (estimate_z - delta, estimate_z + delta, estimate_z):
        r, g = np.empty_like(rate), np.empty_like(rate)
        beam.evaluate(vehicle_x, point_x, z, out_rate=r, out_rate_gradient=g)
        ends.append((r, g))
    (deeper, deeper_gradient), (shallower, shallower_gradient), (at_estimate, _) = ends
    np.testing.assert_allclose(rate, np.minimum(deeper, shallower), rtol=1e-12, atol=0)
    lesser_gradient = np.where(shallower < deeper, shallower_gradient, deeper_gradient)
    np.testing.assert_allclose(gradient, lesser_gradient, rtol=1e-12, atol=0)
    main_lobe = at_estimate > 0.5 * array.n_elements**2
    assert np.all(rate[main_lobe] <= at_estimate[main_lobe] * (1 + 1e-12))
    assert np.any(rate < 0.99 * at_estimate)  # it is not the estimate's own rate
    sensor._set_estimate(estimate_z.copy(), None)  # not conservative: the estimate's rate
    sensor.coverage_model().evaluate(
        vehicle_x, point_x, estimate_z, out_rate=rate, out_rate_gradient=gradient
    )
    np.testing.assert_allclose(rate, at_estimate, rtol=1e-12)


def _bp_squared(vehicle_x, height, point_x, point_z, array):
    """Eq. 3 written here: BP = sin(Ns psi) / sin(psi), psi = (omega d / 2c) sin(beta), with
    beta the arrival angle from the downward vertical (theta = 0)."""
    dx = point_x[None, :] - vehicle_x[:, None]
    sin_beta = dx / np.hypot(dx, height - point_z[None, :])
    psi = np.pi * array.frequency * array.spacing / array.sound_speed * sin_beta
    with np.errstate(invalid="ignore", divide="ignore"):
        bp = np.sin(array.n_elements * psi) / np.sin(psi)
    return np.where(np.abs(psi) < 1e-12, float(array.n_elements), bp) ** 2


def test_rate_table_is_the_least_bp_squared_and_computed_once_per_estimate():
    """The estimate's rate table (re-crediting and the front law's pass dose both read it)
    against eq. 3 evaluated here on the two ends of the band; asked again, the same table."""
    rng = np.random.default_rng(5)
    array = LineArray()
    point_x = np.linspace(-5.0, 5.0, 201)
    estimate_z = rng.uniform(0.0, 4.0) + 2.0 * np.abs(point_x) + rng.normal(0, 0.01, 201)
    delta = rng.uniform(0.02, 0.4, point_x.size)
    sensor = _sensor_with_estimate(point_x, estimate_z, delta, array, 25.0, rng)
    model = sensor.coverage_model()
    assert sensor.coverage_model() is model  # one model per estimate
    positions = np.sort(rng.uniform(-5.0, 5.0, 37))
    table = model.rate_table(point_x, estimate_z, positions)
    expected = np.minimum(
        _bp_squared(positions, 25.0, point_x, estimate_z - delta, array),
        _bp_squared(positions, 25.0, point_x, estimate_z + delta, array),
    )
    np.testing.assert_allclose(table, expected, rtol=1e-9, atol=1e-9 * array.n_elements**2)
    assert model.rate_table(point_x, estimate_z, positions.copy()) is table
    assert not table.flags.writeable
    other = model.rate_table(point_x, estimate_z, positions[:5])  # another grid: recomputed
    np.testing.assert_array_equal(other, table[:5])
    sensor._set_estimate(estimate_z + 0.5, None)  # a new estimate: a new model and table
    assert sensor.coverage_model() is not model
    single = sensor.coverage_model().rate_table(point_x, estimate_z, positions)
    expected = _bp_squared(positions, 25.0, point_x, estimate_z + 0.5, array)
    np.testing.assert_allclose(single, expected, rtol=1e-9, atol=1e-9 * array.n_elements**2)
