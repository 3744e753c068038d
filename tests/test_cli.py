"""The command line: a run writes its figures and run file; bad input is one line, exit 2."""

import subprocess
import sys

import numpy as np
import pytest

import sonarsim
from sonarsim.cli import main


def test_run_writes_figures_and_run_file(tmp_path, small_scenario_file, capsys):
    """The small mission ends at its 20 s limit uncovered: everything is written, and the exit
    status says the goal was missed (3)."""
    out = tmp_path / "out"
    assert main(["run", str(small_scenario_file), "--out", str(out), "--no-progress"]) == 3
    names = sorted(p.name for p in out.iterdir())
    assert names == [
        "fig3_beam_pattern.png",
        "fig4_deployment.png",
        "fig5_control_effort.png",
        "fig6_error.png",
        "fig6_error_comparison.png",
        "fig7_coverage.png",
        "mission.h5",
        "summary.png",
    ]
    for name in names:
        if name.endswith(".png"):
            assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    result = sonarsim.open_run(out / "mission.h5")
    assert result.scenario.name == "small"
    assert result.time_to_cover is None
    shown = capsys.readouterr()
    assert "small, seed 0, controller" in shown.out and "NOT covered within 20 s" in shown.out
    assert "did not reach its goal" in shown.err and "exit status 3" in shown.err


COVERED_SCENARIO = """
name = "short"
[seabed]
length = 4.0
n_points = 401
[fleet]
initial_positions = [-1.0, 1.5]
[control]
law = "front"
[simulation]
time_step = 0.05
duration = 30.0
"""


def test_a_covered_run_exits_0_and_a_short_one_reports_its_final_separation(tmp_path, capsys):
    """A 4 m seabed that the front law covers in 8 s: exit status 0, nothing on stderr, and
    the separation is the final one (the "after 10 s" figure needs a mission past 10 s)."""
    path = tmp_path / "short.toml"
    path.write_text(COVERED_SCENARIO)
    assert main(["run", str(path), "--out", str(tmp_path / "o"), "--no-progress"]) == 0
    shown = capsys.readouterr()
    assert shown.err == ""
    first = shown.out.splitlines()[0]
    covered_at = float(first.split("covered at t = ")[1].split(" s")[0])
    assert covered_at < 10.0
    assert "least separation at the end" in first and "after 10 s" not in first


def test_second_run_needs_overwrite(tmp_path, small_scenario_file, capsys):
    args = ["run", str(small_scenario_file), "--out", str(tmp_path), "--no-progress"]
    assert main(args) == 3  # written, but not covered within its 20 s
    before = (tmp_path / "mission.h5").read_bytes()
    assert main(args) == 2
    assert "--overwrite" in capsys.readouterr().err
    assert (tmp_path / "mission.h5").read_bytes() == before
    status = main(args + ["--overwrite", "--strategy", "lawnmower"])
    replaced = sonarsim.open_run(tmp_path / "mission.h5")
    assert replaced.strategy == "lawnmower"
    assert status == (0 if replaced.covered_on_true_seabed else 3)


@pytest.mark.parametrize(
    "content, fragment",
    [
        ("[sensor]\nsound_speed = -1.0\n", "sensor.sound_speed"),
        ("[fleet]\nwhatever = 1\n", "fleet.whatever"),
        ("[control\n", "not valid TOML"),
        ("# nothing but a comment\n", "holds no keys"),
    ],
)
def test_bad_scenario_is_one_line_and_exit_2(tmp_path, content, fragment, capsys):
    path = tmp_path / "bad.toml"
    path.write_text(content)
    assert main(["run", str(path), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert fragment in err
    assert err.count("\n") == 1 and err.startswith("sonarsim: error:")
    assert not (tmp_path / "o" / "mission.h5").exists()


def test_unwritable_output_is_refused_before_any_work(tmp_path, small_scenario_file, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("I am a file")
    assert main(["run", str(small_scenario_file), "--out", str(blocker / "sub")]) == 2
    assert "--out" in capsys.readouterr().err


def test_console_script_prints_no_traceback(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text("[control]\nc_star = nan\n")
    done = subprocess.run(
        [sys.executable, "-m", "sonarsim.cli", "run", str(path)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 2
    assert "Traceback" not in done.stderr
    assert "control.c_star = nan" in done.stderr


def test_version_and_run_help_describe_every_option(capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["--version"])
    assert exit_info.value.code == 0
    assert capsys.readouterr().out.strip() == f"sonarsim {sonarsim.__version__}"
    with pytest.raises(SystemExit):
        main(["run", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    for fragment in ("--strategy", "lawnmower: the planned", "--seed", "(default: 0)", "--out"):
        assert fragment in text


def test_a_refused_or_interrupted_run_leaves_no_folder_behind(
    tmp_path, small_scenario_file, capsys, monkeypatch
):
    out = tmp_path / "new" / "deeper"
    with pytest.raises(SystemExit) as exit_info:  # argparse refuses it: nothing is created
        main(["run", str(small_scenario_file), "--out", str(out), "--seed", "-1"])
    assert exit_info.value.code == 2 and "a seed is an integer >= 0" in capsys.readouterr().err
    assert not (tmp_path / "new").exists()

    # Ctrl-C during the mission, after the folder was made: the folders it made are removed
    def interrupted_mission(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(sonarsim.workflow, "run_mission", interrupted_mission)
    assert main(["run", str(small_scenario_file), "--out", str(out), "--no-progress"]) == 130
    assert "no partial run file" in capsys.readouterr().err
    assert not (tmp_path / "new").exists()
    existing = tmp_path / "kept"
    existing.mkdir()
    assert main(["run", str(small_scenario_file), "--out", str(existing), "--no-progress"]) == 130
    assert existing.is_dir()  # a folder that was there before is left alone


@pytest.mark.parametrize("delay", [0.3, 0.6])
def test_ctrl_c_while_the_command_starts_prints_one_line(tmp_path, delay):
    """SIGINT while `import sonarsim` (NumPy, Numba, SciPy) is still loading: one line, no
    traceback, exit status 130 (or, if it lands before Python's own handler, killed by it)."""
    import shutil
    import signal
    import subprocess
    import time
    from pathlib import Path

    beside = Path(sys.executable).parent / "sonarsim"  # the environment's scripts folder
    command = str(beside) if beside.is_file() else shutil.which("sonarsim")
    assert command, "the sonarsim command is installed with the package"
    process = subprocess.Popen(
        [command, "run", "--out", str(tmp_path / "out"), "--no-progress"],
        stderr=subprocess.PIPE,
        stdout=subprocess.PIPE,
        text=True,
        # as from a terminal: a shell starts background jobs with SIGINT ignored, and a
        # test run from one would pass that on (then Python never sees the Ctrl-C)
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    time.sleep(delay)
    process.send_signal(signal.SIGINT)
    _, stderr = process.communicate(timeout=120)
    assert "Traceback" not in stderr, stderr
    assert process.returncode in (130, -signal.SIGINT), (process.returncode, stderr)
    if process.returncode == 130:
        assert len(stderr.strip().splitlines()) == 1 and "interrupted" in stderr
    assert not (tmp_path / "out").exists()


def test_both_packages_errors_share_one_neutral_base():
    from dyncov import DyncovInputError, InputError
    from sonarsim import ScenarioError, SonarsimInputError

    for error in (DyncovInputError, SonarsimInputError, ScenarioError):
        assert issubclass(error, InputError) and issubclass(error, ValueError)
    assert not issubclass(SonarsimInputError, DyncovInputError)
    assert not issubclass(DyncovInputError, SonarsimInputError)


def test_the_progress_bar_fills_toward_e_zero_in_a_terminal(tmp_path, small_scenario_file):
    """In a terminal (a pseudo-terminal here) the bar says what its 100 % means, shows the
    simulated time and e, and says kernels may be compiling before the first step."""
    import fcntl
    import os
    import pty
    import re
    import struct
    import termios

    leader, follower = pty.openpty()
    # a terminal 120 columns wide (a new pseudo-terminal has none: tqdm would draw nothing)
    fcntl.ioctl(follower, termios.TIOCSWINSZ, struct.pack("HHHH", 40, 120, 0, 0))
    process = subprocess.Popen(
        [sys.executable, "-m", "sonarsim.cli", "run", str(small_scenario_file), "--out",
         str(tmp_path / "out")],
        stdin=follower, stdout=follower, stderr=follower, close_fds=True,
    )  # fmt: skip
    os.close(follower)
    chunks = []
    while True:
        try:
            chunk = os.read(leader, 4096)
        except OSError:  # the child closed the terminal
            break
        if not chunk:
            break
        chunks.append(chunk)
    os.close(leader)
    assert process.wait(timeout=300) == 3  # the small mission ends uncovered
    text = b"".join(chunks).decode("utf-8", "replace")
    assert "compiling kernels unless cached" in text
    assert "of the way to e = 0" in text
    shown = [float(v) for v in re.findall(r"e = (\d\.\d{4})", text)]
    assert shown and shown[-1] < shown[0]  # e falls as the bar fills
    assert re.search(r"t = \d+/\d+ s", text)


def test_an_interrupt_inside_an_extension_module_import_is_the_same_one_line(monkeypatch, capsys):
    """A Ctrl-C while a compiled module initialises reaches Python as ImportError("...")
    caused by the KeyboardInterrupt (seen with SciPy under load): exit 130, one line."""
    import builtins

    import sonarsim_launcher

    real_import = builtins.__import__

    def interrupted(name, *args, **kwargs):
        if name == "sonarsim.cli":
            try:
                raise KeyboardInterrupt
            except KeyboardInterrupt as interrupt:
                raise ImportError("initialization failed") from interrupt
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", interrupted)
    assert sonarsim_launcher.main(["run"]) == 130
    assert capsys.readouterr().err.strip() == sonarsim_launcher.INTERRUPTED
    monkeypatch.setattr(builtins, "__import__", real_import)

    def broken(name, *args, **kwargs):
        if name == "sonarsim.cli":
            raise ImportError("a real missing dependency")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", broken)
    with pytest.raises(ImportError, match="a real missing dependency"):
        sonarsim_launcher.main(["run"])


def test_list_names_every_shipped_scenario_and_run_takes_one_by_name(capsys, tmp_path):
    from sonarsim.cli import _scenario_file
    from sonarsim.scenario import SHIPPED

    assert main(["list"]) == 0
    lines = capsys.readouterr().out.splitlines()
    shipped = sorted(path.stem for path in SHIPPED.glob("*.toml"))
    assert [line.split()[0] for line in lines] == shipped
    kinds = {line.split()[0]: line.split()[1] for line in lines}
    assert kinds["paper"] == "line" and kinds["plane_seamount"] == "surface"
    assert _scenario_file("paper_efficient") == SHIPPED / "paper_efficient.toml"
    local = tmp_path / "paper_efficient"  # an existing path wins over a shipped name
    local.write_text('name = "mine"\n')
    assert _scenario_file(str(local)) == str(local)
    assert main(["run", "no_such_scenario", "--out", str(tmp_path / "o")]) == 2
    assert "cannot read scenario 'no_such_scenario'" in capsys.readouterr().err


def test_plot_draws_a_saved_runs_figures_again(tmp_path, small_scenario_file, capsys):
    """The figures drawn from the run file alone are the ones the run drew."""
    from matplotlib.image import imread

    out = tmp_path / "out"
    assert main(["run", str(small_scenario_file), "--out", str(out), "--no-progress"]) == 3
    capsys.readouterr()
    assert main(["plot", str(out / "mission.h5"), "--out", str(tmp_path / "again")]) == 0
    drawn = [line.split()[-1] for line in capsys.readouterr().out.splitlines()]
    assert len(drawn) == 6  # Figs. 3-7 and the summary (the comparison needs its second run)
    for path in drawn:
        name = path.rsplit("/", 1)[-1]
        np.testing.assert_array_equal(imread(path), imread(out / name))
    assert main(["plot", str(tmp_path / "nothing.h5")]) == 2
    assert "no such file" in capsys.readouterr().err


def test_output_into_a_closed_pipe_ends_quietly():
    done = subprocess.run(
        f"{sys.executable} -m sonarsim.cli keys | head -n 2", shell=True, capture_output=True,
        text=True, check=False,
    )  # fmt: skip
    assert done.stdout.count("\n") == 2
    assert done.stderr == "", done.stderr  # no BrokenPipeError traceback


@pytest.mark.parametrize(
    ("content", "fragment"),
    [
        ("[simulation]\nduration = inf\n", "simulation.duration = inf: not finite; must be"),
        ("[control]\nc_star = true\n", "control.c_star = true: must be a finite number > 0"),
        ("[control]\nnominal_gian = 0.1\n", "(did you mean control.nominal_gain?)"),
        ("[contrl]\nc_star = 1.0\n", "unknown key 'contrl' (did you mean control?)"),
        ('[imaging]\ndetector = "phases"\n', 'imaging.detector = "phases": must be one of'),
    ],
)
def test_messages_spell_values_as_toml_and_suggest_the_key_meant(
    content, fragment, tmp_path, capsys
):
    path = tmp_path / "typo.toml"
    path.write_text(content)
    assert main(["run", str(path), "--out", str(tmp_path / "o")]) == 2
    assert fragment in capsys.readouterr().err


def test_the_workflow_refuses_what_is_not_a_scenario_before_making_a_folder(tmp_path):
    with pytest.raises(sonarsim.SonarsimInputError, match="must be a Scenario or a Planar"):
        sonarsim.run("data/scenarios/paper.toml", tmp_path / "never")
    assert not (tmp_path / "never").exists()
