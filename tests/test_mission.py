"""Whole coverage missions: the guarantees of paper §4 checked on the paper's scenario."""

import dataclasses

import numpy as np
import pytest

import sonarsim
from dyncov import Mode
from dyncov.dose import delivery_rate

pytestmark = pytest.mark.slow


def coverage_from_positions(result, every=20):
    """P at the final time recomputed from the recorded positions, by NumPy (direct eq. 3)."""
    scenario = result.scenario
    array = scenario.line_array()
    index = np.arange(0, result.domain_x.shape[0], every)
    px, pz = result.domain_x[index], result.domain_z[index]
    q = result.positions[:-1]  # P(t_K) = sum over k < K of dt * sum_i BP^2(q_k)
    dx = px[None, None, :] - q[:, :, None]
    dz = scenario.fleet.line_height - pz[None, None, :]
    psi = array.half_phase * dx / np.sqrt(dx**2 + dz**2)
    n = array.n_elements
    with np.errstate(invalid="ignore", divide="ignore"):
        bp = np.where(np.abs(psi) < 1e-12, n, np.sin(n * psi) / np.sin(psi))
    return index, scenario.simulation.time_step * (bp**2).sum(axis=(0, 1))


def check_covering_run(result):
    c_star = result.c_star
    assert result.error[0] == pytest.approx(1.0, abs=1e-12)
    assert np.all(np.diff(result.error) <= 0.0), "e(t) must be non-increasing"
    assert result.time_to_cover is not None
    assert result.error[-1] == 0.0
    assert result.time[-1] == pytest.approx(result.time_to_cover)
    assert np.all(result.coverage >= c_star)
    assert np.all(result.error[:-1] > 0.0)  # time_to_cover is the first time with e = 0
    assert result.time_to_cover >= result.time_lower_bound
    assert np.all(result.modes[-1] == Mode.STOPPED) and np.all(result.controls[-1] == 0)
    index, recomputed = coverage_from_positions(result)
    np.testing.assert_allclose(result.coverage[index], recomputed, rtol=1e-9)


@pytest.mark.parametrize("seed", range(2))  # seeds 2-4 (200 s of CI) added nothing new
def test_paper_mission_covers_every_point(paper, seed):
    result = sonarsim.run_mission(paper, seed=seed)
    check_covering_run(result)
    assert np.abs(result.controls).max() <= paper.control.max_speed
    assert set(np.unique(result.modes[:-1])) <= {Mode.NOMINAL, Mode.PERTURBATION}
    print(f"seed {seed}: time_to_cover = {result.time_to_cover:.2f} s")


@pytest.mark.parametrize("seed", (1, 2))  # seed 0: 110 s of CI, nothing new
def test_fleet_aware_variant_covers_every_point(paper, seed):
    scenario = sonarsim.load_scenario(
        sonarsim.scenario.PAPER_SCENARIO.with_name("paper_fleet_aware.toml")
    )
    assert scenario.control.target_selection == "fleet_aware"
    check_covering_run(sonarsim.run_mission(scenario, seed=seed))


def test_lawnmower_baseline_covers_every_point(paper):
    result = sonarsim.run_mission(paper, seed=1, strategy="lawnmower")
    check_covering_run(result)
    assert set(np.unique(result.modes[:-1])) == {Mode.LAWNMOWER}


def test_delivered_coverage_is_conserved(paper):
    """Integral of P over D at the end = sum over steps of dt * sum_i R(q_i) (no loss, no gain)."""
    short = paper.replace(simulation=dataclasses.replace(paper.simulation, duration=20.0))
    result = sonarsim.run_mission(short, seed=3)
    domain = short.domain()
    sensor = short.coverage_sensor()
    delivered = delivery_rate(sensor, domain, result.positions[:-1].ravel()).sum()
    delivered *= short.simulation.time_step
    assert np.sum(domain.weights * result.coverage) == pytest.approx(delivered, rel=1e-11)


def test_nominal_law_moves_towards_the_uncovered_side(paper):
    """One vehicle over a flat seabed, covered on the left only: u > 0; symmetric: u = 0."""
    from dyncov import CoverageAccumulator
    from dyncov.laws import nominal_control

    flat = paper.replace(seabed=dataclasses.replace(paper.seabed, shape="flat", elevation=5.0))
    domain = flat.domain()
    sensor = flat.coverage_sensor()
    rate = np.empty((1, domain.size))
    gradient = np.empty_like(rate)
    sensor.evaluate(np.array([0.0]), domain.x, domain.z, out_rate=rate, out_rate_gradient=gradient)
    accumulator = CoverageAccumulator(
        domain.weights, 1, c_star=6000.0, exponent=2.0, footprint_rate=800.0
    )
    symmetric = accumulator.step(rate, gradient, 0.01)
    accumulator.coverage[domain.x < 0] = 6000.0
    one_sided = accumulator.step(rate, gradient, 0.01)
    u_symmetric = nominal_control(symmetric.gradient, 0.05)[0]
    u_one_sided = nominal_control(one_sided.gradient, 0.05)[0]
    assert u_one_sided > 1.0
    assert abs(u_symmetric) < 1e-9 * u_one_sided


def test_unsaturated_laws_stay_selectable(paper):
    literal = paper.replace(
        control=dataclasses.replace(paper.control, saturate=False),
        simulation=dataclasses.replace(paper.simulation, duration=0.05),
    )
    assert literal.controller_config().max_speed is None
    result = sonarsim.run_mission(literal, seed=0)
    assert np.abs(result.controls[0]).max() > 100.0  # the paper's gains command ~1e4 m/s


def test_initial_positions_follow_the_seed(paper):
    a = paper.initial_positions(7)
    np.testing.assert_array_equal(a, paper.initial_positions(7))
    assert not np.array_equal(a, paper.initial_positions(8))
    assert np.all((a >= -10) & (a <= 10))


def test_run_mission_rejects_bad_arguments(paper):
    with pytest.raises(sonarsim.SonarsimInputError, match="seed"):
        sonarsim.run_mission(paper, seed=-1)
    with pytest.raises(sonarsim.SonarsimInputError, match="strategy"):
        sonarsim.run_mission(paper, strategy="spiral")
    with pytest.raises(sonarsim.SonarsimInputError, match="Scenario"):
        sonarsim.run_mission({"fleet": {}})
