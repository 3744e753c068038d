"""The kernel tests once more as plain Python (NUMBA_DISABLE_JIT=1) and with bounds checks.

Each runs ``pytest -m kernel`` in a subprocess, since Numba reads these settings at import.
"""

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.parametrize("setting", ["NUMBA_DISABLE_JIT", "NUMBA_BOUNDSCHECK"])
def test_kernel_suite_under(setting, tmp_path):
    env = dict(os.environ, **{setting: "1"}, NUMBA_CACHE_DIR=str(tmp_path / "numba-cache"))
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "pytest",
            "-m",
            "kernel",
            "-q",
            "-p",
            "no:cacheprovider",
            str(ROOT / "tests"),
        ],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    assert " passed" in done.stdout
