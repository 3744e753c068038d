"""The GPU delay-and-sum: its CUDA kernel run by numba's CUDA simulator (CI has no GPU), and
the clear error where no GPU is present."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import sonarsim
from sonarsim.errors import SonarsimInputError

ROOT = Path(__file__).resolve().parent.parent

SIMULATED = """
import numpy as np, sys
from sonarsim.acoustics.beamforming import delay_and_sum
seed = int(sys.argv[1])
rng = np.random.default_rng(seed)
signals = rng.normal(size=(6, 150))
element_x = (np.arange(6) - 2.5) * 1.5e-3
angles = rng.uniform(-1.2, 1.2, 3)
weights = rng.uniform(0.5, 1.5, 6)
common = dict(sample_rate=5e6, element_x=element_x, angles=angles, sound_speed=1500.0,
              weights=weights)
gpu = delay_and_sum(signals, device="gpu", **common)
cpu = delay_and_sum(signals, interpolation="lagrange", **common)
assert gpu.shape == cpu.shape and np.abs(cpu).max() > 0
np.testing.assert_allclose(gpu, cpu, rtol=1e-12, atol=1e-12 * np.abs(cpu).max())
print("ok", np.abs(gpu - cpu).max())
"""


def test_cuda_kernel_matches_the_cpu_lagrange_kernel_in_the_simulator(rng, tmp_path):
    env = dict(os.environ, NUMBA_ENABLE_CUDASIM="1", NUMBA_CACHE_DIR=str(tmp_path / "numba-cache"))
    done = subprocess.run(
        [sys.executable, "-c", SIMULATED, str(int(rng.integers(1 << 30)))],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        check=False,
        timeout=600,
    )
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-3000:]
    assert done.stdout.startswith("ok")


@pytest.mark.skipif(
    sonarsim.acoustics.gpu_status().startswith("available"), reason="a GPU is present here"
)
def test_gpu_request_without_a_gpu_is_a_clear_error(rng):
    assert sonarsim.acoustics.gpu_status().startswith("not available")
    with pytest.raises(SonarsimInputError, match="device='gpu'"):
        sonarsim.acoustics.delay_and_sum(
            rng.normal(size=(4, 50)),
            sample_rate=5e6,
            element_x=np.arange(4) * 1.5e-3,
            angles=[0.1],
            sound_speed=1500.0,
            device="gpu",
        )


def test_gpu_path_refuses_near_field_focus(rng):
    with pytest.raises(SonarsimInputError, match="plane waves only"):
        sonarsim.acoustics.delay_and_sum(
            rng.normal(size=(4, 50)),
            sample_rate=5e6,
            element_x=np.arange(4) * 1.5e-3,
            angles=[0.1],
            sound_speed=1500.0,
            device="gpu",
            focus="near",
        )
