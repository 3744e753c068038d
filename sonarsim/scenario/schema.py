"""The scenario schema: every key declared once, with its default, unit, rule and meaning.

A scenario table is a frozen dataclass whose fields are made with :func:`key`. The field's
metadata is the key's whole definition: the loader validates a value with it
(:func:`validate_table`) and the reference of scenario keys is written from it
(:func:`reference_markdown`, shipped as docs/scenario_keys.md and printed by
``sonarsim keys``), so the documentation and the checks cannot disagree.

Kinds of value: ``real`` (a finite number, bounds optional), ``integer`` (bounds required),
``choice`` (one of a list of strings), ``boolean``, ``text``, and ``custom`` (a list whose
check lives in code; its rule is stated in words). A bound may be a number or a
:class:`Bound`: a rule that depends on keys validated earlier (``> imaging.min_range``).
"""

from __future__ import annotations

import dataclasses
import difflib
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np

from dyncov.laws.table import LAW_TABLE, laws_for
from sonarsim.checks import is_integer, is_real
from sonarsim.errors import ScenarioError


@dataclass(frozen=True)
class Bound:
    """A bound computed from keys validated before this one.

    Parameters
    ----------
    text : str
        The bound as the reference and the error message say it.
    value : callable
        Dict of validated values (by dotted key) -> float, the bound in the key's unit.
    """

    text: str
    value: object


def key(default: object, *, kind: str, doc: str, unit: str = "",
        low: float | Bound | None = None, high: float | Bound | None = None,
        low_open: bool = False, choices: tuple[str, ...] | None = None,
        type_text: str | None = None, rule: str | None = None,
        default_text: str | None = None, compare: bool = True) -> dataclasses.Field:  # fmt: skip
    """A dataclass field that is a scenario key.

    Parameters
    ----------
    default : object
        The value when the key is absent.
    kind : str
        "real", "integer", "choice", "boolean", "text" or "custom".
    doc : str
        What the key means.
    unit : str
        The SI unit ("" for a pure number).
    low : float or Bound or None
        Inclusive lower bound, in the key's unit (``low_open``: low is exclusive).
    high : float or Bound or None
        Inclusive upper bound, in the key's unit.
    low_open : bool
        ``low`` is exclusive.
    choices : tuple of str or None
        The values of a "choice" key.
    type_text : str or None
        Overrides the words the reference prints for the type.
    rule : str or None
        Overrides the words the reference (and the error message) prints for the rule.
    default_text : str or None
        Overrides the words the reference prints for the default.
    compare : bool
        False for a key that only records where a value came from.

    Returns
    -------
    dataclasses.Field
        The field, its metadata the key's whole definition.
    """
    metadata = dict(
        kind=kind, doc=doc, unit=unit, low=low, high=high, low_open=low_open, choices=choices,
        type_text=type_text, rule=rule, default_text=default_text,
    )  # fmt: skip
    return dataclasses.field(default=default, metadata=metadata, compare=compare)


def law_docs(kind: str) -> str:
    """The meaning of ``[control] law`` for scenarios of ``kind`` ("line" or "plane"): each
    law's name and summary, from dyncov's table of laws.

    Parameters
    ----------
    kind : str
        "line" or "plane".

    Returns
    -------
    str
        "name: summary" of each law of that kind, joined by "; ".
    """
    return "; ".join(f"{name}: {LAW_TABLE[name].summary}" for name in laws_for(kind))


def field_default(config_class: type, name: str) -> object:
    """The default of field ``name`` of a dataclass (a scenario table or a library class).

    Parameters
    ----------
    config_class : type
        A dataclass.
    name : str
        One of its fields.

    Returns
    -------
    object
        The field's default.
    """
    return config_class.__dataclass_fields__[name].default


def real_rule(
    *, low: float | None = None, high: float | None = None, low_open: bool = False
) -> dict:
    """The metadata of an unnamed real value (a list item) for :func:`check_value`.

    Parameters
    ----------
    low : float or None
        Inclusive lower bound (``low_open``: exclusive); None for none.
    high : float or None
        Inclusive upper bound; None for none.
    low_open : bool
        ``low`` is exclusive.

    Returns
    -------
    dict
        The metadata, as :func:`key` stores it for a "real" key.
    """
    return dict(kind="real", low=low, high=high, low_open=low_open, rule=None)


def _choices(meta):
    return tuple(meta["choices"])


def _bound_text(bound):
    if isinstance(bound, Bound):
        return bound.text
    if float(bound).is_integer() and abs(bound) < 1e15:
        return f"{int(bound):,}"
    return f"{bound:g}"


def rule_text(meta: Mapping) -> str:
    """The rule of a key in words (what its error message says).

    Parameters
    ----------
    meta : mapping
        The key's metadata (from :func:`key` or :func:`real_rule`).

    Returns
    -------
    str
        The rule, e.g. "a finite number > 0".
    """
    if meta["rule"] is not None:
        return meta["rule"]
    kind = meta["kind"]
    if kind == "choice":
        return f"one of {', '.join(_choices(meta))}"
    if kind == "boolean":
        return "true or false"
    bounds = []
    if meta["low"] is not None:
        bounds.append(f"{'>' if meta['low_open'] else '>='} {_bound_text(meta['low'])}")
    if meta["high"] is not None:
        bounds.append(f"<= {_bound_text(meta['high'])}")
    if kind == "integer":
        return f"an integer {' and '.join(bounds)}"
    return "a finite number" + (f" {' and '.join(bounds)}" if bounds else "")


def _resolve(bound, known):
    return bound.value(known) if isinstance(bound, Bound) else bound


def check_value(dotted: str, value: object, meta: Mapping, known: Mapping) -> object:
    """``value`` of key ``dotted`` converted to its type, or ScenarioError naming the key.

    Parameters
    ----------
    dotted : str
        The key's name, "table.key".
    value : object
        The value as read from TOML.
    meta : mapping
        The key's metadata (from :func:`key` or :func:`real_rule`); not a "custom" key.
    known : mapping
        Dotted key -> validated value of every key checked so far (for Bound bounds).

    Returns
    -------
    object
        The value as a float ("real"), int ("integer"), bool ("boolean") or as given.

    Raises
    ------
    ScenarioError
        The value breaks the key's rule.
    TypeError
        A "custom" key (its table's own code checks it).
    """
    kind = meta["kind"]
    if kind == "choice":
        ok = isinstance(value, str) and value in _choices(meta)
    elif kind == "boolean":
        ok = isinstance(value, (bool, np.bool_))
    elif kind == "text":
        ok = isinstance(value, str) and bool(value.strip())
    elif kind in ("real", "integer"):
        try:
            ok = is_real(value) and math.isfinite(value)
        except OverflowError:  # an integer too large for a float
            ok = False
        if kind == "integer":
            ok = ok and is_integer(value)
        low, high = _resolve(meta["low"], known), _resolve(meta["high"], known)
        if ok and low is not None:
            ok = value > low if meta["low_open"] else value >= low
        if ok and high is not None:
            ok = value <= high
    else:
        raise TypeError(f"{dotted}: a custom key is checked by its table's own code")
    if not ok:
        reason = ""
        if kind in ("real", "integer") and is_real(value) and not math.isfinite(value):
            reason = "not finite; "
        raise ScenarioError(f"{dotted} = {toml_text(value)}: {reason}must be {rule_text(meta)}")
    if kind == "real":
        return float(value)
    if kind == "integer":
        return int(value)
    if kind == "boolean":
        return bool(value)
    return value


def toml_text(value: object) -> str:
    """``value`` as TOML spells it: true/false, "text", inf, nan, [a, b] (for the scenario's
    TOML text and for messages).

    Parameters
    ----------
    value : object
        A value read from a scenario's TOML.

    Returns
    -------
    str
        Its TOML spelling (Python's repr for anything TOML has no word for).
    """
    if isinstance(value, np.generic):  # NumPy scalars are written as the Python number
        value = value.item()
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, float) and not math.isfinite(value):
        return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_text(v) for v in value) + "]"
    return repr(value)


def _did_you_mean(name, candidates, table=None):
    """ "; did you mean 'x'?" for the candidate closest to a misspelt ``name``, or ""."""
    likely = difflib.get_close_matches(name, candidates, n=1, cutoff=0.6)
    if not likely:
        return ""
    return f" (did you mean {table + '.' if table else ''}{likely[0]}?)"


def split_tables(
    raw: dict,
    tables: Mapping[str, type],
    default_name: str,
    *,
    what: str,
    accepts: Callable[[str], str],
    section_hook: Callable[[str, dict], dict] | None = None,
) -> tuple[str, dict[str, dict]]:
    """The scenario's name and its raw tables (dicts) from TOML ``raw``, refusing unknown
    tables and keys with a message naming them.

    Parameters
    ----------
    raw : dict
        The parsed TOML.
    tables : mapping
        Table name -> config dataclass.
    default_name : str
        The name when the file gives none.
    what : str
        The kind of file in the messages ("a scenario", "a planar scenario").
    accepts : callable
        ``accepts(table) -> str``: how a message names a table ("[seabed]").
    section_hook : callable or None
        ``section_hook(table, section) -> section``, applied to each table before its keys
        are checked (e.g. to read or refuse renamed keys); None for none.

    Returns
    -------
    tuple of (str, dict)
        The name, and table name -> dict of its raw values.

    Raises
    ------
    ScenarioError
        An unknown table or key, a name that is not a non-empty string, or a table that is
        not a table.
    """
    unknown = sorted(set(raw) - set(tables) - {"name"})
    if unknown:
        raise ScenarioError(
            f"unknown key {unknown[0]!r}{_did_you_mean(unknown[0], [*tables, 'name'])}: "
            f"{what} has the tables {', '.join(tables)} and an optional name"
        )
    name = raw.get("name", default_name)
    if not isinstance(name, str) or not name.strip():
        raise ScenarioError(f"name = {name!r}: must be a non-empty string")
    sections = {}
    for table, config in tables.items():
        section = raw.get(table, {})
        if not isinstance(section, dict):
            raise ScenarioError(f"{table} = {section!r}: must be a table [{table}]")
        if section_hook is not None:
            section = section_hook(table, section)
        allowed = [f.name for f in dataclasses.fields(config)]
        extra = sorted(set(section) - set(allowed))
        if extra:
            raise ScenarioError(
                f"unknown key {table}.{extra[0]}{_did_you_mean(extra[0], allowed, table)}: "
                f"{accepts(table)} accepts {', '.join(allowed)}"
            )
        sections[table] = section
    return name, sections


def validate_table(
    table: str,
    config_class: type,
    raw: Mapping,
    known: dict,
    custom: Mapping[str, Callable[[str, object, dict], object]] | None = None,
) -> object:
    """Validate one scenario table into ``config_class``.

    Parameters
    ----------
    table : str
        The table's name ("seabed", ...).
    config_class : type
        The table's dataclass (fields made with :func:`key`).
    raw : mapping
        The table as read from TOML.
    known : dict
        Dotted key -> validated value of every key checked so far; updated.
    custom : mapping or None
        Field name -> ``callable(dotted, value, known)`` for the ``custom`` keys, and for
        keys whose value is decided by other keys (called with the raw value or None).

    Returns
    -------
    object
        An instance of ``config_class`` holding the validated values.

    Raises
    ------
    ScenarioError
        A value breaks its key's rule.
    """
    custom = custom or {}
    for field in dataclasses.fields(config_class):
        dotted = f"{table}.{field.name}"
        value = raw.get(field.name, field.default)
        if field.name in custom:
            value = custom[field.name](dotted, raw.get(field.name), known)
        elif value is not None:
            value = check_value(dotted, value, field.metadata, known)
        known[dotted] = value
    # a check may settle an earlier key too (a profile file gives seabed.points)
    return config_class(
        **{f.name: known[f"{table}.{f.name}"] for f in dataclasses.fields(config_class)}
    )


def _type_text(meta):
    if meta["type_text"] is not None:
        return meta["type_text"]
    return {"real": "number", "integer": "integer", "choice": "string", "boolean": "boolean",
            "text": "string"}[meta["kind"]]  # fmt: skip


def _default_text(field):
    meta = field.metadata
    if meta["default_text"] is not None:
        return meta["default_text"]
    value = field.default
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, tuple):
        return "[" + ", ".join(f"{v:g}" for v in value) + "]" if value else "[]"
    if value is None:
        return "none"
    return f"{value:g}"


def reference_rows(tables: Mapping[str, type]) -> list[tuple[str, str, str, str, str, str]]:
    """One row per scenario key: (table.key, type, unit, default, rule, meaning).

    Parameters
    ----------
    tables : mapping
        Table name -> config dataclass.

    Returns
    -------
    list of tuple of str
        (table.key, type, unit, default, rule, meaning) of every key, table by table.
    """
    rows = []
    for table, config_class in tables.items():
        for field in dataclasses.fields(config_class):
            meta = field.metadata
            rows.append((
                f"{table}.{field.name}", _type_text(meta), meta["unit"] or "–",
                _default_text(field), rule_text(meta), meta["doc"],
            ))  # fmt: skip
    return rows


def _table_sections(tables, table_docs, title):
    lines = []
    rows = reference_rows(tables)
    for table in tables:
        lines += [f"## {title(table)}", "", table_docs[table], ""]
        lines += [
            "| key | type | unit | default | rule | meaning |",
            "| --- | --- | --- | --- | --- | --- |",
        ]
        for row in rows:
            if row[0].startswith(table + "."):
                name = row[0].partition(".")[2]
                cells = [f"`{name}`", *row[1:]]
                lines.append("| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |")
        lines.append("")
    return lines


def reference_markdown(
    tables: Mapping[str, type],
    table_docs: Mapping[str, str],
    planar_tables: Mapping[str, type],
    planar_docs: Mapping[str, str],
) -> str:
    """The reference of every scenario key, as Markdown (docs/scenario_keys.md): the line
    scenarios' ``tables``, then the planar ones' (seabed.kind = "surface").

    Parameters
    ----------
    tables : mapping
        The line scenarios' table name -> config dataclass.
    table_docs : mapping
        Table name -> the table's description, printed above its keys.
    planar_tables : mapping
        The planar scenarios' table name -> config dataclass.
    planar_docs : mapping
        Planar table name -> the table's description.

    Returns
    -------
    str
        The Markdown.
    """
    lines = [
        "# Scenario keys",
        "",
        "Generated from the scenario tables in `sonarsim/scenario/line_tables.py`,",
        "`sonarsim/scenario/imaging_table.py` and `sonarsim/scenario/plane_tables.py` by",
        "`sonarsim keys --markdown`; a test checks that this file is in sync with the code.",
        "Every key is optional: an absent key takes its default (the paper's value, or this",
        "project's choice where the paper is silent: see docs/model.md). A bad value stops the run",
        "with one line naming the key, the value and this rule.",
        "",
        "## Top level",
        "",
        "| key | type | unit | default | rule | meaning |",
        "| --- | --- | --- | --- | --- | --- |",
        "| `name` | string | – | the file's name without .toml | a non-empty string | the "
        "scenario's name (figures, run files); a file that holds no other key must give it |",
        "",
    ]
    lines += _table_sections(tables, table_docs, lambda table: f"[{table}]")
    lines += [
        '# The plane: `[seabed] kind = "surface"`',
        "",
        'A scenario whose `[seabed]` table says `kind = "surface"` is a planar survey',
        "(docs/model.md §6), run by `sonarsim run` like a line scenario. Its tables have the same",
        "names and these keys (the line scenarios' keys are refused in it).",
        "",
    ]
    lines += _table_sections(planar_tables, planar_docs, lambda table: f"[{table}] (plane)")
    return "\n".join(lines)


def reference_text(tables: Mapping[str, type], planar_tables: Mapping[str, type]) -> str:
    """The reference as plain text for a terminal (``sonarsim keys``); the planar keys are
    marked (plane).

    Parameters
    ----------
    tables : mapping
        The line scenarios' table name -> config dataclass.
    planar_tables : mapping
        The planar scenarios' table name -> config dataclass.

    Returns
    -------
    str
        One key a line (name, type, unit, default and rule), its meaning on the next.
    """
    out = [
        "name (string) default the file's name without .toml; a non-empty string\n"
        "    the scenario's name (figures, run files)"
    ]
    for mark, rows in (("", reference_rows(tables)), ("(plane) ", reference_rows(planar_tables))):
        for name, type_text, unit, default, rule, doc in rows:
            unit_text = "" if unit == "–" else f" [{unit}]"
            out.append(
                f"{mark}{name} ({type_text}{unit_text}) default {default}; {rule}\n    {doc}"
            )
    return "\n".join(out)
