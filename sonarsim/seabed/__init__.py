"""The seabed: curves under the line (the paper's V and other shapes, or a profile file),
point scatterers on it, surfaces under the plane (analytic shapes, or a bathymetry grid read
from GeoTIFF or netCDF, with its georeference)."""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach(
    __name__,
    submod_attrs={
        "bathymetry": ["Georeference", "read_bathymetry"],
        "scatterers": ["seabed_scatterers"],
        "shapes": ["SEABED_SHAPES", "elevation", "read_profile_file"],
        "surfaces": ["SURFACE_SHAPES", "analytic_surface", "strip"],
    },
)
