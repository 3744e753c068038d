"""What a sensor delivers where, and the limits that follow: the line's pass doses, one-pass
pace and dwell-time LP (``line``), the plane's pass-dose table (``lanes``), dwell-time bounds
(``plane``), certified column-generation limit (``plane_columns``) and check of a dual
(``plane_dual``), the energy bound (``energy``), the remaining-work limits of missions with
faults (``faults``) and the travel-aware limit (``travel``)."""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach(
    __name__,
    submod_attrs={
        "energy": ["coverage_time_lower_bound", "delivery_rate"],
        "faults": ["remaining_work_limit"],
        "lanes": ["LaneDose"],
        "line": ["DwellLimit", "PassDose", "dwell_time_limit", "one_pass_speed"],
        "travel": ["TravelLimit", "travel_aware_limit"],
        "plane_columns": ["PlanarColumnLimit", "planar_column_limit"],
        "plane_dual": ["DualCertificate", "certify_dual"],
        "plane": [
            "PlanarDoseBound",
            "PlanarDwellLimit",
            "planar_dose_bound",
            "planar_dwell_time_limit",
        ],
    },
)
