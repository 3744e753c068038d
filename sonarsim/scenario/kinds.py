"""The kinds of scenario, told apart by ``[seabed] kind`` before any other key is read (the
kind decides which keys a file may hold): "line", the paper's 1-D case (a seabed curve under
the vehicles' line, sonarsim.scenario.line), or "surface", a planar survey (a seabed surface
under the vehicles' plane, sonarsim.scenario.plane)."""

from sonarsim.errors import ScenarioError

SEABED_KINDS = ("line", "surface")
"""Every value of ``[seabed] kind``; "line" when the key is left out."""


def seabed_kind(raw: dict) -> str:
    """The kind of the TOML tables ``raw`` (a dict): "line" or "surface".

    Parameters
    ----------
    raw : dict
        A scenario's TOML tables, as ``tomllib.loads`` gives them.

    Returns
    -------
    str
        ``raw["seabed"]["kind"]``, "line" when it is not given.

    Raises
    ------
    ScenarioError
        The kind is not one of SEABED_KINDS.
    """
    seabed = raw.get("seabed", {})
    kind = seabed.get("kind", "line") if isinstance(seabed, dict) else "line"
    if kind not in SEABED_KINDS:
        raise ScenarioError(f"seabed.kind = {kind!r}: must be one of {', '.join(SEABED_KINDS)}")
    return kind
