"""dyncov's parts: domain quadrature, penalty, laws, supervisor (closed forms and definitions)."""

import numpy as np
import pytest

from dyncov import ControllerConfig, Domain, DyncovInputError, Mode, trapezoid_weights
from dyncov.laws import Supervisor, perturbation_control
from dyncov.motion import saturate
from dyncov.testing import normalised_error, penalty, penalty_derivative


def test_trapezoid_weights_integrate_linear_functions_exactly(rng):
    x = np.sort(rng.uniform(-7, 11, 200))
    a, b = rng.normal(size=2)
    exact = a * (x[-1] ** 2 - x[0] ** 2) / 2 + b * (x[-1] - x[0])
    assert np.sum(trapezoid_weights(x) * (a * x + b)) == pytest.approx(exact, rel=1e-12)


def test_trapezoid_error_on_a_quadratic_is_the_textbook_one():
    # uniform h: the trapezoid rule overestimates int x^2 by (b - a) h^2 / 6
    x = np.linspace(0.0, 2.0, 41)
    h = x[1] - x[0]
    estimate = np.sum(trapezoid_weights(x) * x**2)
    assert estimate - 8 / 3 == pytest.approx(2 * h**2 / 6, rel=1e-9)


def test_domain_weights_include_density_and_sum_to_length(rng):
    x = np.linspace(-10, 10, 2001)
    domain = Domain(x, 2.5 * np.abs(x))
    assert domain.weights.sum() == pytest.approx(20.0, rel=1e-14)
    density = rng.uniform(0.5, 2.0, x.shape[0])
    weighted = Domain(x, np.zeros_like(x), density)
    np.testing.assert_allclose(weighted.weights, domain.weights * density)
    assert not domain.weights.flags.writeable


@pytest.mark.parametrize(
    "x, z, density, fragment",
    [
        ([0.0, 1.0, 0.5], [0, 0, 0], None, "strictly increasing"),
        ([0.0, 1.0], [0.0], None, "length 2"),
        ([0.0, np.nan], [0, 0], None, "NaN"),
        ([0.0, 1.0], [0, 0], [-1.0, 1.0], ">= 0"),
        ([0.0, 1.0], [0, 0], [0.0, 0.0], "zero everywhere"),
        ([0.0], [0.0], None, "at least 2"),
    ],
)
def test_domain_rejects_bad_input(x, z, density, fragment):
    with pytest.raises(DyncovInputError, match=fragment):
        Domain(np.array(x), np.array(z, dtype=float), density)


def test_penalty_and_its_derivative(rng):
    x = rng.uniform(-5, 5, 1000)
    for n in (2.0, 3.5):
        np.testing.assert_allclose(penalty(x, n), np.where(x > 0, np.abs(x) ** n, 0.0))
        step = 1e-6
        numeric = (penalty(x + step, n) - penalty(x - step, n)) / (2 * step)
        np.testing.assert_allclose(penalty_derivative(x, n), numeric, rtol=1e-6, atol=1e-8)
        assert np.all(penalty_derivative(x[x <= 0], n) == 0)


def test_normalised_error_is_one_at_start_and_zero_when_covered(rng):
    x = np.linspace(-10, 10, 501)
    domain = Domain(x, np.zeros_like(x), rng.uniform(0.1, 3, 501))
    assert normalised_error(np.zeros(501), domain, 6000.0, 2.0) == pytest.approx(1.0)
    assert normalised_error(np.full(501, 6000.0), domain, 6000.0, 2.0) == 0.0


def test_saturation_keeps_sign_and_clips(rng):
    u = rng.normal(0, 1e4, 100)
    clipped = saturate(u, 2.0)
    assert np.all(np.sign(clipped) == np.sign(u))
    assert np.abs(clipped).max() <= 2.0
    np.testing.assert_array_equal(saturate(u, None), u)


def test_perturbation_law_points_to_the_target():
    u = perturbation_control(np.array([1.0, -3.0]), np.array([4.0, -5.0]), 0.05)
    np.testing.assert_allclose(u, [0.15, -0.1])


@pytest.mark.parametrize(
    "field, value",
    [
        ("c_star", 0.0),
        ("exponent", 1.0),
        ("nominal_gain", -1.0),
        ("max_speed", 0.0),
        ("footprint_fraction", 1.0),
        ("target_selection", "random"),
        ("time_step", float("nan")),
        ("duration", 0.001),
        ("line_end", -20.0),
        ("stall_speed", -1.0),
    ],
)
def test_controller_config_names_the_bad_field(field, value):
    with pytest.raises(DyncovInputError, match=field):
        ControllerConfig(**{field: value})


def make_supervisor(selection="nearest", n=2, claim_radius=2.0):
    config = ControllerConfig(target_selection=selection, claim_radius=claim_radius)
    return Supervisor(n, config), config


def test_condition_c1_switches_to_perturbation_and_picks_the_nearest_uncovered_point():
    supervisor, config = make_supervisor()
    x = np.linspace(-10, 10, 21)
    coverage = np.full(21, 7000.0)
    coverage[[2, 17]] = 100.0  # uncovered at x = -8 and x = 7
    targets = supervisor.update(
        np.array([-1.0, 6.0]), np.array([0.5, 0.5]), np.array([0, 3]), coverage, x
    )
    assert supervisor.modes.tolist() == [Mode.PERTURBATION, Mode.NOMINAL]
    assert targets.tolist() == [2, -1]  # x = -8 is 7 m from -1, x = 7 is 8 m


def test_nearest_target_and_reselection_once_covered():
    supervisor, config = make_supervisor(n=1)
    x = np.linspace(-10, 10, 21)
    coverage = np.full(21, 7000.0)
    coverage[[2, 17]] = 100.0
    targets = supervisor.update(np.array([0.0]), np.array([0.0]), np.array([0]), coverage, x)
    assert x[targets[0]] == 7.0  # 7 m away beats 8 m away
    coverage[17] = 6000.0  # the target is covered now: re-select
    targets = supervisor.update(np.array([5.0]), np.array([0.0]), np.array([0]), coverage, x)
    assert x[targets[0]] == -8.0


def test_stall_speed_counts_as_stalled_and_return_to_nominal():
    supervisor, config = make_supervisor(n=1)
    x = np.linspace(-10, 10, 21)
    coverage = np.zeros(21)
    supervisor.update(np.array([0.0]), np.array([1e-4]), np.array([5]), coverage, x)
    assert supervisor.modes[0] == Mode.PERTURBATION  # slower than stall_speed = 1e-3 m/s
    supervisor.update(np.array([0.0]), np.array([1e-4]), np.array([5]), coverage, x)
    assert supervisor.modes[0] == Mode.PERTURBATION  # still slow: stays
    supervisor.update(np.array([0.0]), np.array([0.3]), np.array([5]), coverage, x)
    assert supervisor.modes[0] == Mode.NOMINAL and supervisor.targets[0] == -1


def test_fleet_aware_skips_points_claimed_by_another_vehicle():
    x = np.linspace(-10, 10, 201)
    coverage = np.full(201, 7000.0)
    near = np.abs(x - 1.0) < 0.05  # uncovered right under vehicle 2
    far = np.abs(x + 6.0) < 0.05
    coverage[near | far] = 0.0
    positions = np.array([0.0, 1.0])
    for selection, expected in (("nearest", 1.0), ("fleet_aware", -6.0)):
        supervisor, _ = make_supervisor(selection)
        targets = supervisor.update(positions, np.array([0.0, 5.0]), np.array([0, 4]), coverage, x)
        assert x[targets[0]] == pytest.approx(expected)


def test_fleet_aware_falls_back_to_nearest_when_everything_is_claimed():
    x = np.linspace(-10, 10, 201)
    coverage = np.full(201, 7000.0)
    coverage[np.abs(x - 1.0) < 0.05] = 0.0
    supervisor, _ = make_supervisor("fleet_aware")
    targets = supervisor.update(
        np.array([0.0, 1.0]), np.array([0.0, 5.0]), np.array([0, 4]), coverage, x
    )
    assert x[targets[0]] == pytest.approx(1.0)
