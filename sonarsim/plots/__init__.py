"""The figures: the paper's Figs. 3-7 and the summary of a line mission (``line``), Fig. 8 and
the range-image mosaic of imaging in the loop (``imaging``), the survey and products of a
planar mission (``plane``), on one house style (``style``: Agg canvases, vehicle colours).

``draw_*`` functions draw into a matplotlib Axes (for notebooks); ``plot_*`` functions write
one PNG and return its path; ``write_figures`` writes every figure of a mission result."""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach(
    __name__,
    submod_attrs={
        "figures": ["write_figures"],
        "imaging": ["plot_mosaic", "plot_profile"],
        "line": [
            "draw_beam_pattern",
            "draw_controls",
            "draw_coverage",
            "draw_deployment",
            "draw_error",
            "draw_positions",
            "plot_beam_pattern",
            "plot_controls",
            "plot_coverage",
            "plot_deployment",
            "plot_error",
            "plot_error_comparison",
            "plot_summary",
        ],
        "plane": ["planar_mission_figure", "plot_planar_mission", "plot_planar_products"],
    },
)
