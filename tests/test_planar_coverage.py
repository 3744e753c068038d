"""Coverage in the plane: surfaces, headings from tracks, and the Mills cross's dose over a
track, against quadratures and the 1-D mission they must reproduce on a strip."""

import dataclasses
import math

import numpy as np
import pytest

import sonarsim
from dyncov.errors import InputError
from sonarsim.coverage.mills_cross import MillsCrossSensor, headings_from_track
from sonarsim.seabed.surfaces import analytic_surface, strip

NS = 40
SPACING = 1.5e-3
WAVELENGTH = 1500.0 / 500e3


def pattern(sin_angle):
    """Eq. 3 from its own formula (0/0 limit Ns)."""
    psi = math.pi * SPACING * np.asarray(sin_angle) / WAVELENGTH
    small = np.abs(np.sin(psi)) < 1e-12
    return np.where(small, NS, np.sin(NS * psi) / np.where(small, 1.0, np.sin(psi)))


def test_a_one_dimensional_mission_replayed_on_its_strip_gives_its_coverage():
    """The paper's mission (2 vehicles, front law, 10 s) recorded by dyncov's 1-D loop: its
    positions, on y = 0 with the heading of their motion, give the Mills cross's dose on the
    1-D seabed as a strip; P and e must be the 1-D ones (the issue asks 1 %)."""
    scenario = sonarsim.load_scenario()
    scenario = scenario.replace(
        control=dataclasses.replace(scenario.control, law="front"),
        simulation=dataclasses.replace(scenario.simulation, duration=10.0),
    )
    result = sonarsim.run_mission(scenario, seed=1)
    history = result.history
    x = history.positions[:-1]  # the last row is where the vehicles are when the run ends
    track = np.stack((x, np.zeros_like(x)), axis=-1)
    heading = headings_from_track(track, np.zeros(x.shape[1]))
    assert set(np.unique(np.round(np.abs(heading), 12))) <= {0.0, round(math.pi, 12)}
    array = scenario.line_array()
    sensor = MillsCrossSensor(line_height=scenario.fleet.line_height, receive=array, transmit=array)
    surface = strip(result.domain_x, result.domain_z)
    coverage = sensor.track_coverage(
        track, heading, scenario.controller_config().time_step, surface.points
    )
    np.testing.assert_allclose(coverage, history.coverage, rtol=1e-9, atol=1e-9 * 6000.0)
    assert history.coverage.max() > 6000.0  # some points done, others not: a real test
    assert surface.error(coverage, 6000.0) == pytest.approx(history.error[-1], rel=1e-9)


def test_a_straight_pass_gives_the_closed_form_dose():
    """One vehicle at speed v along x over a flat seabed H below: a point at across-track
    offset y receives (1/v) * integral of BP_rx(beta)^2 (BP_tx(alpha)/N)^2 ds, evaluated here
    on a fine grid with sin beta = y / rho, sin alpha = s / rho, rho^2 = s^2 + y^2 + H^2."""
    height, depth, speed, dt = 30.0, 25.0, 0.5, 0.01
    steps = int(round(12.0 / speed / dt))
    along = -6.0 + speed * dt * np.arange(steps)
    track = np.stack((along, np.zeros(steps)), axis=-1)[:, None, :]
    heading = np.zeros((steps, 1))
    offsets = np.array([0.0, 0.3, 2.0, 11.0, 40.0, 50.0])  # 50 m: beyond the 60 deg swath
    points = np.column_stack((np.zeros(6), offsets, np.full(6, height - depth)))
    sensor = MillsCrossSensor(line_height=height)
    got = sensor.track_coverage(track, heading, dt, points)
    s = np.linspace(-6.0, 6.0 - speed * dt, 240001)
    for y, value in zip(offsets, got, strict=True):
        rho = np.sqrt(s**2 + y**2 + depth**2)
        inside = abs(y) / rho <= math.sin(math.radians(60.0))
        rate = pattern(y / rho) ** 2 * (pattern(s / rho) / NS) ** 2 * inside
        expected = np.trapezoid(rate, s) / speed
        assert value == pytest.approx(expected, rel=2e-3, abs=1e-6 * NS**2)
    assert got[0] > 100.0 and got[-1] == 0.0


def test_headings_follow_the_velocity_and_are_kept_at_rest():
    track = np.array([[[0.0, 0.0]], [[1.0, 0.0]], [[1.0, 0.0]], [[1.0, 2.0]], [[0.0, 2.0]]])
    heading = headings_from_track(track, [0.7])
    np.testing.assert_allclose(heading[:, 0], [0.0, 0.0, math.pi / 2, math.pi, math.pi])
    resting = headings_from_track(np.zeros((3, 1, 2)), [0.7])
    np.testing.assert_allclose(resting, 0.7)


def test_surfaces_have_their_shapes_and_areas(rng):
    x = np.linspace(-50.0, 50.0, 201)
    y = np.linspace(-20.0, 30.0, 101)
    flat = analytic_surface("flat", x, y, elevation=-3.0)
    assert flat.weights.sum() == pytest.approx(100.0 * 50.0)
    assert np.all(flat.points[:, 2] == -3.0)
    v = analytic_surface("v", x, y, slope=2.5)
    i, j = rng.integers(0, 101), rng.integers(0, 201)
    assert v.z[i, j] == pytest.approx(2.5 * abs(x[j]))
    mount = analytic_surface("seamount", x, y, height=8.0, width=5.0, origin=(10.0, 5.0))
    assert mount.z[np.argmin(abs(y - 5.0)), np.argmin(abs(x - 10.0))] == pytest.approx(8.0)
    assert mount.z[np.argmin(abs(y - 5.0)), np.argmin(abs(x - 15.0))] == pytest.approx(
        8.0 * math.exp(-0.5)
    )
    incline = analytic_surface("slope", x, y, gradient=(0.1, -0.2))
    assert incline.z[i, j] == pytest.approx(0.1 * x[j] - 0.2 * y[i])
    assert flat.error(np.zeros(flat.weights.shape), 6000.0) == pytest.approx(1.0)


@pytest.mark.parametrize(
    ("call", "fragment"),
    [
        (lambda: analytic_surface("dome", [0, 1], [0]), "must be one of"),
        (lambda: analytic_surface("v", [0, 1], [0], height=2.0), "no parameter height"),
        (lambda: analytic_surface("flat", [1, 0], [0]), "x must be strictly increasing"),
        (lambda: strip([0.0, 1.0], [0.0, np.nan]), "z contains NaN"),
        (
            lambda: MillsCrossSensor(line_height=30.0).track_coverage(
                np.zeros((3, 2, 2)), np.zeros((3, 1)), 0.01, [[0.0, 0.0, 0.0]]
            ),
            "track_heading must have shape (3, 2)",
        ),
    ],
)
def test_bad_input_is_named(call, fragment):
    # the surface's own checks are dyncov's (DyncovInputError), the rest sonarsim's: both are
    # the shared InputError the command line catches
    with pytest.raises(InputError, match=__import__("re").escape(fragment)):
        call()
