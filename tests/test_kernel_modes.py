"""The kernel tests once more as plain Python (NUMBA_DISABLE_JIT=1) and with bounds checks.

Each runs ``pytest -m kernel`` in a subprocess, since Numba reads these settings at import;
tests/conftest.py starts both when the session is collected, so that they run beside the
rest of the suite, and these tests (run last) read their results.
"""

import pytest


@pytest.mark.parametrize("setting", ["NUMBA_DISABLE_JIT", "NUMBA_BOUNDSCHECK"])
def test_kernel_suite_under(setting, kernel_suite_run):
    code, output = kernel_suite_run(setting)
    assert code == 0, output[-6000:]
    assert " passed" in output
