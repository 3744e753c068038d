import os
import subprocess
import sys
import tempfile
import zlib
from pathlib import Path

import numpy as np
import pytest

import sonarsim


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


KERNEL_MODE_SETTINGS = ("NUMBA_DISABLE_JIT", "NUMBA_BOUNDSCHECK")
"""The Numba settings the kernel tests run under once more (tests/test_kernel_modes.py
parametrizes its test by the same names)."""
_CHILD = "SONARSIM_KERNEL_MODE_CHILD"
_kernel_runs = {}


def pytest_collection_modifyitems(session, config, items):
    """When the session holds tests/test_kernel_modes.py, start its two ``pytest -m kernel``
    subprocesses now, so that they run beside the rest of the suite (most of it keeps one
    of two cores busy), and put their tests last, where they only collect the results."""
    modes = [item for item in items if "test_kernel_modes.py::" in item.nodeid]
    if not modes or os.environ.get(_CHILD):
        return
    items[:] = [item for item in items if item not in modes] + modes
    root = Path(__file__).resolve().parent.parent
    folder = Path(tempfile.mkdtemp(prefix="sonarsim-kernel-modes-"))
    for setting in KERNEL_MODE_SETTINGS:
        env = dict(os.environ, **{setting: "1", _CHILD: "1"})
        env["NUMBA_CACHE_DIR"] = str(folder / f"{setting}-cache")
        log = open(folder / f"{setting}.log", "w+")  # noqa: SIM115 (read by the test)
        process = subprocess.Popen(
            [sys.executable, "-m", "pytest", "-m", "kernel", "-q", "-p", "no:cacheprovider",
             str(root / "tests")],
            cwd=root, env=env, stdout=log, stderr=subprocess.STDOUT,
        )  # fmt: skip
        _kernel_runs[setting] = (process, log)


def pytest_sessionfinish(session, exitstatus):
    for process, log in _kernel_runs.values():
        if process.poll() is None:
            process.kill()
            process.wait()
        log.close()


@pytest.fixture
def kernel_suite_run():
    """setting -> (its finished subprocess's return code, its output), waiting for it; the
    subprocess is started at collection (pytest_collection_modifyitems)."""

    def finished(setting):
        if setting not in _kernel_runs:
            raise KeyError(f"{setting}: not one of KERNEL_MODE_SETTINGS started at collection")
        process, log = _kernel_runs[setting]
        code = process.wait()
        log.seek(0)
        return code, log.read()

    return finished
