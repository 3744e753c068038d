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

import dataclasses
import math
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
    text : str, the bound as the reference and the error message say it
    value : callable, dict of validated values (by dotted key) -> float
    """

    text: str
    value: object


def key(default, *, kind, doc, unit="", low=None, high=None, low_open=False, choices=None,
        type_text=None, rule=None, default_text=None, compare=True):  # fmt: skip
    """A dataclass field that is a scenario key.

    Parameters
    ----------
    default : the value when the key is absent
    kind : "real", "integer", "choice", "boolean", "text" or "custom"
    doc : str, what the key means
    unit : str, the SI unit ("" for a pure number)
    low, high : float or Bound or None, inclusive bounds (``low_open``: low is exclusive)
    choices : tuple of str
    type_text, rule, default_text : str, override the words the reference prints
    compare : bool, False for a key that only records where a value came from
    """
    metadata = dict(
        kind=kind, doc=doc, unit=unit, low=low, high=high, low_open=low_open, choices=choices,
        type_text=type_text, rule=rule, default_text=default_text,
    )  # fmt: skip
    return dataclasses.field(default=default, metadata=metadata, compare=compare)


def law_docs(kind):
    """The meaning of ``[control] law`` for scenarios of ``kind`` ("line" or "plane"): each
    law's name and summary, from dyncov's table of laws."""
    return "; ".join(f"{name}: {LAW_TABLE[name].summary}" for name in laws_for(kind))


def field_default(config_class, name):
    """The default of field ``name`` of a dataclass (a scenario table or a library class)."""
    return config_class.__dataclass_fields__[name].default


def real_rule(*, low=None, high=None, low_open=False):
    """The metadata of an unnamed real value (a list item) for :func:`check_value`."""
    return dict(kind="real", low=low, high=high, low_open=low_open, rule=None)


def _choices(meta):
    return tuple(meta["choices"])


def _bound_text(bound):
    if isinstance(bound, Bound):
        return bound.text
    if float(bound).is_integer() and abs(bound) < 1e15:
        return f"{int(bound):,}"
    return f"{bound:g}"


def rule_text(meta):
    """The rule of a key in words (what its error message says)."""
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


def check_value(dotted, value, meta, known):
    """``value`` of key ``dotted`` converted to its type, or ScenarioError naming the key."""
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
        raise ScenarioError(f"{dotted} = {value!r}: must be {rule_text(meta)}")
    if kind == "real":
        return float(value)
    if kind == "integer":
        return int(value)
    if kind == "boolean":
        return bool(value)
    return value


def split_tables(raw, tables, default_name, *, what, accepts, section_hook=None):
    """The scenario's name and its raw tables (dicts) from TOML ``raw``, refusing unknown
    tables and keys with a message naming them.

    Parameters
    ----------
    raw : dict, the parsed TOML
    tables : dict, table name -> config dataclass
    default_name : str, the name when the file gives none
    what : str, the kind of file in the messages ("a scenario", "a planar scenario")
    accepts : callable(table) -> str, how a message names a table ("[seabed]")
    section_hook : callable(table, section) -> section or None, applied to each table before
        its keys are checked (e.g. to read or refuse renamed keys)

    Returns
    -------
    (str, dict table name -> dict)
    """
    unknown = sorted(set(raw) - set(tables) - {"name"})
    if unknown:
        raise ScenarioError(
            f"unknown key {unknown[0]!r}: {what} has the tables {', '.join(tables)} "
            "and an optional name"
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
                f"unknown key {table}.{extra[0]}: {accepts(table)} accepts {', '.join(allowed)}"
            )
        sections[table] = section
    return name, sections


def validate_table(table, config_class, raw, known, custom=None):
    """Validate one scenario table into ``config_class``.

    Parameters
    ----------
    table : str, the table's name ("seabed", ...)
    config_class : the table's dataclass (fields made with :func:`key`)
    raw : dict, the table as read from TOML
    known : dict, dotted key -> validated value of every key checked so far; updated
    custom : dict, field name -> callable(dotted, value, known) for the ``custom`` keys, and
        for keys whose value is decided by other keys (called with the raw value or None)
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


def reference_rows(tables):
    """One row per scenario key: (table.key, type, unit, default, rule, meaning)."""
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


def reference_markdown(tables, table_docs, planar_tables, planar_docs):
    """The reference of every scenario key, as Markdown (docs/scenario_keys.md): the line
    scenarios' ``tables``, then the planar ones' (seabed.kind = "surface")."""
    lines = [
        "# Scenario keys",
        "",
        "Generated from the scenario tables in `sonarsim/scenario_tables.py`,",
        "`sonarsim/scenario_imaging_table.py` and `sonarsim/scenario_planar_tables.py` by",
        "`sonarsim keys --markdown`; a test checks that this file is in sync with the code.",
        "Every key is optional: an absent key takes its default (the paper's value, or this",
        "project's choice where the paper is silent: see MODEL.md). A bad value stops the run",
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
        "(MODEL.md §6), run by `sonarsim run` like a line scenario. Its tables have the same",
        "names and these keys (the line scenarios' keys are refused in it).",
        "",
    ]
    lines += _table_sections(planar_tables, planar_docs, lambda table: f"[{table}] (plane)")
    return "\n".join(lines)


def reference_text(tables, planar_tables):
    """The reference as plain text for a terminal (``sonarsim keys``); the planar keys are
    marked (plane)."""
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
