"""Large surveys: the windowed Mills cross (its window from the geometry written here), the
footprint coverage step against the dense one, and the dual dose bound against the LP and a
closed form."""

import math

import numpy as np
import pytest

import dyncov
from dyncov.coverage import CoverageAccumulator, Footprints
from dyncov.dose.plane import planar_dose_bound, planar_dwell_time_limit
from dyncov.errors import DyncovInputError
from dyncov.motion import PlaneWorkspace
from sonarsim.coverage.mills_cross import MillsCrossSensor
from sonarsim.errors import SonarsimInputError
from sonarsim.seabed.surfaces import analytic_surface

HEIGHT = 30.0
NS = 40
FIRST_NULL = 1500.0 / 500e3 / (NS * 1.5e-3)  # sin of the first null: lambda / (N d) = 0.05
SWATH = math.sin(math.radians(60.0))


def _seamount(half=10.0, cell=0.25):
    axis = np.arange(-half, half + 1e-9, cell)
    return analytic_surface("seamount", axis, axis, elevation=5.0, height=6.0, width=3.0)


def _window_mask(q, heading, points, nulls):
    """The cross of the two main lobes, from the geometry: |sin alpha| <= k sin(first null)
    (across-track band) or |sin beta| <= k sin(first null) (along-track band), with
    |sin alpha| <= sin 60 deg and the swath |sin beta| <= sin 60 deg."""
    r = points - np.array([q[0], q[1], HEIGHT])
    rho = np.linalg.norm(r, axis=1)
    along = np.array([math.cos(heading), math.sin(heading)])
    across = np.array([-math.sin(heading), math.cos(heading)])
    sin_alpha = r[:, :2] @ along / rho
    sin_beta = r[:, :2] @ across / rho
    band = (np.abs(sin_alpha) <= nulls * FIRST_NULL) | (np.abs(sin_beta) <= nulls * FIRST_NULL)
    return band & (np.abs(sin_alpha) <= SWATH) & (np.abs(sin_beta) <= SWATH)


@pytest.mark.parametrize("nulls", [1, 3])
def test_the_window_keeps_the_full_rate_in_the_cross_only(rng, nulls):
    surface = _seamount()
    full = MillsCrossSensor(line_height=HEIGHT)
    windowed = MillsCrossSensor(line_height=HEIGHT, window_nulls=nulls)
    q = rng.uniform(-10, 10, (4, 2))
    heading = rng.uniform(-math.pi, math.pi, 4)
    rate_full, gradient_full = full.rate(q, heading, surface.points)
    rate, gradient = windowed.rate(q, heading, surface.points)
    for i in range(4):
        inside = _window_mask(q[i], heading[i], surface.points, nulls)
        # away from the window's edge (rounding decides a point exactly on it)
        np.testing.assert_array_equal(rate[i][inside], rate_full[i][inside])
        np.testing.assert_array_equal(gradient[i][:, inside], gradient_full[i][:, inside])
        assert np.all(rate[i][~inside] == 0) and np.all(gradient[i][:, ~inside] == 0)
        assert inside.sum() > 100 and (~inside).sum() > 100


def test_the_window_keeps_most_of_the_dose_of_a_flat_seabed():
    """One vehicle 25 m above a flat seabed, 0.1 m cells to +-50 m: the cross of the main
    lobes holds 97.7 % of the dose (sidelobe products carry the rest), in about 9500 cells of
    0.25 m."""
    axis = np.arange(-50.0, 50.0 + 1e-9, 0.1)
    surface = analytic_surface("flat", axis, axis, elevation=HEIGHT - 25.0)
    full = MillsCrossSensor(line_height=HEIGHT).rate(np.zeros((1, 2)), [0.0], surface.points)[0]
    windowed = MillsCrossSensor(line_height=HEIGHT, window_nulls=1)
    rate = windowed.rate(np.zeros((1, 2)), [0.0], surface.points)[0]
    fraction = rate.sum() / full.sum()
    assert 0.97 < fraction < 0.985
    cells = np.count_nonzero(_window_mask((0.0, 0.0), 0.0, surface.points, 1)) * 0.1**2 / 0.25**2
    assert 8000 < cells < 11000


def test_footprints_are_the_windowed_rate_at_its_non_zero_points(rng):
    surface = _seamount()
    sensor = MillsCrossSensor(line_height=HEIGHT, window_nulls=1)
    q = rng.uniform(-12, 12, (6, 2))  # some beyond the grid's edge
    heading = rng.uniform(-math.pi, math.pi, 6)
    heading[0] = 0.0  # axis-aligned headings: bands parallel to the grid
    heading[1] = math.pi / 2
    footprints = sensor.footprints(q, heading, surface)
    rate, gradient = sensor.rate(q, heading, surface.points)
    for i in range(6):
        part = slice(footprints.offsets[i], footprints.offsets[i + 1])
        index = footprints.index[part]
        assert np.unique(index).size == index.size
        np.testing.assert_array_equal(footprints.rate[part], rate[i, index])
        np.testing.assert_array_equal(footprints.gradient[:, part], gradient[i][:, index])
        rest = np.setdiff1d(np.arange(surface.size), index)
        assert np.all(rate[i, rest] == 0)


class _Dense:
    """The windowed sensor seen as an ordinary one: the fleet loop steps every point."""

    def __init__(self, inner):
        self.inner, self.line_height, self.peak_rate = inner, inner.line_height, inner.peak_rate

    def evaluate(self, *args, **kwargs):
        self.inner.evaluate(*args, **kwargs)


@pytest.mark.slow
def test_a_mission_on_footprints_is_the_mission_on_every_point():
    """The lane law on a small seamount, once on footprints and once on every point with the
    same windowed rates: the same tracks and coverage (rounding only), and the full model's
    coverage from the tracks is at least the credited one and C* everywhere."""
    surface = _seamount(half=4.0)
    windowed = MillsCrossSensor(line_height=HEIGHT, window_nulls=1)
    config = dyncov.ControllerConfig(c_star=1500.0, time_step=0.05, duration=400, law="lanes")
    initial = np.array([[-3.0, -2.0], [2.0, 3.0]])
    workspace = PlaneWorkspace(margin=2.0)
    runs = [
        dyncov.simulate_coverage(surface, s, config, initial, workspace=workspace)
        for s in (windowed, _Dense(windowed))
    ]
    on_footprints, on_points = runs
    assert on_footprints.time_to_cover is not None
    assert on_footprints.time_to_cover == on_points.time_to_cover
    np.testing.assert_allclose(on_footprints.positions, on_points.positions, atol=1e-9)
    np.testing.assert_allclose(on_footprints.coverage, on_points.coverage, rtol=1e-12)
    true = windowed.full_model().track_coverage(
        on_footprints.positions[:-1], on_footprints.headings[:-1], 0.05, surface.points
    )
    assert np.all(true >= on_footprints.coverage * (1 - 1e-12))
    assert true.min() >= config.c_star
    assert on_footprints.separation.min() >= 2.0 - 1e-9


def test_dose_bound_of_one_point_is_its_peak_dwell():
    """Four points 1 mm apart, 25 m below a grid position: C* / N^2 for one vehicle."""
    axis = np.array([0.0, 1e-3])
    surface = analytic_surface("flat", axis, axis, elevation=HEIGHT - 25.0)
    bound = planar_dose_bound(
        surface, MillsCrossSensor(line_height=HEIGHT), 1, 6000.0, (-1.0, 1.0, -1.0, 1.0),
        position_spacing=0.5, point_stride=1,
    )  # fmt: skip
    # the three points 1 mm off the axis get 2e-6 less than the peak
    assert bound.time == pytest.approx(6000.0 / NS**2, rel=1e-5)


@pytest.mark.slow
def test_dose_bound_is_below_the_dwell_programme():
    """Weak duality: a feasible dual is below the programme's optimum on the same grid (same
    constraint points, positions and headings), and re-weighting raises it."""
    surface = _seamount(half=4.0, cell=0.5)
    sensor = MillsCrossSensor(line_height=HEIGHT)
    bounds = (-6.0, 6.0, -6.0, 6.0)
    grid = {"position_spacing": 1.0, "point_stride": 2}
    lp = planar_dwell_time_limit(surface, sensor, 2, 6000.0, bounds, headings=4, **grid)
    once = planar_dose_bound(surface, sensor, 2, 6000.0, bounds, headings=4, rounds=1, **grid)
    best = planar_dose_bound(surface, sensor, 2, 6000.0, bounds, headings=4, rounds=6, **grid)
    assert once.time <= best.time <= lp.primal_time * (1 + 1e-9)
    assert best.time > 0.8 * lp.primal_time


def test_bad_input_is_refused():
    with pytest.raises(SonarsimInputError, match="window_nulls"):
        MillsCrossSensor(line_height=HEIGHT, window_nulls=0)
    with pytest.raises(SonarsimInputError, match="window_nulls"):
        MillsCrossSensor(line_height=HEIGHT, window_nulls=True)
    surface = _seamount(half=2.0)
    with pytest.raises(SonarsimInputError, match="windowed"):
        MillsCrossSensor(line_height=HEIGHT).footprints(np.zeros((1, 2)), [0.0], surface)
    with pytest.raises(SonarsimInputError, match="below"):
        MillsCrossSensor(line_height=5.0, window_nulls=1).footprints(
            np.zeros((1, 2)), [0.0], surface
        )
    with pytest.raises(DyncovInputError, match="full sensor model"):
        planar_dose_bound(
            surface, MillsCrossSensor(line_height=HEIGHT, window_nulls=1), 1, 6000.0,
            (-1.0, 1.0, -1.0, 1.0),
        )  # fmt: skip
    accumulator = CoverageAccumulator(
        surface.weights, 1, c_star=1.0, exponent=2.0, footprint_rate=0.0, n_coordinates=2
    )
    bad = Footprints(np.array([0, 3]), np.array([0, 1]), np.ones(2), np.ones((2, 2)))
    with pytest.raises(DyncovInputError, match="offsets"):
        accumulator.step_footprints(bad, 0.1)
    outside = Footprints(np.array([0, 1]), np.array([surface.size]), np.ones(1), np.ones((2, 1)))
    with pytest.raises(DyncovInputError, match="indices"):
        accumulator.step_footprints(outside, 0.1)
