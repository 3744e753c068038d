"""The documentation site builds with no warning, and every ```python block of every page runs
as written (the blocks of one page in order, in a fresh folder beside the shipped data)."""

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
PAGES = sorted(DOCS.glob("*.md"))

pytestmark = pytest.mark.slow


def python_blocks(page):
    return re.findall(r"^```python\n(.*?)^```", page.read_text(encoding="utf-8"), flags=re.S | re.M)


def test_the_site_builds_without_a_warning(tmp_path):
    done = subprocess.run(
        [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html",
         str(DOCS), str(tmp_path / "html")],
        capture_output=True, text=True, check=False, cwd=ROOT,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr[-4000:]
    built = {path.name for path in (tmp_path / "html").glob("*.html")}
    assert {f"{page.stem}.html" for page in PAGES} <= built
    reference = (tmp_path / "html" / "api" / "generated").glob("*.html")
    assert sum(1 for _ in reference) > 100  # a page per public class and function


def test_the_pages_hold_code_and_every_page_is_in_the_site():
    assert sum(len(python_blocks(page)) for page in PAGES) >= 8
    index = (DOCS / "index.md").read_text(encoding="utf-8")
    for page in PAGES:
        assert page.stem == "index" or page.stem in index, f"{page.name} is not in the toctree"


@pytest.mark.parametrize("page", [p for p in PAGES if python_blocks(p)], ids=lambda p: p.name)
def test_every_code_block_of_a_page_runs(tmp_path, page):
    (tmp_path / "data").symlink_to(ROOT / "data")
    script = tmp_path / f"{page.stem}_blocks.py"
    script.write_text("\n\n".join(python_blocks(page)), encoding="utf-8")
    done = subprocess.run(
        [sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True,
        check=False, env=dict(os.environ, MPLBACKEND="Agg"),
    )  # fmt: skip
    assert done.returncode == 0, done.stderr[-3000:]
