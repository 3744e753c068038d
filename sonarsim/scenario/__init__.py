"""Scenarios: TOML files that describe a mission, of either kind, validated when loaded.

A line scenario (``[seabed] kind = "line"``, the default) is the paper's 1-D case; a planar
one (``kind = "surface"``) a survey over a seabed surface. Every key is declared once, with
its default, unit and rule (``line_tables``, ``imaging_table``, ``plane_tables``); the
reference of every key is docs/scenario_keys.md (``sonarsim keys``).
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach(
    __name__,
    submod_attrs={
        "kinds": ["SEABED_KINDS", "seabed_kind"],
        "line": ["Scenario", "parse_line_scenario"],
        "load": ["SCENARIO_KINDS", "load_scenario", "parse_scenario"],
        "plane": ["PlanarScenario"],
        "reference": ["keys_reference"],
        "shipped": [
            "EFFICIENT_SCENARIO",
            "PAPER_SCENARIO",
            "SHIPPED",
            "ShippedScenario",
            "shipped_scenario_path",
            "shipped_scenarios",
            "with_shipped_front_law",
        ],
    },
)
