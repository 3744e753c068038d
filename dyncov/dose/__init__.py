"""What a sensor delivers where, and the limits that follow: the line's pass doses, one-pass
pace and dwell-time LP (``line``), the plane's pass-dose table (``lanes``) and dwell-time
bounds (``plane``), and the energy bound (``energy``)."""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach(
    __name__,
    submod_attrs={
        "energy": ["coverage_time_lower_bound", "delivery_rate"],
        "lanes": ["LaneDose"],
        "line": ["DwellLimit", "PassDose", "dwell_time_limit", "one_pass_speed"],
        "plane": [
            "PlanarDoseBound",
            "PlanarDwellLimit",
            "planar_dose_bound",
            "planar_dwell_time_limit",
        ],
    },
)
