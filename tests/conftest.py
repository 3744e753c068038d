import zlib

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
