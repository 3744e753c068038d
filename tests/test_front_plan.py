"""dyncov.laws.front_plan: the cut's time density, a lone sweep of the front law's speed rule.

Checked from outside the kernel: the dose a pass at the returned speeds delivers, summed from
the raw rate table S(q, x) (not the paced tables the kernel reads), covers every point's need;
the paper's V is symmetric about x = 0, so the sweep in -1 is the mirror of the sweep in +1;
ground that needs nothing is crossed at full speed."""

import numpy as np
import pytest

import sonarsim
from dyncov.dose.line import PassDose, one_pass_speed
from dyncov.laws.front import LEAD_SPAN, NEGLIGIBLE, PACE_ITERATIONS, SCALE_CAP
from dyncov.laws.front_plan import sweep_time_density

MAX_SPEED = 2.0


@pytest.fixture(scope="module")
def paced():
    scenario = sonarsim.load_scenario()
    domain, sensor = scenario.domain(), scenario.coverage_sensor()
    config = scenario.controller_config()
    dose = PassDose(domain, sensor, config.line_start, config.line_end)
    _, pace = one_pass_speed(domain, sensor, config, dose=dose, iterations=PACE_ITERATIONS)
    dose.pace(pace, config.c_star, domain.weights > 0)
    return domain, dose


def density(dose, need, is_open):
    return sweep_time_density(
        dose,
        need,
        is_open,
        MAX_SPEED,
        lead_span=LEAD_SPAN,
        negligible=NEGLIGIBLE,
        scale_cap=SCALE_CAP,
    )


def symmetric_need(x, seed):
    """A random smooth need, even in x, between 0.6 and 1.0 of C* = 6000."""
    rng = np.random.default_rng(seed)
    weights = rng.uniform(0.2, 1.0, 5)
    phases = rng.uniform(0.0, np.pi, 5)
    waves = np.cos(np.outer(np.abs(x), np.arange(1, 6)) / 2.5 + phases) @ (weights / weights.sum())
    return 6000.0 * (0.8 + 0.2 * waves)


@pytest.mark.parametrize("seed", [0, 1])
def test_a_sweep_at_the_density_delivers_every_point_its_need(paced, seed):
    domain, dose = paced
    need = symmetric_need(domain.x, seed)
    is_open = np.ones(domain.x.shape[0], dtype=bool)
    rows = density(dose, need, is_open)
    trapezoid = np.full(dose.positions.shape[0], dose.step)
    trapezoid[[0, -1]] *= 0.5
    rate = dose.rate.astype(np.float64)  # S(q_j, x_k), P per s
    for row in rows:  # s per m at each grid position: dose = sum_j S(q_j, x) dt_j
        delivered = (trapezoid * row) @ rate
        assert np.min(delivered / need) >= 0.99
        # the rule answers the lobe's neediest point: it overshoots by a few per cent, not more
        assert np.median(delivered / need) <= 1.06


def test_the_two_directions_mirror_each_other_on_the_symmetric_v(paced):
    domain, dose = paced
    need = symmetric_need(domain.x, 7)
    forward, backward = density(dose, need, np.ones(domain.x.shape[0], dtype=bool))
    assert np.allclose(dose.positions, -dose.positions[::-1])
    np.testing.assert_allclose(backward, forward[::-1], rtol=5e-3)
    assert not np.allclose(forward, forward[::-1], rtol=5e-3)  # and each alone is not even


def test_ground_that_needs_nothing_is_crossed_at_full_speed(paced):
    domain, dose = paced
    rng = np.random.default_rng(11)
    need = rng.uniform(-3000.0, 6000.0, domain.x.shape[0])
    rows = density(dose, need, np.zeros(domain.x.shape[0], dtype=bool))
    np.testing.assert_array_equal(rows, np.full(rows.shape, 1.0 / MAX_SPEED))
