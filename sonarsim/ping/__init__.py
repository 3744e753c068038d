"""One ping, seabed to triplets: its configuration and result (``PingConfig``, ``Ping``,
``ping``), the table of its four modes (signal, iq, beam, baseband) and their pipelines, and the
planar strip ping of a Mills cross (``planar_ping``, ``survey_pings``)."""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach(
    __name__,
    submod_attrs={
        "chain": ["Ping", "PingConfig", "analytic_halves", "half_beams", "ping"],
        "modes": ["MODES", "MODE_TABLE", "PingMode"],
        "strip": [
            "PlanarPing",
            "elevation_on",
            "gate_for",
            "planar_ping",
            "strip_scatterers",
            "survey_pings",
        ],
    },
)
