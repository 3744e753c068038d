"""The plane's efficient law (dyncov.laws.lanes), its planned baseline and its bound (the planar
LP of dyncov.dose.plane): against quadratures written here, against each other, and against
the coverage recomputed from the recorded tracks."""

import math

import numpy as np
import pytest

import dyncov
from dyncov.dose.lanes import LaneDose
from dyncov.dose.plane import planar_dwell_time_limit
from dyncov.errors import DyncovInputError
from dyncov.motion import PlaneWorkspace
from sonarsim.coverage.mills_cross import MillsCrossSensor
from sonarsim.seabed.surfaces import analytic_surface

NS = 40
SPACING = 1.5e-3
WAVELENGTH = 1500.0 / 500e3
HEIGHT = 30.0
C_STAR = 6000.0


def _pattern(sin_angle):
    psi = math.pi * SPACING * np.asarray(sin_angle) / WAVELENGTH
    small = np.abs(np.sin(psi)) < 1e-12
    return np.where(small, NS, np.sin(NS * psi) / np.where(small, 1.0, np.sin(psi)))


def test_pass_dose_matches_an_independent_quadrature(rng):
    """D(a, H): a straight pass along x at unit speed gives a point at across offset a and
    depth H the integral over s of BP(a / rho)^2 (BP(s / rho) / N)^2, rho^2 = s^2 + a^2 + H^2
    (heading +x: sin beta = a / rho across, sin alpha = s / rho along)."""
    dose = LaneDose(MillsCrossSensor(line_height=HEIGHT), 0.5)

    def quadrature(across, depth):
        s = np.linspace(-dose.reach * depth, dose.reach * depth, 400_001)
        rho = np.sqrt(s**2 + across**2 + depth**2)
        integrand = _pattern(across / rho) ** 2 * (_pattern(s / rho) / NS) ** 2
        return np.sum(0.5 * (integrand[1:] + integrand[:-1]) * np.diff(s))

    for _ in range(6):
        depth = rng.uniform(8.0, 26.0)
        across = rng.uniform(0.0, 2.0)
        expected = quadrature(across, depth)
        # the table is interpolated: 0.5 % of the value, or 0.1 % of the pass under the track
        tolerance = {"rel": 5e-3, "abs": 1e-3 * quadrature(0.0, depth)}
        assert dose.full(across, depth) == pytest.approx(expected, **tolerance)
        half = dose.cumulative(0.0, across, depth)  # the pass up to abeam: half, by symmetry
        assert half == pytest.approx(expected / 2, **tolerance)


def test_planar_limit_of_one_point_is_its_peak_dwell():
    """Four grid points 1 mm apart, 25 m below a position of the grid: the best dwell is right
    above them, at the peak rate N^2, so T_LP = C* / N^2 for one vehicle."""
    axis = np.array([0.0, 1e-3])
    surface = analytic_surface("flat", axis, axis, elevation=HEIGHT - 25.0)
    limit = planar_dwell_time_limit(
        surface,
        MillsCrossSensor(line_height=HEIGHT),
        1,
        C_STAR,
        (-1.0, 1.0, -1.0, 1.0),
        position_spacing=0.5,
        point_stride=1,
        headings=2,
    )
    assert limit.time == pytest.approx(C_STAR / NS**2, rel=1e-3)
    assert limit.time <= limit.primal_time * (1 + 1e-9)


@pytest.fixture(scope="module")
def small_survey():
    """Two vehicles over a small seamount: the lane law, the lawnmower and the LP."""
    axis = np.arange(-4.0, 4.001, 0.25)
    surface = analytic_surface("seamount", axis, axis, elevation=5.0, height=3.0, width=2.0)
    sensor = MillsCrossSensor(line_height=HEIGHT)
    config = dyncov.ControllerConfig(duration=2000.0, time_step=0.05, law="lanes")
    initial = np.array([[-3.5, -3.0], [3.0, 2.5]])
    workspace = PlaneWorkspace(margin=2.0)
    lanes = dyncov.simulate_coverage(surface, sensor, config, initial, workspace=workspace)
    mower = dyncov.simulate_lawnmower(surface, sensor, config, initial, workspace=workspace)
    limit = planar_dwell_time_limit(
        surface,
        sensor,
        2,
        C_STAR,
        (-6.0, 6.0, -6.0, 6.0),
        position_spacing=0.5,
        point_stride=2,
        headings=4,
        check_headings=8,
    )
    return surface, sensor, config, lanes, mower, limit


@pytest.mark.slow
def test_lane_law_covers_the_true_surface_and_keeps_its_distance(small_survey):
    surface, sensor, config, lanes, _, _ = small_survey
    assert lanes.time_to_cover is not None
    assert lanes.error[-1] == 0.0
    # the coverage on the surface, recomputed from the recorded positions and headings
    dose = sensor.track_coverage(
        lanes.positions[:-1], lanes.headings[:-1], config.time_step, surface.points
    )
    assert dose.min() >= C_STAR * (1 - 1e-9)
    gaps = np.linalg.norm(lanes.positions[:, 0] - lanes.positions[:, 1], axis=1)
    assert gaps.min() >= 2.0
    np.testing.assert_allclose(lanes.separation, gaps, rtol=1e-12)
    assert np.all(np.linalg.norm(lanes.controls, axis=-1) <= config.max_speed * (1 + 1e-12))


@pytest.mark.slow
def test_no_mission_beats_the_planar_limit_and_the_planned_lanes_beat_the_law(small_survey):
    """T_LP bounds every mission from below; the planned lawnmower, its lane speeds from the
    lane-speed programme (dyncov.dose.lane_programme), finishes before the feedback lane law
    (126.7 s against 139.4 s when written, T_LP 111.6 s; with its speeds estimated lane by
    lane it took 195.3 s)."""
    _, _, _, lanes, mower, limit = small_survey
    assert mower.time_to_cover is not None and mower.error[-1] == 0.0
    assert limit.time <= limit.primal_time * (1 + 1e-9)
    assert limit.dual_scale < 1.1  # the thinned programme's dual is nearly feasible as it is
    assert limit.time < mower.time_to_cover < lanes.time_to_cover
    assert np.all(lanes.modes[:-1] != dyncov.Mode.LAWNMOWER)
    assert np.any(mower.modes == dyncov.Mode.LAWNMOWER)


def test_lane_law_needs_the_plane_and_a_speed_limit(paper):
    surface = analytic_surface("flat", np.linspace(-3, 3, 13), np.linspace(-3, 3, 13))
    sensor = MillsCrossSensor(line_height=HEIGHT)
    with pytest.raises(DyncovInputError, match="max_speed"):
        dyncov.simulate_coverage(
            surface, sensor, dyncov.ControllerConfig(law="lanes", max_speed=None), [[0.0, 0.0]]
        )
    with pytest.raises(DyncovInputError, match="on the plane"):
        dyncov.simulate_coverage(
            paper.domain(),
            paper.coverage_sensor(),
            dyncov.ControllerConfig(law="lanes"),
            np.array([0.0]),
        )
    with pytest.raises(DyncovInputError, match="n_vehicles"):
        planar_dwell_time_limit(surface, sensor, 0, C_STAR, (-3, 3, -3, 3), position_spacing=0.5)


@pytest.mark.slow
def test_the_planar_figure_says_what_the_run_did(small_survey, tmp_path):
    """The figure of a planar run is drawn (a PNG of its size, not blank); a 1-D run or a
    coverage of the wrong size is refused by name."""
    from matplotlib.image import imread

    from sonarsim.errors import SonarsimInputError
    from sonarsim.plots.plane import plot_planar_mission

    surface, sensor, config, lanes, _, _ = small_survey
    dose = sensor.track_coverage(
        lanes.positions[:-1], lanes.headings[:-1], config.time_step, surface.points
    )
    path = plot_planar_mission(
        tmp_path / "planar.png", surface, lanes, dose, C_STAR, collision_distance=2.0
    )
    image = imread(path)
    assert image.shape[0] > 500 and image.shape[1] > 700
    assert image[..., :3].std() > 0.05  # drawn, not blank
    with pytest.raises(SonarsimInputError, match="points"):
        plot_planar_mission(tmp_path / "bad.png", surface, lanes, dose[:-1], C_STAR)
    line_history = dyncov.CoverageHistory(
        *[getattr(lanes, f) for f in ("time", "error")],
        lanes.positions[..., 0], lanes.controls[..., 0], lanes.modes, lanes.targets,
        lanes.coverage, lanes.snapshot_time, lanes.snapshots, lanes.time_to_cover,
    )  # fmt: skip
    with pytest.raises(SonarsimInputError, match="planar run"):
        plot_planar_mission(tmp_path / "line.png", surface, line_history, dose, C_STAR)
