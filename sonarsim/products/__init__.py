"""What the soundings become: the gridded seabed profile and its profile line (the line), range
images and their mosaics (OpenCV), and on the plane the gridded bathymetry and the plan-view
mosaics of elevation and backscatter."""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach(
    __name__,
    submod_attrs={
        "profile": ["Profile", "depth_uncertainty", "grid_profile"],
        "range_image": ["ImageGrid", "Mosaic", "scan_convert"],
        "swath": ["GriddedDepth", "MosaicImages", "SwathMosaic", "grid_soundings"],
    },
)
