"""The benchmark suite's bookkeeping: floors counted from closed forms, the agreement rule
that decides whether a peer did equal work, and the command that starts it."""

import numpy as np
import pytest

from benchmarks import peer_checks, problems
from benchmarks.peers.runner import PEERS, PeerError, pins
from benchmarks.suite import main as suite_main
from sonarsim.cli import main


def test_das_floor_counts_four_flops_per_term_or_the_bytes():
    floor = {"matmul_flops": 1e11, "copy_bytes_per_s": 1e12}
    terms = 181 * 40 * 20_000
    assert problems.das_floor(floor) == pytest.approx(4 * terms / 1e11)
    slow_memory = {"matmul_flops": 1e11, "copy_bytes_per_s": 1e9}
    assert problems.das_floor(slow_memory) == pytest.approx((40 + 181) * 20_000 * 8 / 1e9)


def test_reference_scene_lies_inside_the_record():
    start = problems.record_start()
    end = start + problems.N_SAMPLES / problems.SAMPLE_RATE
    arrival = 2 * problems.AGREEMENT_RANGES / problems.SOUND_SPEED
    assert np.all((arrival > start) & (arrival < end))
    angles = np.degrees(problems.das_angles())
    assert angles.size == 181 and angles[0] == -45 and angles[-1] == 45


def synthetic_peaks(rng, beams, plateau=False):
    """Per-beam peak values: four main lobes on a sidelobe floor, a plateau optionally."""
    value = rng.uniform(0.0, 0.1, 181)
    for b in beams:
        value[b - 3 : b + 4] = 1.0 - 0.1 * np.abs(np.arange(-3, 4))
    if plateau:
        value[beams[-1] + 1] = value[beams[-1]]  # two identical neighbouring beams
    return value


def test_agreement_accepts_equal_peaks_and_a_plateau(rng):
    beams = np.sort(rng.choice(np.arange(10, 170, 20), 4, replace=False))
    ours = synthetic_peaks(rng, beams)
    index = rng.integers(0, 20_000, 181).astype(float)
    assert np.array_equal(peer_checks.scatterer_beams(ours), beams)
    peer = synthetic_peaks(rng, beams, plateau=True)
    agrees, difference, _, peer_beams = peer_checks.agreement(index, ours, index + 1.0, peer)
    assert agrees and difference == 1.0
    assert np.all(np.abs(peer_beams - beams) <= 1)


def test_agreement_rejects_a_shifted_range_or_a_wrong_angle(rng):
    beams = np.array([30, 74, 120, 164])
    ours = synthetic_peaks(rng, beams)
    index = rng.integers(0, 20_000, 181).astype(float)
    shifted = index.copy()
    shifted[120] += peer_checks.AGREE_SAMPLES + 1
    assert not peer_checks.agreement(index, ours, shifted, ours)[0]
    mirrored = synthetic_peaks(rng, 180 - beams[::-1] + 4)  # a fan mirrored and offset
    assert not peer_checks.agreement(index, ours, index, mirrored)[0]


def test_geometry_check_finds_the_scene(rng):
    angles = problems.das_angles()
    beams = np.sort(
        [int(np.argmin(np.abs(angles - np.radians(a)))) for a in problems.AGREEMENT_ANGLES_DEG]
    )
    index = np.zeros(181)
    order = np.argsort(problems.AGREEMENT_ANGLES_DEG)
    index[beams] = (
        2 * problems.AGREEMENT_RANGES[order] / problems.SOUND_SPEED - problems.record_start()
    ) * problems.SAMPLE_RATE + rng.uniform(-0.4, 0.4, 4)
    check = peer_checks.geometry_check(index, beams, angles)
    assert check["beams_match"] and check["max_arrival_error_samples"] < 0.5


def test_every_peer_is_pinned_in_an_optional_extra():
    for peer in PEERS:
        (requirement,) = pins(peer)
        assert requirement.startswith(f"{peer}==")
    with pytest.raises(PeerError, match="peer-nothing"):
        pins("nothing")


def test_the_suite_rejects_unknown_options_and_the_package_has_no_bench_command(capsys):
    """The suite is source-only (python -m benchmarks); the installed command does not reach
    into the checkout for it."""
    with pytest.raises(SystemExit) as stop:
        suite_main(["--no-such-option"])
    assert stop.value.code == 2
    assert "python -m benchmarks" in capsys.readouterr().err
    with pytest.raises(SystemExit) as stop:
        main(["bench"])
    assert stop.value.code == 2
    assert "invalid choice: 'bench'" in capsys.readouterr().err


def test_the_real_time_yardstick_is_a_linear_interpolation_das(rng):
    """benchmarks/_linear_das.py: sum over elements of the linear interpolation between the two
    samples around n + delay, written out here for a random record."""
    from benchmarks._linear_das import linear_das

    signals = rng.standard_normal((5, 300))
    delays = rng.uniform(-20.0, 20.0, (3, 5))
    out = np.zeros((3, 300))
    linear_das(signals, delays, out)
    expected = np.zeros((3, 300))
    for a in range(3):
        for l in range(5):
            for n in range(300):
                t = n + delays[a, l]
                i = int(np.floor(t))
                if 0 <= i and i + 1 < 300:
                    expected[a, n] += signals[l, i] + (t - i) * (signals[l, i + 1] - signals[l, i])
    np.testing.assert_allclose(out, expected, rtol=0, atol=1e-12)


def test_a_time_below_its_floor_is_flagged(capsys):
    from benchmarks.suite import Table

    table = Table()
    table.add("problem", "impl", 1.0, floor=2.0)
    table.add("problem", "impl", 3.0, floor=2.0)
    assert "counted wrong" in table.rows[0]["note"]
    assert "counted wrong" not in table.rows[1]["note"]


def test_the_generalisation_benchmark_names_an_unknown_case_and_builds_its_faults():
    from benchmarks import controller_generalisation as bench

    with pytest.raises(SystemExit, match="unknown case 'N3x'"):
        bench.main(["--cases", "N3x", "--seeds", "0:1"])
    front, lawnmower = bench.scenario_for("stall4", 21)
    assert front.control.stalls == ((1, 2.0, 7.0),) and lawnmower is None
    front, lawnmower = bench.scenario_for("lost8", 13)
    assert front.control.failures == ((5, 5.0),) and front.fleet.n_vehicles == 8


def test_the_step_benchmark_seabed_rises_by_the_height_over_five_centimetres():
    from benchmarks import step_honesty as bench

    for height in (0.5, 3.0):
        scenario = bench.scenario_for(height)
        z = scenario.seabed.elevation_at(np.array([2.45, 2.5, 2.55, 2.6]))
        slope = 0.12
        np.testing.assert_allclose(z[2] - z[1], height + slope * 0.05, atol=1e-12)
        np.testing.assert_allclose(z[3] - z[2], slope * 0.05, atol=1e-12)
        assert scenario.fleet.n_vehicles == 3 and scenario.imaging.enabled
