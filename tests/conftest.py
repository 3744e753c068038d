import os
import signal
import subprocess
import sys
import tempfile
import time
import zlib
from pathlib import Path

import numba
import numpy as np
import pytest

import sonarsim

if os.environ.get("PYTEST_XDIST_WORKER"):
    # one Numba thread per worker: the workers are the parallelism (with each worker's
    # kernels on every core as well, two workers on two cores ran slower than one process)
    numba.set_num_threads(1)


@pytest.fixture
def rng(request):
    """A fresh generator per test, seeded from the test's name (reproducible, never zeros)."""
    seed = zlib.crc32(request.node.nodeid.encode())
    return np.random.default_rng(seed)


@pytest.fixture(scope="session")
def paper():
    return sonarsim.load_scenario()


SMALL_SCENARIO = """
name = "small"
[seabed]
n_points = 401
[fleet]
initial_positions = [-4.0, 3.0]
[simulation]
time_step = 0.05
duration = 20.0
snapshot_interval = 5.0
"""


@pytest.fixture
def small_scenario():
    """A short mission (400 steps on 401 points) for I/O and command-line tests."""
    return sonarsim.parse_scenario(SMALL_SCENARIO)


@pytest.fixture
def small_scenario_file(tmp_path):
    path = tmp_path / "small.toml"
    path.write_text(SMALL_SCENARIO)
    return path


@pytest.fixture(scope="session")
def right_slope():
    """Scatterers on the V's right slope only, 2 <= x <= 8 m."""
    return sonarsim.seabed.seabed_scatterers(
        (2.0, 8.0), lambda x: 2.5 * np.abs(x), spacing=1.5e-3, rng=np.random.default_rng(7)
    )


LONGEST_FILES = (
    "test_readme.py", "test_mission.py", "test_planar_scenario.py", "test_docs.py",
    "test_faults.py", "test_coverage_control.py", "test_planar_imaging.py", "test_sweep.py",
    "test_planar_sweep.py", "test_array_arguments.py", "test_cli.py", "test_planar_laws.py",
    "test_planar_certified_limit.py",
)  # fmt: skip
"""Test files that take a minute or more (a sorted run's durations), run first."""
KERNEL_MODE_SETTINGS = ("NUMBA_DISABLE_JIT", "NUMBA_BOUNDSCHECK")
"""The Numba settings the kernel tests run under once more (tests/test_kernel_modes.py
parametrizes its test by the same names)."""
_CHILD = "SONARSIM_KERNEL_MODE_CHILD"
_kernel_runs = {}  # setting -> its subprocess, in the process that started it
_RESULTS = {"folder": None}  # where every process of the session finds the results


def _results_folder(config):
    """One folder per test session, the same in every pytest-xdist worker (named by the run's
    testrunuid), or a fresh one without xdist."""
    run = getattr(config, "workerinput", {}).get("testrunuid")
    if run is None:
        return Path(tempfile.mkdtemp(prefix="sonarsim-kernel-modes-")), True
    folder = Path(tempfile.gettempdir()) / f"sonarsim-kernel-modes-{run}"
    try:
        folder.mkdir()  # atomic: the first worker to get here starts the subprocesses
    except FileExistsError:
        return folder, False
    return folder, True


def pytest_collection_modifyitems(session, config, items):
    """When the session holds tests/test_kernel_modes.py, start its two ``pytest -m kernel``
    subprocesses now, so that they run beside the rest of the suite, and put their tests last,
    where they only collect the results. Under pytest-xdist every worker collects; the first
    one starts the subprocesses and each writes its return code beside its log, where the
    worker that runs the tests reads them."""
    # the longest files first (pytest-xdist hands out whole files in this order, with
    # --no-loadscope-reorder in addopts: it would otherwise put the files of most tests first,
    # and the README's few long tests last); the order within a file kept
    rank = {name: i for i, name in enumerate(LONGEST_FILES)}
    items.sort(key=lambda item: rank.get(item.path.name, len(rank)))
    modes = [item for item in items if "test_kernel_modes.py::" in item.nodeid]
    if not modes or os.environ.get(_CHILD):
        return
    items[:] = [item for item in items if item not in modes] + modes
    folder, starter = _results_folder(config)
    _RESULTS["folder"] = folder
    if not starter:
        return
    root = Path(__file__).resolve().parent.parent
    for setting in KERNEL_MODE_SETTINGS:
        env = dict(os.environ, **{setting: "1", _CHILD: "1"})
        env.pop("PYTEST_XDIST_WORKER", None)
        env["NUMBA_CACHE_DIR"] = str(folder / f"{setting}-cache")
        env["NUMBA_NUM_THREADS"] = "1"  # beside the suite's own processes
        log = folder / f"{setting}.log"
        code = folder / f"{setting}.rc"
        suite = [sys.executable, "-m", "pytest", "-m", "kernel", "-q", "-p", "no:cacheprovider",
                 "-n", "0", str(root / "tests")]  # fmt: skip
        script = (
            "import subprocess, sys, os\n"
            f"with open({str(log)!r}, 'w') as log:\n"
            f"    rc = subprocess.call({suite!r}, stdout=log, stderr=subprocess.STDOUT)\n"
            f"open({str(code) + '.part'!r}, 'w').write(str(rc))\n"
            f"os.replace({str(code) + '.part'!r}, {str(code)!r})\n"
        )
        process = subprocess.Popen(
            [sys.executable, "-c", script], cwd=root, env=env, start_new_session=True
        )
        _kernel_runs[setting] = process


def pytest_sessionfinish(session, exitstatus):
    if hasattr(session.config, "workerinput"):
        return  # a worker leaves its subprocesses to the worker that reads them
    for process in _kernel_runs.values():
        if process.poll() is None:  # the session ended early: the suite and its wrapper go
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()


@pytest.fixture
def kernel_suite_run():
    """setting -> (its finished subprocess's return code, its output), waiting for it; the
    subprocess is started at collection (pytest_collection_modifyitems)."""

    def finished(setting):
        if setting not in KERNEL_MODE_SETTINGS or _RESULTS["folder"] is None:
            raise KeyError(f"{setting}: not one of KERNEL_MODE_SETTINGS started at collection")
        code = _RESULTS["folder"] / f"{setting}.rc"
        deadline = time.monotonic() + 1800
        while not code.exists():
            assert time.monotonic() < deadline, f"{setting}: the kernel suite did not finish"
            time.sleep(0.5)
        log = _RESULTS["folder"] / f"{setting}.log"
        return int(code.read_text()), log.read_text()

    return finished


def sweep_killed_after(spec, out, finished, least, timeout):
    """Start ``sonarsim sweep spec --out out --workers 2`` as a user would, SIGKILL its
    process group once ``finished(out)`` lists at least ``least`` run files, and return
    {file name: (inode, mtime)} of the run files left (the sweep must still be running)."""
    import signal

    process = subprocess.Popen(
        [sys.executable, "-m", "sonarsim.cli", "sweep", str(spec), "--out", str(out),
         "--workers", "2", "--no-progress"],
        start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )  # fmt: skip
    deadline = time.monotonic() + timeout
    while len(finished(out)) < least:
        assert process.poll() is None, "the sweep ended before it could be killed"
        assert time.monotonic() < deadline, "no run finished in time"
        time.sleep(0.1)
    os.killpg(process.pid, signal.SIGKILL)
    process.wait()
    time.sleep(0.5)
    return {p.name: (p.stat().st_ino, p.stat().st_mtime_ns) for p in finished(out)}
