"""Sphinx configuration of the sonarsim documentation (MyST pages, numpydoc docstrings, an
autosummary reference of every package's face).

Built by the tests (tests/test_docs.py) with warnings as errors:

    python -m sphinx -W -b html docs out/docs
"""

import importlib
import pkgutil
from pathlib import Path

import dyncov
import sonarsim

project = "sonarsim"
author = "the sonarsim team"
copyright = "2026, the sonarsim team"  # noqa: A001 (Sphinx's name)
release = sonarsim.__version__

extensions = [
    "myst_parser",
    "numpydoc",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
]
source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
root_doc = "index"
exclude_patterns = ["_build", "planar/*.jsonl"]
myst_enable_extensions = ["dollarmath", "colon_fence"]
myst_heading_anchors = 3
autosummary_generate = True
autosummary_ignore_module_all = False
autodoc_typehints = "none"  # the numpydoc sections carry the types
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
html_theme = "furo"
html_title = f"sonarsim {release}"
html_static_path = []

HERE = Path(__file__).parent
API = HERE / "api"


def faces():
    """Every package of sonarsim and dyncov but the kernels: the faces of the reference."""
    names = []
    for package in (sonarsim, dyncov):
        names.append(package.__name__)
        for info in pkgutil.walk_packages(package.__path__, package.__name__ + "."):
            if info.ispkg and "._kernels" not in info.name:
                names.append(info.name)
    return names


def write_reference():
    """docs/api/<face>.rst for every face, from its __all__ (generated at each build: a name
    added to a face is in the reference without editing a page). Each object gets its page
    under the deepest face that lists it; shallower faces link to it."""
    API.mkdir(exist_ok=True)
    order = sorted(faces(), key=lambda face: -face.count("."))  # subpackages first
    documented = set()
    for face in order:
        module = importlib.import_module(face)
        names = [n for n in module.__all__ if not n.startswith("_")]
        submodules = [n for n in names if _is_module(getattr(module, n))]
        fresh, elsewhere = [], []
        for name in sorted(set(names) - set(submodules)):
            key = id(getattr(module, name))
            (elsewhere if key in documented else fresh).append(name)
            documented.add(key)
        title = f"``{face}``"
        lines = [title, "=" * len(title), "", f".. automodule:: {face}", "   :no-members:", ""]
        if submodules:
            lines += ["Its parts: " + ", ".join(f"``{face}.{n}``" for n in submodules), ""]
        lines += [f".. currentmodule:: {face}", ""]
        for group, toctree in ((fresh, True), (elsewhere, False)):
            if group:
                lines += [".. autosummary::", "   :nosignatures:"]
                lines += ["   :toctree: generated"] if toctree else []
                lines += [""] + [f"   {name}" for name in group] + [""]
        (API / f"{face}.rst").write_text("\n".join(lines), encoding="utf-8")
    index = [
        "API reference",
        "=============",
        "",
        "Every package's face: the names it lists, with their numpydoc docstrings.",
        "",
        ".. toctree::",
        "   :maxdepth: 1",
        "",
    ]
    index += [f"   {face}" for face in faces()]
    (API / "index.rst").write_text("\n".join(index) + "\n", encoding="utf-8")


def _is_module(obj):
    return type(obj).__name__ == "module" or hasattr(obj, "__path__")


write_reference()
