"""The reference of every scenario key, line and plane, generated from the tables that check
them (docs/scenario_keys.md is its Markdown; ``sonarsim keys`` prints it)."""

from sonarsim.scenario.line_tables import TABLE_DOCS, TABLES
from sonarsim.scenario.plane_tables import PLANAR_TABLE_DOCS, PLANAR_TABLES
from sonarsim.scenario.schema import reference_markdown, reference_text


def keys_reference(*, markdown: bool = False) -> str:
    """Every scenario key with its type, unit, default, rule and meaning.

    Parameters
    ----------
    markdown : bool
        The Markdown of docs/scenario_keys.md (tables per scenario table); otherwise plain
        text, one key a line.

    Returns
    -------
    str
        The reference, line scenarios first, then the plane's tables.
    """
    if markdown:
        return reference_markdown(TABLES, TABLE_DOCS, PLANAR_TABLES, PLANAR_TABLE_DOCS)
    return reference_text(TABLES, PLANAR_TABLES)
