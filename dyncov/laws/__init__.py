"""The control laws, one module each, and the table that names them (``LAW_TABLE``): the
paper's switching controller, this project's coverage-front law (line) and lane law (plane),
and the planned lawnmowers they are measured against."""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach(
    __name__,
    submod_attrs={
        "front": ["FrontController"],
        "lanes": ["LaneController"],
        "lawnmower": ["LawnmowerController", "PlannedLawnmower", "plan_lawnmower"],
        "paper": ["SwitchingController", "nominal_control", "perturbation_control"],
        "supervisor": ["Supervisor"],
        "table": ["KINDS", "LAWNMOWERS", "LAWS", "LAW_TABLE", "Law", "laws_for"],
    },
)
