"""The Mills-cross sensor of the plane (docs/model.md §6) against closed forms written here."""

import math
import re

import numpy as np
import pytest

from sonarsim.coverage.mills_cross import MillsCrossSensor
from sonarsim.errors import SonarsimInputError

NS = 40
SPACING = 1.5e-3
WAVELENGTH = 1500.0 / 500e3
HEIGHT = 30.0


def pattern(sin_angle):
    """Eq. 3, unnormalised, from its own formula (with the 0/0 limit Ns)."""
    psi = math.pi * SPACING * np.asarray(sin_angle) / WAVELENGTH
    small = np.abs(np.sin(psi)) < 1e-12
    safe = np.where(small, 1.0, np.sin(psi))
    return np.where(small, NS, np.sin(NS * psi) / safe)


def test_along_the_track_it_is_the_one_dimensional_rate(rng):
    """Heading along x, points on y = 0 below the track: beta = 0, so R = BP_tx(alpha)^2 with
    sin alpha = dx / r, the 1-D rate of the paper's array."""
    sensor = MillsCrossSensor(line_height=HEIGHT)
    q = np.array([[rng.uniform(-5, 5), 0.0]])
    x = rng.uniform(-8.0, 8.0, 200)
    z = rng.uniform(0.0, 20.0, 200)
    points = np.column_stack((x, np.zeros_like(x), z))
    rate, _ = sensor.rate(q, [0.0], points)
    dx, dz = x - q[0, 0], HEIGHT - z
    np.testing.assert_allclose(rate[0], pattern(dx / np.hypot(dx, dz)) ** 2, rtol=1e-9, atol=1e-9)


def test_across_the_track_it_is_the_receive_pattern(rng):
    """Points straight across track (alpha = 0): R = BP_rx(beta)^2, sin beta = dy / r."""
    sensor = MillsCrossSensor(line_height=HEIGHT)
    heading = rng.uniform(-math.pi, math.pi)
    q = rng.uniform(-5, 5, (1, 2))
    across = np.array([-math.sin(heading), math.cos(heading)])
    offset = rng.uniform(-10.0, 10.0, 300)
    z = rng.uniform(0.0, 20.0, 300)
    points = np.column_stack((q[0] + offset[:, None] * across, z))
    rate, _ = sensor.rate(q, [heading], points)
    depth = HEIGHT - z
    sin_beta = offset / np.hypot(offset, depth)
    inside = np.abs(sin_beta) <= math.sin(math.radians(60.0))
    np.testing.assert_allclose(
        rate[0], np.where(inside, pattern(sin_beta) ** 2, 0.0), rtol=1e-9, atol=1e-9
    )


def test_transmit_first_null_and_swath_edge():
    sensor = MillsCrossSensor(line_height=HEIGHT, swath_deg=60.0)
    depth = 25.0
    null = math.asin(WAVELENGTH / (NS * SPACING))  # 2.866 deg along track
    along = depth * math.tan(null)
    rate, _ = sensor.rate([[0.0, 0.0]], [0.0], [[along, 0.0, HEIGHT - depth]])
    assert math.degrees(null) == pytest.approx(2.866, abs=1e-3)
    assert rate[0, 0] < 1e-18 * NS**2
    for beta_deg, covered in ((59.5, True), (60.5, False)):
        y = depth * math.tan(math.radians(beta_deg))
        rate, _ = sensor.rate([[0.0, 0.0]], [0.0], [[0.0, y, HEIGHT - depth]])
        assert (rate[0, 0] > 0) == covered


def test_rotating_the_vehicle_with_the_seabed_changes_nothing(rng):
    sensor = MillsCrossSensor(line_height=HEIGHT)
    q = rng.uniform(-5, 5, (3, 2))
    heading = rng.uniform(-math.pi, math.pi, 3)
    points = np.column_stack((rng.uniform(-6, 6, (80, 2)), rng.uniform(0, 25, 80)))
    rate, gradient = sensor.rate(q, heading, points)
    turn = rng.uniform(-math.pi, math.pi)
    rotation = np.array([[math.cos(turn), -math.sin(turn)], [math.sin(turn), math.cos(turn)]])
    turned_points = np.column_stack((points[:, :2] @ rotation.T, points[:, 2]))
    turned_rate, turned_gradient = sensor.rate(q @ rotation.T, heading + turn, turned_points)
    np.testing.assert_allclose(turned_rate, rate, rtol=1e-9, atol=1e-12 * NS**2)
    # the gradient (N, 2, M) turns with the vehicle: components on axis 1
    expected = np.einsum("ab,nbm->nam", rotation, gradient)
    np.testing.assert_allclose(turned_gradient, expected, rtol=1e-7, atol=1e-9)


def test_gradient_matches_central_differences(rng):
    sensor = MillsCrossSensor(line_height=HEIGHT)
    q = rng.uniform(-2, 2, (4, 2))
    heading = rng.uniform(-math.pi, math.pi, 4)
    # points near the vehicles, inside the swath, where the rate is not negligible
    points = np.column_stack((rng.uniform(-1.5, 1.5, (60, 2)), rng.uniform(5, 20, 60)))
    rate, gradient = sensor.rate(q, heading, points)
    step = 1e-6
    for axis in range(2):
        shift = np.zeros(2)
        shift[axis] = step
        ahead, _ = sensor.rate(q + shift, heading, points)
        behind, _ = sensor.rate(q - shift, heading, points)
        numeric = (ahead - behind) / (2 * step)
        np.testing.assert_allclose(gradient[:, axis], numeric, rtol=1e-4, atol=1e-4 * NS**2)
    assert np.max(np.abs(gradient)) > 10.0  # not zero by construction


@pytest.mark.parametrize(
    ("kwargs", "fragment"),
    [
        ({"vehicle_xy": [[0.0, 0.0, 1.0]]}, "vehicle_xy must have shape (n, 2)"),
        ({"heading": [0.0, 1.0]}, "heading must have shape (1,)"),
        ({"point_xyz": [[0.0, 0.0, 31.0]]}, "below the vehicles' plane"),
        ({"point_xyz": [[np.nan, 0.0, 1.0]]}, "point_xyz contains NaN"),
    ],
)
def test_bad_input_is_named(kwargs, fragment):
    sensor = MillsCrossSensor(line_height=HEIGHT)
    arguments = {"vehicle_xy": [[0.0, 0.0]], "heading": [0.0], "point_xyz": [[1.0, 2.0, 3.0]]}
    arguments.update(kwargs)
    with pytest.raises(SonarsimInputError, match=re.escape(fragment)):
        sensor.rate(**arguments)


def test_bad_configuration_is_named():
    with pytest.raises(SonarsimInputError, match="swath_deg"):
        MillsCrossSensor(line_height=HEIGHT, swath_deg=120.0)
    with pytest.raises(SonarsimInputError, match="line_height"):
        MillsCrossSensor(line_height=float("nan"))
