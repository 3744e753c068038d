"""Data out and back: run files of either kind (one header and provenance for both, a layout
per kind: ``line``, ``plane``), GeoTIFF mosaics, and a sweep's index."""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach(
    __name__,
    submod_attrs={
        "geotiff": ["write_geotiff"],
        "header": ["FORMATS", "provenance"],
        "runfile": ["RUN_FILE_KINDS", "open_run", "write_run"],
        "sweep_index": ["INDEX_FILE", "SUMMARY_UNITS", "open_sweep", "read_index", "write_index"],
    },
)
