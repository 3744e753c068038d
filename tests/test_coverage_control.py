"""The dwell-time limit, the depth-matched lawnmower and the coverage-front law,
checked from outside: coverage is recomputed from the recorded positions with eq. 3 written
here, and the LP limits are the values an independent computation gave (issue 9)."""

import dataclasses
import math

import numpy as np
import pytest

import sonarsim
from dyncov import Mode
from dyncov.dose import coverage_time_lower_bound
from dyncov.dose.line import dwell_time_limit
from sonarsim.cli import main

WAVELENGTH = 1500.0 / 500e3
SPACING = 1.5e-3
NS = 40


def beam_power(vehicle_x, x, z, line=30.0):
    """BP^2 of eq. 3 at theta = 0, written out: sin(Ns psi) / sin(psi),
    psi = pi d sin(beta) / lambda."""
    beta = np.arctan2(x[None, :] - vehicle_x[:, None], line - z[None, :])
    psi = np.pi * SPACING * np.sin(beta) / WAVELENGTH
    small = np.abs(np.sin(psi)) < 1e-12
    ratio = np.where(small, NS, np.sin(NS * psi) / np.where(small, 1.0, np.sin(psi)))
    return ratio**2


def recomputed_coverage(result):
    """P at the end, from the recorded positions: P_{k+1} = P_k + dt sum_i BP^2(q_i(k))."""
    dt = result.scenario.simulation.time_step
    x, z = result.domain_x, result.domain_z
    total = np.zeros_like(x)
    for positions in result.positions[:-1]:
        total += dt * beam_power(positions, x, z).sum(axis=0)
    return total


def paper(n_vehicles=2, **control):
    scenario = sonarsim.load_scenario()
    return scenario.replace(
        fleet=dataclasses.replace(scenario.fleet, n_vehicles=n_vehicles),
        control=dataclasses.replace(scenario.control, **control),
        simulation=dataclasses.replace(scenario.simulation, duration=400.0),
    )


def test_dwell_time_limit_matches_the_independent_programme():
    scenario = sonarsim.load_scenario()
    domain, sensor = scenario.domain(), scenario.coverage_sensor()
    config = scenario.controller_config()
    expected = {1: 110.5, 2: 55.25, 4: 27.62, 8: 13.81}  # s, issue 9, 1 cm grids
    for n, seconds in expected.items():
        limit = dwell_time_limit(domain, sensor, config, n)
        assert limit.time == pytest.approx(seconds, rel=0.02)
        assert np.all(limit.dwell >= -1e-9)
    # the energy bound is the looser one
    energy = 6000.0 * 20.0 / (2 * coverage_time_lower_bound(domain, sensor, config, 1)[2])
    assert energy < 55.25


def test_front_law_covers_the_true_seabed_without_collapse():
    result = sonarsim.run_mission(paper(law="front"), seed=0)
    assert result.time_to_cover is not None
    assert result.time_to_cover <= 1.3 * result.time_lower_bound
    coverage = recomputed_coverage(result)
    np.testing.assert_allclose(coverage, result.coverage, rtol=1e-9, atol=1e-6)
    assert coverage.min() >= 6000.0
    later = result.positions[int(10.0 / 0.01) :]
    assert np.min(np.abs(later[:, 0] - later[:, 1])) >= 0.1
    assert result.min_separation >= 0.1


def test_paper_laws_collapse_the_fleet_into_one_vehicle():
    """The documented behaviour of laws (7)+(8) with the nearest target: after a few seconds
    the vehicles close in on one another (the fleet acts as one vehicle): after 100 s their
    median gap is centimetres or less, inside one -3 dB footprint (half-width >= 0.1 m)."""
    scenario = paper()
    scenario = scenario.replace(simulation=dataclasses.replace(scenario.simulation, duration=150.0))
    result = sonarsim.run_mission(scenario, seed=0)
    gap = np.abs(result.positions[:, 0] - result.positions[:, 1])
    assert np.median(gap[int(100.0 / 0.01) :]) < 0.05  # m


def test_lawnmower_is_depth_matched_and_covers():
    result = sonarsim.run_mission(paper(), seed=1, strategy="lawnmower")
    assert result.time_to_cover is not None
    assert result.time_to_cover <= 1.3 * result.time_lower_bound
    assert recomputed_coverage(result).min() >= 6000.0
    # the sweep is slower over the shallow ends than over the deep apex: speed tracks depth
    speed = np.abs(result.controls)
    sweeping = (speed > 0) & (speed < 1.9)
    q = result.positions[sweeping]
    v = speed[sweeping]
    assert np.median(v[np.abs(q) > 8]) < 0.5 * np.median(v[np.abs(q) < 2])


@pytest.mark.parametrize(
    ("text", "key"),
    [
        ('law = "fastest"', "control.law"),
        ("failures = [[2, 1.0]]", "control.failures"),
        ("failures = [[0, -1.0]]", "control.failures"),
        ("failures = [[0, 1.0], [0, 2.0]]", "control.failures"),
        ("stalls = [[0, 5.0, 4.0]]", r"control.stalls\[0\]"),
        ("stalls = [[2, 1.0, 2.0]]", r"control.stalls\[0\]"),
        ("stalls = [[0, 1.0]]", r"control.stalls\[0\]"),
        ("stalls = [[0, 1.0, 3.0], [0, 2.0, 4.0]]", "vehicle 0's stalls .* overlap"),
        ("stalls = 3", "control.stalls"),
        ("coverage_margin = -0.1", "control.coverage_margin"),
        ("min_separation = nan", "control.min_separation"),
    ],
)
def test_bad_control_keys_are_named(text, key):
    with pytest.raises(sonarsim.ScenarioError, match=key):
        sonarsim.parse_scenario(f"[control]\n{text}\n")


def test_shipped_efficient_scenario_is_the_paper_with_the_front_law():
    efficient = sonarsim.load_scenario(sonarsim.scenario.EFFICIENT_SCENARIO)
    base = sonarsim.load_scenario()
    assert efficient.control.law == "front"
    assert efficient.seabed == base.seabed and efficient.sensor == base.sensor
    assert efficient.fleet == base.fleet and efficient.control.c_star == base.control.c_star
    assert math.isclose(efficient.control.coverage_margin, 0.005)


def test_imaging_in_the_loop_reports_coverage_on_the_true_seabed(tmp_path, capsys):
    """The controller credits coverage on its estimate; the verdict is checked on the truth:
    the run file and the CLI line carry the true seabed's least coverage, recomputed here."""
    path = tmp_path / "front_imaging.toml"
    path.write_text(
        "\n".join(
            [
                'name = "front_imaging"',
                "[seabed]\nlength = 4.0\nn_points = 401",
                '[control]\nlaw = "front"',
                "[simulation]\nduration = 60.0",
                "[imaging]\nenabled = true\nping_interval = 2.0\nangles_deg = [-30.0, 30.0, 3.0]",
            ]
        )
    )
    status = main(["run", str(path), "--out", str(tmp_path / "out"), "--no-progress"])
    line = capsys.readouterr().out.splitlines()[0]
    back = sonarsim.open_run(tmp_path / "out" / "mission.h5")
    truth = recomputed_coverage(back).min() / 6000.0
    assert back.true_min_coverage == pytest.approx(truth, rel=1e-9)
    assert back.covered_on_true_seabed == (back.time_to_cover is not None and truth >= 1.0)
    assert status == (0 if back.time_to_cover is not None and truth >= 1.0 else 3)
    assert f"true seabed min P = {truth:.3f} C*" in line
    assert ("NOT covered on the true seabed" in line) == (not back.covered_on_true_seabed)
    # every vehicle (2) pings at t = 0, 2, 4, ... s up to the last step
    pings = 2 * (int(np.floor(back.time[-1] / 2.0 + 1e-9)) + 1)
    assert back.imaging.ping_time.size == pings
    assert f"after {pings} pings (profile RMSE {back.imaging.profile_rmse:.3f} m)" in line


def test_nominal_law_magnitude_matches_an_independent_quadrature():
    """Law (7) for one vehicle over a flat seabed with P = 0 (h' = n C*^(n-1) = 2 C*):
    u = k * integral of h'(C* - P) BP dBP/dbeta dbeta/dq phi dx, with BP, its derivative and
    dbeta/dq written here and the integral by a fine trapezoid rule; the vehicle sits off
    centre so that the integral is not zero by symmetry. The 1/2 of (7) and k_i matter."""
    from dyncov import ControllerConfig, Domain, simulate_coverage
    from sonarsim.acoustics import LineArray
    from sonarsim.coverage import BeamPatternSensor

    rng = np.random.default_rng(7)
    depth = rng.uniform(18.0, 28.0)  # m below the line z = 30
    q0 = rng.uniform(4.0, 6.0)  # m, off the centre of [-6, 6]
    gain = 0.05
    x = np.linspace(-6.0, 6.0, 6001)
    z = np.full_like(x, 30.0 - depth)
    config = ControllerConfig(
        c_star=6000.0, nominal_gain=gain, max_speed=None, time_step=0.01, duration=0.02,
        line_start=-6.0, line_end=6.0,
    )  # fmt: skip
    sensor = BeamPatternSensor(LineArray(NS, SPACING, 500e3, 1500.0), line_height=30.0)
    history = simulate_coverage(Domain(x, z), sensor, config, np.array([q0]))
    assert history.modes[0, 0] == Mode.NOMINAL

    beta = np.arctan2(x - q0, depth)
    psi = np.pi * SPACING * np.sin(beta) / WAVELENGTH
    bp = np.sin(NS * psi) / np.sin(psi)
    dpsi_dbeta = np.pi * SPACING * np.cos(beta) / WAVELENGTH
    dbp_dpsi = (NS * np.cos(NS * psi) * np.sin(psi) - np.sin(NS * psi) * np.cos(psi)) / np.sin(
        psi
    ) ** 2
    dbeta_dq = -depth / ((x - q0) ** 2 + depth**2)
    integrand = 2.0 * 6000.0 * bp * dbp_dpsi * dpsi_dbeta * dbeta_dq
    expected = gain * np.sum(0.5 * (integrand[1:] + integrand[:-1]) * np.diff(x))
    assert abs(expected) > 1.0  # m/s: not zero by symmetry
    assert history.controls[0, 0] == pytest.approx(expected, rel=2e-3)


def test_pass_dose_table_matches_an_independent_quadrature():
    """B(a..b; x) of dyncov.dose.line (the dose a pass at the pace gives x between positions a
    and b) against BP^2 / v_p integrated here on a fine grid of its own."""
    from dyncov.dose.line import PassDose, one_pass_speed

    scenario = sonarsim.load_scenario()
    domain, sensor = scenario.domain(), scenario.coverage_sensor()
    config = scenario.controller_config()
    dose = PassDose(domain, sensor, config.line_start, config.line_end)
    _, speed = one_pass_speed(domain, sensor, config, dose=dose)
    dose.pace(speed, config.c_star, domain.weights > 0)
    rng = np.random.default_rng(11)
    for _ in range(3):
        a, b = np.sort(rng.uniform(-9.5, 9.5, 2))
        columns = rng.integers(0, domain.size, 5)
        q = np.linspace(a, b, 20001)
        tau = 1.0 / dose.pace_at(q)  # s/m: the pace the table was built from
        power = beam_power(q, domain.x[columns], domain.z[columns])
        expected = np.sum(0.5 * (power[1:] * tau[1:, None] + power[:-1] * tau[:-1, None])
                          * np.diff(q)[:, None], axis=0)  # fmt: skip
        got = dose.paced_between(b, a, columns)
        np.testing.assert_allclose(got, expected, rtol=0.02, atol=0.002 * config.c_star)
    # one whole pass at the pace gives the median needed point C*
    assert np.median(dose.paced_total[domain.weights > 0]) == pytest.approx(6000.0, rel=1e-3)


def test_main_lobes_span_the_first_nulls_of_the_geometry():
    """PassDose.main_lobes ends each position's main lobe at its far first null: on the
    V's right flank (z_b = 2.5 x, line at 30 m) the point seen at the first null,
    (x - q) = tan(beta_null) (30 - 2.5 x), sin(beta_null) = lambda / (Ns d)."""
    from dyncov.dose.line import PassDose

    scenario = sonarsim.load_scenario()
    domain, sensor = scenario.domain(), scenario.coverage_sensor()
    config = scenario.controller_config()
    dose = PassDose(domain, sensor, config.line_start, config.line_end)
    far_edge = domain.x[dose.main_lobes()[:, 1]]
    slope = np.tan(np.arcsin(WAVELENGTH / (NS * SPACING)))
    for q in np.random.default_rng(5).uniform(1.0, 8.0, 6):
        j = int(np.argmin(np.abs(dose.positions - q)))
        q = dose.positions[j]
        expected = (q + 30.0 * slope) / (1.0 + 2.5 * slope)
        assert far_edge[j] == pytest.approx(expected, abs=0.015)


@pytest.mark.parametrize(("n_vehicles", "seed"), [(4, 2), (8, 0)])
def test_front_law_is_near_the_dwell_time_limit(n_vehicles, seed):
    """N = 4 (seed 2) measured 1.040x and N = 8 (seed 0) 1.054x the LP limit; the law must stay
    within 1.06x / 1.08x, cover the true seabed (recomputed) and keep the vehicles apart."""
    result = sonarsim.run_mission(paper(n_vehicles, law="front"), seed=seed)
    assert result.time_to_cover is not None
    bound = 1.06 if n_vehicles == 4 else 1.08
    assert result.time_to_cover <= bound * result.time_lower_bound
    assert recomputed_coverage(result).min() >= 6000.0
    assert result.min_separation >= 0.1


def test_separation_is_measured_among_the_vehicles_still_running():
    from sonarsim.missions.line import minimum_separation

    rng = np.random.default_rng(3)
    steps = 2000
    a = np.linspace(-5.0, 5.0, steps) + rng.normal(0, 1e-3, steps)
    b = np.full(steps, 0.0)  # lost at 5 s and left where it was: a passes through it
    c = np.full(steps, 8.0)
    positions = np.stack([a, b, c], axis=1)
    assert minimum_separation(positions, 0.01) < 0.01
    # the gap is measured from 10 s on (row 1000), when vehicle 1 (lost at 5 s) is gone
    kept = minimum_separation(positions, 0.01, [(1, 5.0)])
    assert kept == pytest.approx(np.min(np.abs(positions[1000:, 0] - positions[1000:, 2])))


def test_dwell_record_recredits_the_coverage_of_the_recorded_steps():
    """P from the dwell record (dyncov.recredit) on the same rates equals the step-by-step
    Euler sum of eq. 3 written here, for a fresh random trajectory of two vehicles."""
    from dyncov.recredit import DwellRecord

    rng = np.random.default_rng(23)
    scenario = sonarsim.load_scenario()
    domain, sensor = scenario.domain(), scenario.coverage_sensor()
    dt, steps = 0.01, 1500
    velocity = rng.uniform(-0.5, 0.5, (steps, 2))
    path = np.clip(rng.uniform(-8, 8, 2) + np.cumsum(velocity * dt, axis=0), -10.0, 10.0)
    record = DwellRecord(-10.0, 10.0)
    for positions in path:
        record.add(positions, dt)
    expected = sum(dt * beam_power(q, domain.x, domain.z).sum(axis=0) for q in path)
    got = record.coverage(sensor, domain.x, domain.z)
    assert got.sum() == pytest.approx(expected.sum(), rel=1e-3)
    np.testing.assert_allclose(got, expected, rtol=0.01, atol=1e-3 * expected.max())
