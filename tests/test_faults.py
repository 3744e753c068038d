"""Faults on the line (a lost vehicle, a stalled one) and their remaining-work limits, checked
from outside: coverage recomputed from the recorded positions with eq. 3 written here, and the
limits re-solved here with an LP of their own (SciPy's HiGHS on a table of BP^2 written
here)."""

import dataclasses

import numpy as np
import pytest
from scipy.optimize import linprog

import sonarsim
from dyncov import ControllerConfig, DyncovInputError, Mode
from dyncov.dose.line import dwell_time_limit

WAVELENGTH = 1500.0 / 500e3
SPACING = 1.5e-3
NS = 40
C_STAR = 6000.0
DT = 0.01


def beam_power(vehicle_x, x, z, line=30.0):
    """BP^2 of eq. 3 at theta = 0, written out: sin(Ns psi) / sin(psi),
    psi = pi d sin(beta) / lambda."""
    beta = np.arctan2(x[None, :] - vehicle_x[:, None], line - z[None, :])
    psi = np.pi * SPACING * np.sin(beta) / WAVELENGTH
    small = np.abs(np.sin(psi)) < 1e-12
    ratio = np.where(small, NS, np.sin(NS * psi) / np.where(small, 1.0, np.sin(psi)))
    return ratio**2


def coverage_until(result, step, *, lost=(), lost_from=None):
    """P after ``step`` steps, from the recorded positions: P_{k+1} = P_k + dt sum_i BP^2;
    the vehicles in ``lost`` give nothing from step ``lost_from`` on."""
    x, z = result.domain_x, result.domain_z
    total = np.zeros_like(x)
    for k, positions in enumerate(result.positions[:step]):
        power = beam_power(positions, x, z)
        if lost_from is not None and k >= lost_from:
            power[list(lost)] = 0.0
        total += DT * power.sum(axis=0)
    return total


def least_dwell(x, z, need):
    """The least total dwell (s) over positions every 5 cm on [-10, 10] m that gives every
    5th point its need (units of P): the LP written here."""
    rows = np.flatnonzero(need > 0)[::5]
    positions = np.linspace(-10.0, 10.0, 401)
    table = beam_power(positions, x[rows], z[rows])
    solution = linprog(
        np.ones(positions.shape[0]), A_ub=-table.T, b_ub=-need[rows], bounds=(0, None),
        method="highs",
    )  # fmt: skip
    assert solution.status == 0
    return solution.fun


def front_scenario(n_vehicles=2, **control):
    scenario = sonarsim.load_scenario(sonarsim.scenario.EFFICIENT_SCENARIO)
    return scenario.replace(
        fleet=dataclasses.replace(scenario.fleet, n_vehicles=n_vehicles),
        control=dataclasses.replace(scenario.control, **control),
        simulation=dataclasses.replace(scenario.simulation, duration=400.0),
    )


def test_a_lost_vehicle_leaves_the_rest_to_finish_against_the_remaining_work():
    failure_time = 10.0
    result = sonarsim.run_mission(front_scenario(failures=[(1, failure_time)]), seed=2)
    assert result.time_to_cover is not None
    k = int(round(failure_time / DT))
    assert np.all(result.positions[k:, 1] == result.positions[k, 1])
    assert np.all(result.modes[k:-1, 1] == Mode.FAILED)
    assert coverage_until(result, result.time.shape[0] - 1, lost=[1], lost_from=k).min() >= C_STAR
    # the limit: what the survivor still had to deliver after the dose of the first 10 s
    delivered = coverage_until(result, k)
    need = np.maximum(C_STAR - delivered, 0.0)
    expected = failure_time + least_dwell(result.domain_x, result.domain_z, need)
    assert result.time_lower_bound == pytest.approx(expected, rel=0.01)
    assert result.time_lower_bound <= result.time_to_cover
    # the run kept P at the failure time, as eq. 3 gives it
    at = int(np.flatnonzero(np.isclose(result.snapshot_time, failure_time))[0])
    assert np.allclose(result.snapshots[at], delivered, rtol=1e-9, atol=1e-6)


def test_a_stalled_vehicle_holds_still_senses_and_is_never_passed():
    start, end = 3.0, 9.0
    result = sonarsim.run_mission(front_scenario(stalls=[(0, start, end)]), seed=4)
    assert result.time_to_cover is not None
    first, last = int(round(start / DT)), int(round(end / DT))
    held = result.positions[first : last + 1, 0]
    assert np.all(held == held[0])
    assert np.all(result.modes[first:last, 0] == Mode.STALLED)
    assert np.all(result.modes[last : last + 50, 0] != Mode.STALLED)
    assert np.any(result.positions[last + 100 :, 0] != held[0])  # it moves on
    # its sensor counted while it sat: every vehicle's dose, the stalled one's included
    final = coverage_until(result, result.time.shape[0] - 1)
    assert final.min() >= C_STAR
    # order and separation on a line: nobody passed it
    order = np.sign(result.positions[:, 1] - result.positions[:, 0])
    assert np.all(order == order[0])
    assert np.min(np.abs(result.positions[:, 1] - result.positions[:, 0])) >= 0.2 - 1e-9
    # the limit: the stalled dwell at its spot is given, the rest of 2 T is free
    stalled = (last - first) * DT
    given = stalled * beam_power(held[:1], result.domain_x, result.domain_z)[0]
    free = least_dwell(result.domain_x, result.domain_z, np.maximum(C_STAR - given, 0.0))
    expected = (free + stalled) / 2
    assert result.time_lower_bound == pytest.approx(expected, rel=0.01)
    assert result.time_lower_bound <= result.time_to_cover


def test_remaining_need_is_linear_in_what_is_left():
    """LP(b) is homogeneous: half of C* left everywhere needs half the dwell; nothing left
    needs none."""
    scenario = sonarsim.load_scenario()
    domain, sensor = scenario.domain(), scenario.coverage_sensor()
    config = scenario.controller_config()
    whole = dwell_time_limit(domain, sensor, config, 2)
    half = dwell_time_limit(domain, sensor, config, 2, delivered=np.full(domain.x.shape, 3000.0))
    assert half.time == pytest.approx(whole.time / 2, rel=1e-6)
    done = dwell_time_limit(domain, sensor, config, 2, delivered=np.full(domain.x.shape, 7000.0))
    assert done.time == 0.0 and done.total_dwell == 0.0
    with pytest.raises(DyncovInputError, match="delivered: must be a finite array of shape"):
        dwell_time_limit(domain, sensor, config, 2, delivered=np.zeros(3))


@pytest.mark.parametrize(
    ("stalls", "match"),
    [
        (((0, 2.0, 1.0),), "stalls = "),
        (((0, -1.0, 1.0),), "stalls = "),
        (((0, 1.0, float("nan")),), "stalls = "),
        (((0, 1.0),), "stalls = "),
        (((0, 1.0, 3.0), (0, 2.0, 4.0)), "vehicle 0's windows overlap"),
    ],
)
def test_bad_stalls_are_refused(stalls, match):
    with pytest.raises(DyncovInputError, match=match):
        ControllerConfig(stalls=stalls)


def test_a_stall_of_a_vehicle_that_does_not_exist_is_named():
    scenario = sonarsim.load_scenario()
    from dyncov import simulate_coverage

    config = dataclasses.replace(scenario.controller_config(), stalls=((5, 1.0, 2.0),))
    with pytest.raises(DyncovInputError, match="stalls: vehicle 5 does not exist"):
        simulate_coverage(
            scenario.domain(), scenario.coverage_sensor(), config, np.array([-1.0, 1.0])
        )
