"""The house's one direction: the layer contract of pyproject.toml ([tool.importlinter]) holds,
an upward import (at module level or inside a function) breaks it, and the only imports deferred
into functions are third-party packages deferred for their import cost, named as such."""

import ast
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("sonarsim", "dyncov")
LINT = shutil.which("lint-imports") or str(Path(sys.executable).parent / "lint-imports")
DEFERRED_INTERNAL = {"sonarsim._kernels.das_cuda"}
"""Internal modules that may be imported inside a function: the CUDA kernel, which compiles
for numba.cuda when imported (deferred with numba.cuda itself)."""


def lint(root):
    return subprocess.run(
        [LINT, "--no-cache"],
        cwd=root,
        capture_output=True,
        text=True,
        env=dict(os.environ, PYTHONPATH=str(root)),
        check=False,
    )


def test_the_layer_contract_holds():
    done = lint(ROOT)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-2000:]
    assert "0 broken" in done.stdout


@pytest.mark.parametrize(
    ("module", "line"),
    [
        # a kernel-level module reaching up to the workflow, at module level
        ("sonarsim/acoustics/array.py", "import sonarsim.workflow\n"),
        # a law reaching up to the fleet loop inside a function (a hidden circle)
        ("dyncov/laws/lanes.py", "def _hidden():\n    from dyncov.fleet import run_fleet\n"),
        # dyncov reaching into sonarsim
        ("dyncov/coverage.py", "def _peek():\n    import sonarsim.scenario\n"),
    ],
)
def test_an_upward_import_breaks_the_contract(tmp_path, module, line):
    for package in PACKAGES:
        shutil.copytree(
            ROOT / package, tmp_path / package, ignore=shutil.ignore_patterns("__pycache__")
        )
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    target = tmp_path / module
    target.write_text(target.read_text() + "\n\n" + line)
    done = lint(tmp_path)
    assert done.returncode != 0, done.stdout[-2000:]
    assert "BROKEN" in done.stdout
    importer = module.removesuffix(".py").replace("/", ".")
    assert importer in done.stdout  # the report names the import that broke it


def function_level_imports():
    """(path, line number, imported module, the line's text) of every import inside a
    function of the packages."""
    found = []
    for package in PACKAGES:
        for path in sorted((ROOT / package).rglob("*.py")):
            text = path.read_text(encoding="utf-8")
            lines = text.splitlines()
            for node in ast.walk(ast.parse(text)):
                if not isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                    continue
                for inner in ast.walk(node):
                    if isinstance(inner, ast.Import):
                        names = [alias.name for alias in inner.names]
                    elif isinstance(inner, ast.ImportFrom):
                        names = [inner.module]
                    else:
                        continue
                    for name in names:
                        found.append((path, inner.lineno, name, lines[inner.lineno - 1]))
    return found


def test_only_costly_third_party_imports_are_deferred_and_each_says_so():
    imports = function_level_imports()
    assert imports, "the scan found no function-level import at all: it is not looking"
    for path, lineno, name, text in imports:
        where = f"{path.relative_to(ROOT)}:{lineno}"
        internal = name.split(".")[0] in PACKAGES
        assert not internal or name in DEFERRED_INTERNAL, f"{where}: {name} deferred"
        comment = text + " " + (path.read_text().splitlines()[lineno - 2])
        assert "deferred" in comment, f"{where}: a deferred import must say why ({text.strip()})"
