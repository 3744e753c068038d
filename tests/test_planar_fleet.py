"""The fleet on the plane (dyncov.run_fleet with PlaneMotion): the 1-D mission as its special
case on a strip, law (7) in two coordinates against a quadrature, and collision avoidance that
is never violated."""

import dataclasses
import math

import numpy as np
import pytest

import dyncov
from dyncov.collision import safe_step
from dyncov.errors import DyncovInputError
from dyncov.motion import PlaneWorkspace
from sonarsim.coverage.mills_cross import MillsCrossSensor
from sonarsim.seabed.surfaces import analytic_surface, strip

NS = 40
SPACING = 1.5e-3
WAVELENGTH = 1500.0 / 500e3
HEIGHT = 30.0


def _pairwise_least(positions):
    """Least pairwise distance of every row of (T, N, 2), computed here."""
    least = np.full(positions.shape[0], np.inf)
    for i in range(positions.shape[1]):
        for j in range(i + 1, positions.shape[1]):
            gap = np.linalg.norm(positions[:, i] - positions[:, j], axis=1)
            least = np.minimum(least, gap)
    return least


@pytest.mark.parametrize(("n_vehicles", "seed", "duration"), [(1, 0, 15.0), (2, 1, 10.0)])
def test_the_paper_mission_on_its_strip_is_the_one_dimensional_mission(
    paper, n_vehicles, seed, duration
):
    """The paper's laws on the paper's seabed, run once by the 1-D loop and once by the planar
    loop on the seabed as a strip (vehicles on y = 0, heading along x, no collision distance:
    the paper's fleet collapses): equal steps, equal coverage (the issue asks 1 %).

    Why these durations: the paper's N = 2 mission is chaotic. In the 1-D loop alone, initial
    positions moved by 1e-12 m change P by 4e-7 C* at 10 s and by 0.12 C* at 15 s, so two
    correct implementations that round differently (the Mills cross computes sin alpha = r_x /
    rho, the 1-D sensor arctan) can only agree that long. N = 1 is not chaotic."""
    config = dataclasses.replace(paper.controller_config(), duration=duration)
    domain = paper.domain()
    initial = np.random.default_rng(seed).uniform(config.line_start, config.line_end, n_vehicles)
    line = dyncov.simulate_coverage(domain, paper.coverage_sensor(), config, initial)

    array = paper.line_array()
    sensor = MillsCrossSensor(line_height=paper.fleet.line_height, receive=array, transmit=array)
    workspace = PlaneWorkspace(
        bounds=(config.line_start, config.line_end, 0.0, 0.0), collision_distance=0.0
    )
    plane = dyncov.simulate_coverage(
        strip(domain.x, domain.z),
        sensor,
        config,
        np.column_stack((initial, np.zeros(n_vehicles))),
        workspace=workspace,
    )
    assert plane.positions.shape == line.positions.shape + (2,)
    assert np.all(plane.positions[..., 1] == 0.0)
    assert line.error[-1] < 0.9 and line.coverage.max() > 0.3 * config.c_star  # under way
    np.testing.assert_allclose(plane.coverage, line.coverage, rtol=0, atol=0.01 * config.c_star)
    np.testing.assert_allclose(plane.positions[..., 0], line.positions, rtol=0, atol=1e-3)
    np.testing.assert_allclose(plane.error, line.error, rtol=0.01)
    assert np.all(np.isin(np.round(np.abs(plane.headings), 12), (0.0, round(math.pi, 12))))


def test_nominal_law_in_two_coordinates_matches_an_independent_quadrature(rng):
    """Law (7) on the plane for one vehicle over a flat seabed with P = 0 (h' = 2 C*):
    u = k/2 * integral of h'(C* - P) grad_q R phi dA, with R = BP_rx(beta)^2 (BP_tx(alpha)/N)^2
    written here from eq. 3, its gradient by central differences, and a trapezoid rule over the
    grid; the vehicle sits off centre so that neither component vanishes by symmetry."""
    depth = rng.uniform(18.0, 26.0)
    q0 = np.array([rng.uniform(1.0, 1.8), rng.uniform(-1.8, -1.0)])
    heading = rng.uniform(-0.5, 0.5)
    gain = 0.05
    x = np.linspace(-3.0, 3.0, 241)
    y = np.linspace(-3.0, 3.0, 241)
    surface = analytic_surface("flat", x, y, elevation=HEIGHT - depth)
    config = dyncov.ControllerConfig(
        c_star=6000.0, nominal_gain=gain, max_speed=None, time_step=0.01, duration=0.02
    )
    history = dyncov.simulate_coverage(
        surface,
        MillsCrossSensor(line_height=HEIGHT),
        config,
        q0[None, :],
        # unsaturated, law (7) commands ~1e4 m/s: a workspace wide enough for the first step
        workspace=PlaneWorkspace(bounds=(-1e6, 1e6, -1e6, 1e6), initial_heading=heading),
    )
    assert history.modes[0, 0] == dyncov.Mode.NOMINAL

    def pattern(sin_angle):
        psi = math.pi * SPACING * sin_angle / WAVELENGTH
        return np.sin(NS * psi) / np.sin(psi)

    grid_x, grid_y = np.meshgrid(x, y)

    def rate(q):
        rx, ry = grid_x - q[0], grid_y - q[1]
        rho = np.sqrt(rx**2 + ry**2 + depth**2)
        along = (math.cos(heading) * rx + math.sin(heading) * ry) / rho
        across = (-math.sin(heading) * rx + math.cos(heading) * ry) / rho
        return pattern(across) ** 2 * (pattern(along) / NS) ** 2

    weights = np.outer(_trapezoid(y), _trapezoid(x))
    expected = np.empty(2)
    for axis in range(2):
        step = np.zeros(2)
        step[axis] = 1e-5
        derivative = (rate(q0 + step) - rate(q0 - step)) / 2e-5
        expected[axis] = gain * 0.5 * np.sum(weights * 2.0 * 6000.0 * derivative)
    assert np.all(np.abs(expected) > 1.0)  # m/s in both coordinates
    np.testing.assert_allclose(history.controls[0, 0], expected, rtol=1e-4)


def _trapezoid(axis):
    weights = np.zeros_like(axis)
    weights[:-1] += 0.5 * np.diff(axis)
    weights[1:] += 0.5 * np.diff(axis)
    return weights


def test_collision_filter_never_lets_a_pair_closer_than_d_min(rng):
    """Random fleets, every vehicle commanded at full speed towards the fleet's centre (the
    worst case for avoidance), many steps: no pair ever below d_min, and vehicles that are far
    from every other one move exactly as commanded."""
    d_min, dt, speed = 2.0, 0.05, 2.0
    bounds = (-20.0, 20.0, -20.0, 20.0)
    for _ in range(20):
        n = int(rng.integers(2, 12))
        positions = np.empty((0, 2))
        while positions.shape[0] < n:  # a feasible start: pairwise >= d_min
            candidate = rng.uniform(-15, 15, 2)
            if (
                positions.size == 0
                or np.min(np.linalg.norm(positions - candidate, axis=1)) >= d_min
            ):
                positions = np.vstack((positions, candidate))
        for _ in range(100):
            towards = positions.mean(axis=0) - positions + rng.normal(0, 0.5, positions.shape)
            norm = np.linalg.norm(towards, axis=1, keepdims=True)
            command = speed * towards / np.maximum(norm, 1e-12)
            stepped, applied = safe_step(positions, command, dt, d_min, bounds, speed)
            gaps = np.linalg.norm(stepped[:, None] - stepped[None, :], axis=-1)
            gaps[np.diag_indices(n)] = np.inf
            assert gaps.min() >= d_min
            assert np.all(np.linalg.norm(applied, axis=1) <= speed * (1 + 1e-12))
            np.testing.assert_allclose(stepped, positions + dt * applied, atol=1e-12)
            isolated = (
                np.min(
                    np.linalg.norm(positions[:, None] - positions[None, :], axis=-1)
                    + np.diag(np.full(n, np.inf)),
                    axis=1,
                )
                > d_min + 2 * dt * speed
            )
            np.testing.assert_allclose(applied[isolated], command[isolated], rtol=0, atol=1e-9)
            positions = stepped
        assert positions.shape == (n, 2)


def test_head_on_vehicles_slide_past_instead_of_stopping():
    """Two vehicles commanded straight at each other, slightly off axis: the barrier takes off
    only the closing component, so they pass each other at d_min and keep going."""
    positions = np.array([[-5.0, 0.05], [5.0, -0.05]])
    command = np.array([[1.0, 0.0], [-1.0, 0.0]])
    least = np.inf
    for _ in range(400):
        positions, _ = safe_step(positions, command, 0.05, 2.0, (-50, 50, -50, 50), 1.0)
        least = min(least, np.linalg.norm(positions[0] - positions[1]))
    assert least >= 2.0
    assert positions[0, 0] > 5.0 and positions[1, 0] < -5.0  # they got past


def test_a_planar_fleet_keeps_its_distance_and_reduces_the_error(rng):
    """Four vehicles with the paper's laws over a seamount: recorded separations are the
    positions' own (recomputed here), never below d_min; the coverage is the recorded tracks'
    (the Mills cross's dose recomputed from positions and headings); e decreases."""
    x = np.linspace(-8.0, 8.0, 49)
    y = np.linspace(-8.0, 8.0, 49)
    surface = analytic_surface("seamount", x, y, elevation=5.0, height=4.0, width=3.0)
    sensor = MillsCrossSensor(line_height=HEIGHT)
    config = dyncov.ControllerConfig(duration=8.0, time_step=0.02)
    initial = np.array([[-6.0, -6.0], [-4.5, -4.0], [6.0, 5.0], [2.0, -6.5]])
    initial += rng.uniform(-0.2, 0.2, initial.shape)
    history = dyncov.simulate_coverage(
        surface, sensor, config, initial, workspace=PlaneWorkspace(collision_distance=2.5)
    )
    least = _pairwise_least(history.positions)
    np.testing.assert_allclose(history.separation, least, rtol=1e-12)
    assert least.min() >= 2.5
    speeds = np.linalg.norm(history.controls, axis=-1)
    assert speeds.max() <= config.max_speed * (1 + 1e-12)
    track_dose = sensor.track_coverage(
        history.positions[:-1], history.headings[:-1], config.time_step, surface.points
    )
    np.testing.assert_allclose(history.coverage, track_dose, rtol=1e-9, atol=1e-6)
    assert history.error[-1] < 0.95 * history.error[0]


@pytest.mark.parametrize(
    ("initial", "workspace", "fragment"),
    [
        ([0.0, 1.0], PlaneWorkspace(), "shape (n_vehicles, 2)"),
        ([[0.0, 0.0], [1.0, 0.0]], PlaneWorkspace(), "vehicles 0 and 1 start closer"),
        ([[0.0, 40.0]], PlaneWorkspace(), "outside the workspace"),
        ([[np.nan, 0.0]], PlaneWorkspace(), "NaN"),
    ],
)
def test_bad_planar_input_is_named(initial, workspace, fragment):
    surface = analytic_surface("flat", np.linspace(-5, 5, 11), np.linspace(-5, 5, 11))
    with pytest.raises(DyncovInputError, match=__import__("re").escape(fragment)):
        dyncov.simulate_coverage(
            surface,
            MillsCrossSensor(line_height=HEIGHT),
            dyncov.ControllerConfig(duration=1.0),
            initial,
            workspace=workspace,
        )


def test_bad_workspace_is_named():
    with pytest.raises(DyncovInputError, match="collision_distance"):
        PlaneWorkspace(collision_distance=-1.0)
    with pytest.raises(DyncovInputError, match="bounds"):
        PlaneWorkspace(bounds=(1.0, 0.0, 0.0, 1.0))
    with pytest.raises(DyncovInputError, match="front"):
        dyncov.simulate_coverage(
            analytic_surface("flat", np.linspace(-5, 5, 11), np.linspace(-5, 5, 11)),
            MillsCrossSensor(line_height=HEIGHT),
            dyncov.ControllerConfig(law="front"),
            [[0.0, 0.0]],
        )
