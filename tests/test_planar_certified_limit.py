"""The plane's certified limits: the dual's load kernel against the Mills cross written out
here, weak duality checked at random positions and headings off every grid the package used,
and the column-generation limit between its certified bound and a plan that covers."""

import numpy as np
import pytest

from dyncov.dose.plane import planar_dose_bound, planar_dwell_time_limit
from dyncov.dose.plane_columns import planar_column_limit
from sonarsim.coverage.mills_cross import MillsCrossSensor
from sonarsim.seabed.surfaces import analytic_surface

HEIGHT = 30.0
ELEMENTS = 40
HALF_PHASE = np.pi * 1.5e-3 / (1500.0 / 500e3)  # pi d / lambda, d = 1.5 mm, lambda = 3 mm
C_STAR = 6000.0


def mills_cross_rate(q, heading, points):
    """R of a vehicle at q with heading psi at the points (docs/model.md §6), written out:
    BP_rx(beta)^2 (BP_tx(alpha) / N)^2, BP(s) = |sin(N phi s) / sin(phi s)|, zero beyond
    the 60 deg swath."""
    r = points - np.array([q[0], q[1], HEIGHT])
    rho = np.linalg.norm(r, axis=1)
    along = np.array([np.cos(heading), np.sin(heading), 0.0])
    across = np.array([-np.sin(heading), np.cos(heading), 0.0])
    sin_alpha, sin_beta = r @ along / rho, r @ across / rho

    def pattern(s):
        phi = HALF_PHASE * s
        small = np.abs(np.sin(phi)) < 1e-12
        return np.where(small, ELEMENTS, np.sin(ELEMENTS * phi) / np.where(small, 1, np.sin(phi)))

    rate = pattern(sin_beta) ** 2 * (pattern(sin_alpha) / ELEMENTS) ** 2
    return np.where(np.abs(sin_beta) <= np.sin(np.radians(60.0)), rate, 0.0)


def small_seamount(half=3.0, cell=0.5):
    axis = np.arange(-half, half + 1e-9, cell)
    return analytic_surface("seamount", axis, axis, elevation=5.0, height=2.0, width=1.5)


def largest_load_off_grid(points, dual, bounds, rng, samples=4000):
    """The largest sum_p y_p R over random positions in bounds and random headings (none of
    them on a grid the package checked), from the formula above."""
    x_min, x_max, y_min, y_max = bounds
    largest = 0.0
    for _ in range(samples):
        q = rng.uniform((x_min, y_min), (x_max, y_max))
        largest = max(largest, float(mills_cross_rate(q, rng.uniform(0, np.pi), points) @ dual))
    return largest


def test_the_load_kernel_is_the_weighted_sum_of_the_rates():
    rng = np.random.default_rng(11)
    points = np.column_stack((rng.uniform(-20, 20, (300, 2)), rng.uniform(-2, 8, 300)))
    weight = rng.uniform(0.0, 2.0, 300)
    weight[rng.random(300) < 0.2] = 0.0  # skipped points
    positions = rng.uniform(-20, 20, (7, 2))
    headings = rng.uniform(-np.pi, np.pi, 5)
    load = MillsCrossSensor(line_height=HEIGHT).weighted_load(positions, headings, points, weight)
    expected = np.array(
        [[mills_cross_rate(q, psi, points) @ weight for psi in headings] for q in positions]
    )
    np.testing.assert_allclose(load, expected, rtol=1e-10)


@pytest.fixture(scope="module")
def column_limit():
    surface = small_seamount()
    sensor = MillsCrossSensor(line_height=HEIGHT)
    bounds = (-5.0, 5.0, -5.0, 5.0)
    # coarser than the defaults (pricing every 0.125 m, 64 headings; a 1.2 % gap here) to
    # keep the test short: the check's last change is then added to the scale as a margin
    limit = planar_column_limit(
        surface, sensor, 2, C_STAR, bounds, point_stride=1, pricing_spacing=0.25,
        pricing_headings=32, certify_levels=1,
    )  # fmt: skip
    return surface, sensor, bounds, limit


def test_the_certified_dual_is_feasible_off_every_grid(column_limit):
    """Weak duality needs sum_p y_p R(q, psi; p) <= scale at every position and heading."""
    surface, _, bounds, limit = column_limit
    points = surface.points[limit.points]
    largest = largest_load_off_grid(points, limit.dual, bounds, np.random.default_rng(5))
    assert largest <= limit.certificate.scale * (1 + 1e-9)
    finest = limit.certificate.levels[-1]
    assert finest[:2] == (0.125, 64) and largest <= finest[2] * (1 + 1e-3)  # checked finely


def test_the_column_limit_lies_between_its_bound_and_a_plan_that_covers(column_limit):
    """The restricted optimum is a plan (dwells at positions and headings) that gives every
    constraint point C*, recomputed here; the certified bound is below it, within 5 %, and
    below the fixed-grid programme's optimum, which the columns improve on."""
    surface, sensor, bounds, limit = column_limit
    points = surface.points[limit.points]
    dose = np.zeros(points.shape[0])
    for q, psi, tau in zip(limit.columns_xy, limit.columns_heading, limit.dwell, strict=True):
        if tau > 0:
            dose += tau * mills_cross_rate(q, psi, points)
    assert dose.min() >= C_STAR * (1 - 1e-6)
    assert limit.dwell.sum() / 2 == pytest.approx(limit.primal_time, rel=1e-9)
    assert limit.time <= limit.primal_time
    assert limit.gap < 0.05
    grid = planar_dwell_time_limit(
        surface, sensor, 2, C_STAR, bounds, position_spacing=0.5, point_stride=1
    )
    assert limit.primal_time <= grid.primal_time * (1 + 1e-9)
    assert grid.time <= limit.primal_time  # the grid programme's certified dual: a bound too
    rounds = np.array(limit.rounds)
    assert rounds[-1, 2] <= 1.005 or rounds.shape[0] == 12  # priced to feasibility


def test_the_dose_bound_is_certified_and_below_the_column_limit(column_limit):
    """The fast bound's dual, re-weighted at 1 m positions, stays feasible between them."""
    surface, sensor, bounds, limit = column_limit
    bound = planar_dose_bound(
        surface, sensor, 2, C_STAR, bounds, position_spacing=1.0, point_stride=1, rounds=3
    )
    points = surface.points[bound.points]
    largest = largest_load_off_grid(points, bound.dual, bounds, np.random.default_rng(9))
    assert largest <= 1.0 + 1e-9  # bound.dual is already scaled
    assert bound.time <= limit.primal_time
    assert bound.time > 0.5 * limit.primal_time
    assert [level[0] for level in bound.certificate.levels][:2] == [1.0, 0.5]


def test_bad_settings_of_the_column_limit_are_refused():
    from dyncov.errors import DyncovInputError

    surface = small_seamount(half=1.0)
    sensor = MillsCrossSensor(line_height=HEIGHT)
    for settings, fragment in (
        ({"max_rounds": 0}, "max_rounds"),
        ({"columns_per_round": 0}, "columns_per_round"),
        ({"tolerance": 0.0}, "tolerance"),
        ({"position_spacing": -1.0}, "position_spacing"),
    ):
        with pytest.raises(DyncovInputError, match=fragment):
            planar_column_limit(surface, sensor, 1, C_STAR, (-2, 2, -2, 2), **settings)
    with pytest.raises(DyncovInputError, match="full sensor model"):
        planar_column_limit(
            surface, MillsCrossSensor(line_height=HEIGHT, window_nulls=1), 1, C_STAR, (-2, 2, -2, 2)
        )
