"""The six tables of a scenario file, each key declared once (see scenario_schema).

The defaults are the paper's mission, or this project's choice where the paper is silent
(MODEL.md). The checks that need more than one key are in scenario_rules.
"""

from dataclasses import dataclass

from dyncov.config import LAWS, TARGET_SELECTIONS, ControllerConfig

from .array import LineArray
from .imaging import PingConfig
from .profile import DEPTH_MARGIN
from .scenario_schema import Bound, field_default, key
from .seabed_shapes import SEABED_SHAPES, elevation

MAX_VEHICLES = 100
"""Largest fleet: the figures draw every vehicle's trace, and T x N of four arrays is kept."""

MAX_RECORDED_VALUES = 1.6e8
"""Largest steps x vehicles of a mission (4 GB of recorded positions, controls, modes and
targets at 25 B each)."""


def _array(name):  # each shared default is the library class's own: one definition
    return field_default(LineArray, name)


def _control(name):
    return field_default(ControllerConfig, name)


def _ping(name):
    return field_default(PingConfig, name)


def _key_value(dotted):
    """A bound that is the value of another key, validated before."""
    return Bound(dotted, lambda known: known[dotted])


def _modes():
    from .ping_modes import MODES

    return MODES


def _detectors():
    from .detection import DETECTORS

    return DETECTORS


@dataclass(frozen=True)
class SeabedConfig:
    """The domain D, the seabed curve under the line (paper §5: the V, slope 2.5, 20 m).
    Shapes (x0 = origin, z0 = elevation): v z0 + slope |x - x0|; flat z0; slope
    z0 + slope (x - x0); step z0, and z0 + step_height from x0 on; sine
    z0 + amplitude sin(2 pi (x - x0) / wavelength); profile straight lines through points (x, z)
    given in the table or in a CSV, NPY or netCDF file."""

    shape: str = key("v", kind="choice", choices=SEABED_SHAPES, doc="the seabed's shape")
    slope: float = key(2.5, kind="real", doc="v, slope: dz/dx (v: negative for a ridge)")
    elevation: float = key(
        0.0,
        kind="real",
        unit="m",
        doc="z0: v apex, flat depth, slope at x0, step's low side, sine mean",
    )
    origin: float = key(
        0.0, kind="real", unit="m", doc="x0: v apex, slope reference, step edge, sine zero"
    )
    step_height: float = key(1.0, kind="real", unit="m", doc="step: rise at x0 (negative: a drop)")
    amplitude: float = key(1.0, kind="real", unit="m", doc="sine: amplitude")
    wavelength: float = key(
        10.0, kind="real", unit="m", low=0.0, low_open=True, doc="sine: wavelength"
    )
    points: tuple | None = key(
        None, kind="custom", unit="m", type_text="list of [x, z]", default_text="none",
        rule="profile only; >= 2 finite pairs, x strictly increasing",
        doc="profile: the seabed's vertices (joined by straight lines)",
    )  # fmt: skip
    file: str | None = key(
        None, kind="custom", type_text="path", default_text="none",
        rule="profile only, instead of points; .csv/.txt (x, z columns), .npy (n, 2) or .nc",
        doc="profile: a file of vertices, relative to the scenario file "
        "(the run file keeps the points)",
        compare=False,
    )  # fmt: skip
    center: float = key(
        0.0, kind="real", unit="m", default_text="0 (profile: the middle of its points)",
        doc="the domain's middle",
    )  # fmt: skip
    length: float = key(
        20.0, kind="real", unit="m", low=0.0, low_open=True,
        default_text="20 (profile: the longest span around center within its points)",
        rule="> 0; profile: the domain lies within the points' x span",
        doc="the domain's length l: D spans center +- l/2",
    )  # fmt: skip
    n_points: int = key(
        2001, kind="integer", low=3, high=10_000_000, doc="domain points (trapezoid weights)"
    )

    @property
    def x_start(self):
        """The domain's left end, m."""
        return self.center - 0.5 * self.length

    @property
    def x_end(self):
        """The domain's right end, m."""
        return self.center + 0.5 * self.length

    def elevation_at(self, x):
        """Seabed elevation z_b(x), m."""
        return elevation(self, x)


@dataclass(frozen=True)
class FleetConfig:
    """The vehicles and their line z = line_height (default 30 m: not in the paper)."""

    n_vehicles: int = key(2, kind="integer", low=1, high=MAX_VEHICLES, doc="vehicles N")
    line_height: float = key(
        30.0, kind="real", unit="m", rule="a finite number above every seabed point",
        doc="the line's height z_line",
    )  # fmt: skip
    line_start: float | None = key(
        None, kind="custom", unit="m", type_text="number", default_text="the seabed's left end",
        rule="a finite number", doc="the line's left end",
    )  # fmt: skip
    line_end: float | None = key(
        None, kind="custom", unit="m", type_text="number", default_text="the seabed's right end",
        rule="> fleet.line_start, at most 10,000 km longer", doc="the line's right end",
    )  # fmt: skip
    initial_positions: tuple | None = key(
        None, kind="custom", unit="m", type_text="list of numbers",
        default_text="uniform random on the line, from the seed",
        rule="one per vehicle, on the line", doc="the vehicles' starting positions",
    )  # fmt: skip


@dataclass(frozen=True)
class SensorConfig:
    """The 40-element line array of paper §5."""

    n_elements: int = key(
        _array("n_elements"),
        kind="integer",
        low=2,
        high=10_000,
        doc="array elements N_s",
    )
    spacing: float = key(
        _array("spacing"),
        kind="real",
        unit="m",
        low=0.0,
        low_open=True,
        doc="element spacing d",
    )
    frequency: float = key(
        _array("frequency"),
        kind="real",
        unit="Hz",
        low=0.0,
        low_open=True,
        doc="carrier f",
    )
    sound_speed: float = key(
        _array("sound_speed"),
        kind="real",
        unit="m/s",
        low=0.0,
        low_open=True,
        doc="sound speed c",
    )
    steering_angle_deg: float = key(
        0.0,
        kind="real",
        unit="deg",
        low=-89.0,
        high=89.0,
        doc="the coverage beam's steering from nadir",
    )


@dataclass(frozen=True)
class ControlConfig:
    """Controller gains and switching rules (paper §4; MODEL.md §3)."""

    c_star: float = key(
        _control("c_star"),
        kind="real",
        low=0.0,
        low_open=True,
        doc="required coverage C* (units of P)",
    )
    exponent: float = key(
        _control("exponent"),
        kind="real",
        low=1.0,
        low_open=True,
        doc="penalty exponent n",
    )
    nominal_gain: float = key(
        _control("nominal_gain"),
        kind="real",
        unit="m/s",
        low=0.0,
        low_open=True,
        doc="k of law (7)",
    )
    perturbation_gain: float = key(
        _control("perturbation_gain"),
        kind="real",
        unit="1/s",
        low=0.0,
        low_open=True,
        doc="k-bar of law (8)",
    )
    saturate: bool = key(
        True, kind="boolean", doc="clip |u| to max_speed (false: the literal laws)"
    )
    max_speed: float = key(
        _control("max_speed"),
        kind="real",
        unit="m/s",
        low=0.0,
        low_open=True,
        doc="speed limit",
    )
    stall_speed: float = key(
        _control("stall_speed"),
        kind="real",
        unit="m/s",
        low=0.0,
        doc="a slower nominal command has stalled",
    )
    footprint_fraction: float = key(
        _control("footprint_fraction"),
        kind="real",
        low=0.0,
        low_open=True,
        high=0.999,
        doc="footprint W: rate >= this x peak rate",
    )
    target_selection: str = key(
        _control("target_selection"),
        kind="choice",
        choices=TARGET_SELECTIONS,
        doc="paper: nearest; fleet_aware skips claimed points",
    )
    claim_radius: float = key(
        _control("claim_radius"),
        kind="real",
        unit="m",
        low=0.0,
        doc="fleet_aware: radius of a claim",
    )
    law: str = key(
        _control("law"),
        kind="choice",
        choices=LAWS,
        doc="paper: laws (7)+(8); front: dyncov.front",
    )
    coverage_margin: float = key(
        _control("coverage_margin"),
        kind="real",
        low=0.0,
        high=1.0,
        doc="front: aim at C* (1 + margin)",
    )
    min_separation: float = key(
        _control("min_separation"),
        kind="real",
        unit="m",
        low=0.0,
        doc="front: least gap between vehicles",
    )
    failures: tuple = key(
        _control("failures"), kind="custom", type_text="list of [vehicle, time]", unit="–, s",
        rule="vehicle index 0..N-1 listed once, time >= 0", doc="vehicles lost at those times",
    )  # fmt: skip


@dataclass(frozen=True)
class SimulationConfig:
    """Time stepping (defaults: dt = 0.01 s, not in the paper)."""

    time_step: float = key(
        _control("time_step"),
        kind="real",
        unit="s",
        low=0.0,
        low_open=True,
        high=10.0,
        doc="Euler step dt",
    )
    duration: float = key(
        _control("duration"), kind="real", unit="s", low=_key_value("simulation.time_step"),
        low_open=True,
        rule="> simulation.time_step; at most 5e7 steps, and steps x vehicles <= 1.6e8",
        doc="time limit (the run stops at e = 0)",
    )  # fmt: skip
    snapshot_interval: float = key(
        5.0, kind="real", unit="s", low=0.0, low_open=True, doc="P kept every ..."
    )


@dataclass(frozen=True)
class ImagingConfig:
    """Imaging in the loop (none of it is in the paper). Defaults favour speed for closed-loop
    missions: complex-baseband eq. 2 beams, 2 deg steps, scatterers every 5 mm (still >= 1.5
    per range-resolution cell); the split-aperture detector; the paper's sensor noise."""

    enabled: bool = key(
        False,
        kind="boolean",
        doc="false: the controller knows the seabed (paper); true: only its soundings",
    )
    mode: str = key(
        "baseband",
        kind="choice",
        choices=_modes,
        doc="signal, iq: element signals; beam, baseband: eq. 2 (a lone ping defaults to signal; "
        "missions to baseband, fast in the loop)",
    )
    detector: str = key(
        "phase",
        kind="choice",
        choices=_detectors,
        doc="range per beam: peak (paper), centroid, phase (a lone ping defaults to peak; missions "
        "to phase, cm-level profiles)",
    )
    noise_level: float = key(
        _ping("noise_level"),
        kind="real",
        low=0.0,
        high=100.0,
        doc="noise sigma / RMS seabed echo",
    )
    angles_deg: tuple = key(
        (-45.0, 45.0, 2.0), kind="custom", unit="deg", type_text="[start, stop, step]",
        rule="-89 <= start <= stop <= 89, 0 < step <= 90, at most 2000 beams",
        doc="steering angles (a lone ping steps 1 deg; missions 2 deg, enough for 0.25 m cells)",
    )  # fmt: skip
    min_range: float = key(
        _ping("min_range"),
        kind="real",
        unit="m",
        low=0.0,
        low_open=True,
        doc="echo gate start",
    )
    max_range: float = key(
        _ping("max_range"), kind="real", unit="m", low=_key_value("imaging.min_range"),
        low_open=True, high=1000.0, doc="echo gate end",
    )  # fmt: skip
    bandwidth: float = key(
        _ping("bandwidth"), kind="real", unit="Hz", low=0.0, low_open=True,
        high=Bound("1.9 sensor.frequency", lambda known: 1.9 * known["sensor.frequency"]),
        doc="pulse bandwidth B",
    )  # fmt: skip
    sample_rate: float = key(
        _ping("sample_rate"), kind="real", unit="Hz", low_open=True, high=1e9,
        low=Bound("2 (sensor.frequency + imaging.bandwidth)",
                  lambda k: 2 * (k["sensor.frequency"] + k["imaging.bandwidth"])),
        doc="RF sampling rate (signal, iq)",
    )  # fmt: skip
    baseband_rate: float = key(
        _ping("baseband_rate"), kind="real", unit="Hz", low_open=True, high=1e9,
        low=_key_value("imaging.bandwidth"), doc="complex baseband rate",
    )  # fmt: skip
    ping_interval: float = key(
        1.0, kind="real", unit="s", high=1e6,
        low=_key_value("simulation.time_step"), doc="time between pings",
    )  # fmt: skip
    scatterer_spacing: float = key(
        0.005, kind="real", unit="m", low=1e-4, high=1.0, doc="seabed scatterer spacing"
    )
    cell_size: float = key(
        0.25, kind="real", unit="m", low=1e-3, high=100.0, doc="profile cell width"
    )
    conservative_credit: bool = key(
        True,
        kind="boolean",
        doc="credit each point the least rate over its plausible depths (false: the estimate's)",
    )
    depth_margin: float = key(
        DEPTH_MARGIN,
        kind="real",
        unit="m",
        low=0.0,
        high=10.0,
        doc="least depth uncertainty credited against (with the profile's spread and kinks)",
    )
    prior_elevation: float = key(
        0.0, kind="real", unit="m", doc="seabed assumed where no sounding yet"
    )
    mosaic_resolution: float = key(
        0.05, kind="real", unit="m", low=1e-3, high=10.0, doc="mosaic pixel size"
    )
    store_envelopes: bool = key(
        False, kind="boolean", doc="keep every ping's beam envelopes in the run file"
    )
    range_gating: bool = key(
        _ping("range_gating"),
        kind="boolean",
        doc="signal, iq: process only samples where echoes arrive",
    )

    def ping_config(self):
        """The PingConfig of each ping."""
        return PingConfig(
            mode=self.mode,
            sample_rate=self.sample_rate,
            bandwidth=self.bandwidth,
            angles_deg=self.angles_deg,
            min_range=self.min_range,
            max_range=self.max_range,
            noise_level=self.noise_level,
            detector=self.detector,
            baseband_rate=self.baseband_rate,
            range_gating=self.range_gating,
        )


TABLES = {
    "seabed": SeabedConfig,
    "fleet": FleetConfig,
    "sensor": SensorConfig,
    "control": ControlConfig,
    "simulation": SimulationConfig,
    "imaging": ImagingConfig,
}
RENAMED_KEYS = {
    "sensor.steering_angle": "sensor.steering_angle_deg",
    "imaging.angles": "imaging.angles_deg",
}
"""Keys of earlier versions -> their names now (angles typed by a user carry _deg)."""
TABLE_DOCS = {name: " ".join(cls.__doc__.split()) for name, cls in TABLES.items()}
