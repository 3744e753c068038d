"""The public face of every package: each name listed resolves, and every public function,
class, method and property has type hints on its signature and a numpydoc docstring whose
sections match it (every parameter documented once, one name per entry, each with a type and
a description; a Returns section wherever something is returned).

Public means: listed in the ``__all__`` of a package's face (sonarsim, its subpackages,
dyncov, dyncov.laws, dyncov.dose), and the public methods and properties of those classes.
The kernels (``_kernels``) are not public and stay unannotated."""

import dataclasses
import importlib
import inspect
import pkgutil

import pytest
from numpydoc.docscrape import NumpyDocString

import dyncov
import sonarsim

SKIPPED_PARAMETERS = {"self", "cls"}


def faces():
    """Every package of sonarsim and dyncov but the kernels, by name."""
    names = []
    for package in (sonarsim, dyncov):
        names.append(package.__name__)
        for info in pkgutil.walk_packages(package.__path__, package.__name__ + "."):
            if info.ispkg and "._kernels" not in info.name:
                names.append(info.name)
    return names


def public_objects():
    """(dotted name, object) of every public function and class, each once."""
    found = {}
    for face in faces():
        module = importlib.import_module(face)
        for name in module.__all__:
            obj = getattr(module, name)
            if inspect.ismodule(obj) or not (inspect.isfunction(obj) or inspect.isclass(obj)):
                continue
            found.setdefault(f"{obj.__module__}.{obj.__qualname__}", obj)
    return sorted(found.items())


def members(cls):
    """(name, function or property) of a class's own public methods and properties."""
    for name, member in vars(cls).items():
        if name.startswith("_"):
            continue
        if isinstance(member, (staticmethod, classmethod)):
            member = member.__func__
        if inspect.isfunction(member) or isinstance(member, property):
            yield name, member


def callables():
    """(dotted name, function, is_method) of every public function and method."""
    out = []
    for dotted, obj in public_objects():
        if inspect.isclass(obj):
            for name, member in members(obj):
                if inspect.isfunction(member):
                    out.append((f"{dotted}.{name}", member, True))
        else:
            out.append((dotted, obj, False))
    return out


def test_every_face_lists_what_it_holds():
    for face in faces():
        module = importlib.import_module(face)
        assert module.__all__, f"{face} lists nothing"
        assert sorted(dir(module)) == sorted(module.__all__), face
        for name in module.__all__:
            assert getattr(module, name) is not None, f"{face}.{name}"


def test_the_scan_sees_the_whole_api():
    names = [dotted for dotted, _ in public_objects()]
    assert len(names) > 100  # 160-odd classes and functions today: a scan that finds few is broken
    assert "sonarsim.missions.run.run_mission" in names
    assert "dyncov.fleet.simulate_coverage" in names


def parameters_of(function):
    return [
        p
        for name, p in inspect.signature(function).parameters.items()
        if name not in SKIPPED_PARAMETERS
    ]


def stable_id(value):
    """A test id that is the same in every process (pytest-xdist workers compare them): the
    dotted name and flags as they are, an object by its qualified name, not its address."""
    if isinstance(value, (str, bool)):
        return str(value)
    return getattr(value, "__qualname__", type(value).__name__)


@pytest.mark.parametrize(("dotted", "function", "method"), callables(), ids=stable_id)
def test_public_signatures_have_type_hints(dotted, function, method):
    missing = [p.name for p in parameters_of(function) if p.annotation is inspect.Parameter.empty]
    assert not missing, f"{dotted}: parameters without a type hint: {missing}"
    if function.__name__ != "__init__":
        assert "return" in function.__annotations__, f"{dotted}: no return type hint"


def entries(doc, *sections):
    return [entry for section in sections for entry in doc[section]]


def check_entries(dotted, doc, names, sections, extra=()):
    """The documented entries of ``sections`` are exactly ``names``, one name each, typed
    and described; entries of the ``extra`` sections (a class's Attributes) may also name
    attributes that are not constructor arguments."""
    documented = entries(doc, *sections, *extra)
    optional = {entry.name for entry in entries(doc, *extra)}
    problems = []
    for entry in documented:
        if "," in entry.name:
            problems.append(f"{entry.name!r}: one name per entry")
        if not entry.type:
            problems.append(f"{entry.name!r}: no type")
        if not "".join(entry.desc).strip():
            problems.append(f"{entry.name!r}: no description")
    seen = [entry.name.lstrip("*") for entry in documented]
    missing = [name for name in names if name not in seen]
    unknown = [name for name in seen if name not in names and name not in optional]
    if missing:
        problems.append(f"not documented: {missing}")
    if unknown:
        problems.append(f"documented but not in the signature: {unknown}")
    if len(seen) != len(set(seen)):
        problems.append("a name is documented twice")
    assert not problems, f"{dotted}: " + "; ".join(problems)


def docstring(dotted, obj):
    text = inspect.getdoc(obj)
    assert text and text.strip(), f"{dotted}: no docstring"
    doc = NumpyDocString(text)
    assert "".join(doc["Summary"]).strip(), f"{dotted}: no summary line"
    return doc


def returns_something(function):
    annotation = function.__annotations__.get("return", inspect.Parameter.empty)
    return annotation not in (None, "None", inspect.Parameter.empty)


@pytest.mark.parametrize(("dotted", "obj"), public_objects(), ids=stable_id)
def test_public_docstrings_follow_numpydoc(dotted, obj):
    doc = docstring(dotted, obj)
    if inspect.isclass(obj):
        init = obj.__init__
        if init is not object.__init__ and not issubclass(obj, BaseException):
            names = [
                p.name
                for p in parameters_of(init)
                if p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)
            ]
            if dataclasses.is_dataclass(obj):
                names = [f.name for f in dataclasses.fields(obj) if f.init]
            check_entries(
                dotted, doc, names, ("Parameters", "Other Parameters"), extra=("Attributes",)
            )
        for name, member in members(obj):
            target = member.fget if isinstance(member, property) else member
            member_doc = docstring(f"{dotted}.{name}", target)
            if isinstance(member, property):
                continue
            names = [
                p.name
                for p in parameters_of(member)
                if p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)
            ]
            check_entries(f"{dotted}.{name}", member_doc, names, ("Parameters", "Other Parameters"))
            if returns_something(member):
                assert member_doc["Returns"] or member_doc["Yields"], f"{dotted}.{name}: no Returns"
    else:
        names = [
            p.name for p in parameters_of(obj) if p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)
        ]
        check_entries(dotted, doc, names, ("Parameters", "Other Parameters"))
        if returns_something(obj):
            assert doc["Returns"] or doc["Yields"], f"{dotted}: no Returns section"
