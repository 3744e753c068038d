"""Progress on standard error, one policy for the line, the plane and sweeps: bars in a
terminal; elsewhere a line when a stage starts, at most one every LINE_INTERVAL s while it
runs, and one when it ends (no long silence, no flood)."""

import io
import re
import subprocess
import sys

from sonarsim.display import LINE_INTERVAL, CountDisplay, MissionDisplay


class Clock:
    """A clock the test moves by hand, s."""

    def __init__(self):
        self.now = 0.0

    def __call__(self):
        return self.now


def test_a_log_gets_one_line_per_interval_and_every_stage_start_and_end():
    clock, log = Clock(), io.StringIO()
    display = MissionDisplay("m", 600.0, stream=log, clock=clock)
    for step in range(10_000):  # 100 s of wall time, a call every 10 ms
        clock.now = step * 0.01
        display.coverage(step * 0.05, 1.0 - step / 10_000)
    display.coverage(500.0, 0.0)
    for done in range(1, 301):
        clock.now += 0.1
        display.stage("pings", done, 300)
    display.close()
    lines = log.getvalue().splitlines()
    coverage = [line for line in lines if "coverage" in line]
    assert 100.0 / LINE_INTERVAL <= len(coverage) <= 100.0 / LINE_INTERVAL + 2
    assert coverage[-1].endswith("(covered) [0:01:39]") or "(covered)" in coverage[-1]
    pings = [line for line in lines if "pings" in line]
    assert pings[0].startswith("m: pings: 1 of 300") and "pings: 300 of 300" in pings[-1]
    assert len(pings) <= 30.0 / LINE_INTERVAL + 3
    assert lines[0].startswith("m: starting") and lines[-1].startswith("m: done")
    stamps = [
        int(h) * 3600 + int(m) * 60 + int(s)
        for h, m, s in re.findall(r"\[(\d+):(\d+):(\d+)\]", log.getvalue())
    ]
    assert max(b - a for a, b in zip(stamps, stamps[1:], strict=False)) <= LINE_INTERVAL + 1


def test_no_time_left_is_guessed_from_the_first_steps():
    clock, log = Clock(), io.StringIO()
    display = MissionDisplay("m", 600.0, stream=log, clock=clock)
    clock.now = 30.0
    display.coverage(1.0, 1.0 - 1e-9)  # the first steps: no sane extrapolation
    clock.now = 60.0
    display.coverage(100.0, 0.5)  # half way after a minute: about a minute left
    first, second = log.getvalue().splitlines()[1:3]
    assert "left" not in first
    assert "~0:01:00 left" in second


def test_a_sweep_counts_its_runs_without_flooding():
    clock, log = Clock(), io.StringIO()
    shown = CountDisplay("sweep", 1000, unit="run", stream=log, clock=clock)
    for _ in range(1000):
        clock.now += 0.05
        shown.update(1)
    shown.close()
    lines = log.getvalue().splitlines()
    assert lines[0].startswith("sweep: 0 of 1000 runs done")
    assert lines[-1].startswith("sweep: 1000 of 1000 runs done")
    assert len(lines) <= 50.0 / LINE_INTERVAL + 3


def test_a_run_redirected_to_a_file_logs_lines_not_bars(tmp_path, small_scenario_file):
    log = tmp_path / "err.txt"
    with log.open("w") as err:
        done = subprocess.run(
            [sys.executable, "-m", "sonarsim.cli", "run", str(small_scenario_file), "--out",
             str(tmp_path / "out")],
            stdout=subprocess.DEVNULL, stderr=err, check=False,
        )  # fmt: skip
    assert done.returncode == 3  # the small mission ends uncovered at its time limit
    text = log.read_text()
    assert "\r" not in text  # no bar redraws in a file
    lines = text.splitlines()
    assert lines[0].startswith("small seed 0: starting")
    # the small mission ends at its time limit: its last state is said before its "done";
    # the comparison with the front law follows, logged the same way
    first = [line for line in lines if line.startswith("small seed 0: ")]
    assert "t = 20/20 s" in first[-2] and first[-1].startswith("small seed 0: done")
    assert lines[-2].startswith("small seed 0, the same with the front law: done")
    assert lines[-1].startswith("sonarsim: the mission did not reach its goal")
    assert len(lines) < 40


def test_a_sweep_whose_first_run_is_slow_says_it_is_still_working():
    """The heartbeat runs on the real clock: with no run done for a while, lines still come."""
    import time

    log = io.StringIO()
    shown = CountDisplay("sweep", 3, unit="run", stream=log, interval=0.4)
    time.sleep(1.0)  # the first run compiles the kernels
    shown.update(1)
    shown.close()
    lines = log.getvalue().splitlines()
    assert lines[0].startswith("sweep: 0 of 3 runs done")
    assert any(line.startswith("sweep: 0 of 3 runs done, still working") for line in lines)
