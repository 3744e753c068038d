"""Every ```python block of README.md runs as written, in order, after the main command."""

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"

pytestmark = pytest.mark.slow


def python_blocks():
    return re.findall(r"^```python\n(.*?)^```", README.read_text(), flags=re.S | re.M)


def main_command_run():
    """The README's main command after its install step, as a user runs it."""
    text = README.read_text()
    command = re.search(r"<!-- main-command -->\n```bash\n(.*?)\n```", text, flags=re.S).group(1)
    return command.split("&&")[-1].split()


def test_readme_has_python_blocks_and_one_main_command():
    assert len(python_blocks()) >= 3
    assert main_command_run()[:2] == ["sonarsim", "run"]


def run_in(folder, *command):
    done = subprocess.run(
        [sys.executable, *command],
        cwd=folder,
        capture_output=True,
        text=True,
        check=False,
        env=dict(os.environ, MPLBACKEND="Agg"),
    )
    assert done.returncode == 0, done.stderr[-3000:]


def test_every_python_block_runs_in_order_after_the_main_command(tmp_path):
    (tmp_path / "data").symlink_to(ROOT / "data")
    run_in(tmp_path, "-m", "sonarsim.cli", "run", *main_command_run()[2:], "--no-progress")
    (tmp_path / "readme_blocks.py").write_text("\n\n".join(python_blocks()))
    run_in(tmp_path, "readme_blocks.py")
