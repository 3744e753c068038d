"""Scenarios: TOML files that describe a mission, validated when loaded.

A scenario has five tables, every key optional (the defaults are the paper's mission, or this
project's choice where the paper is silent; see MODEL.md):

[seabed]      shape ("v": z = elevation + slope |x|; "flat": z = elevation), slope,
              elevation (m), length (m, centred on x = 0), n_points
[fleet]       n_vehicles, line_height (m), line_start / line_end (m, default the seabed's ends),
              initial_positions (m; omitted: uniform random on the line, from the seed)
[sensor]      n_elements, spacing (m), frequency (Hz), sound_speed (m/s), steering_angle (deg)
[control]     c_star, exponent, nominal_gain, perturbation_gain, saturate, max_speed (m/s),
              stall_speed (m/s), footprint_fraction, target_selection, claim_radius (m),
              law ("paper": laws (7)+(8); "front": the coverage-front law, dyncov.front),
              coverage_margin (front: aim at C*(1 + margin)), min_separation (m, front),
              failures ([[vehicle, time s], ...]: vehicles lost at those times)
[simulation]  time_step (s), duration (s), snapshot_interval (s)
[imaging]     enabled (false: the controller knows the seabed, as in the paper; true: it
              knows only its own soundings), mode ("signal", "iq", "beam", "baseband"), detector
              ("peak", "centroid", "phase"), noise_level, angles ([start, stop, step], deg),
              min_range / max_range (m), sample_rate / baseband_rate / bandwidth (Hz),
              ping_interval (s), scatterer_spacing (m), cell_size (m), prior_elevation (m),
              mosaic_resolution (m), store_envelopes (keep every ping's beam envelopes),
              range_gating (signal/iq modes: process only the samples where echoes can arrive)

Any bad value raises ScenarioError naming the key, the value and what would be valid.
"""

import dataclasses
import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dyncov import ControllerConfig, Domain
from dyncov.config import LAWS, TARGET_SELECTIONS

from .array import LineArray
from .checks import is_integer, is_real
from .errors import ScenarioError
from .sensor import BeamPatternSensor

PAPER_SCENARIO = Path(__file__).parent / "scenarios" / "paper.toml"
SEABED_SHAPES = ("v", "flat")


# ---- one rule per kind of value -------------------------------------------------------------
def _check(key, value, ok, rule):
    if not ok:
        raise ScenarioError(f"{key} = {value!r}: {rule}")
    return value


def _real(key, value, *, low=None, high=None, low_open=False):
    try:
        ok = is_real(value) and math.isfinite(value)
    except OverflowError:  # an integer too large for a float
        ok = False
    if ok and low is not None:
        ok = value > low if low_open else value >= low
    if ok and high is not None:
        ok = value <= high
    bounds = []
    if low is not None:
        bounds.append(f"{'>' if low_open else '>='} {low:g}")
    if high is not None:
        bounds.append(f"<= {high:g}")
    rule = "must be a finite number" + (f" {' and '.join(bounds)}" if bounds else "")
    return float(_check(key, value, ok, rule))


def _integer(key, value, *, low, high):
    ok = is_integer(value) and low <= value <= high
    return int(_check(key, value, ok, f"must be an integer from {low} to {high}"))


def _choice(key, value, choices):
    return _check(key, value, value in choices, f"must be one of {', '.join(choices)}")


def _boolean(key, value):
    return bool(_check(key, value, isinstance(value, (bool, np.bool_)), "must be true or false"))


# ---- the tables ---------------------------------------------------------------------------
@dataclass(frozen=True)
class SeabedConfig:
    """The domain D: a seabed curve under the line (paper §5: V-shaped valley, g = 2.5)."""

    shape: str = "v"
    slope: float = 2.5
    elevation: float = 0.0
    length: float = 20.0
    n_points: int = 2001

    def elevation_at(self, x):
        """Seabed elevation z_b(x), m."""
        x = np.asarray(x, dtype=np.float64)
        if self.shape == "v":
            return self.elevation + self.slope * np.abs(x)
        return np.full_like(x, self.elevation)


@dataclass(frozen=True)
class FleetConfig:
    """The vehicles and their line z = line_height (default 30 m: not in the paper)."""

    n_vehicles: int = 2
    line_height: float = 30.0
    line_start: float | None = None
    line_end: float | None = None
    initial_positions: tuple | None = None


@dataclass(frozen=True)
class SensorConfig:
    """The 40-element line array of paper §5."""

    n_elements: int = 40
    spacing: float = 1.5e-3
    frequency: float = 500e3
    sound_speed: float = 1500.0
    steering_angle: float = 0.0


@dataclass(frozen=True)
class ControlConfig:
    """Controller gains and switching rules (paper §4; MODEL.md §3)."""

    c_star: float = 6000.0
    exponent: float = 2.0
    nominal_gain: float = 0.05
    perturbation_gain: float = 0.05
    saturate: bool = True
    max_speed: float = 2.0
    stall_speed: float = 1e-3
    footprint_fraction: float = 0.5
    target_selection: str = "nearest"
    claim_radius: float = 1.0
    law: str = "paper"
    coverage_margin: float = 0.01
    min_separation: float = 0.2
    failures: tuple = ()


@dataclass(frozen=True)
class SimulationConfig:
    """Time stepping (defaults: dt = 0.01 s, not in the paper)."""

    time_step: float = 0.01
    duration: float = 1200.0
    snapshot_interval: float = 5.0


@dataclass(frozen=True)
class ImagingConfig:
    """Imaging in the loop (issue: signal-level imaging; none of it is in the paper).

    Defaults favour speed for closed-loop missions: complex-baseband eq. 2 beams, 2 deg
    steps, scatterers every 5 mm (still >= 1.5 per range-resolution cell); the split-aperture
    detector; the paper's sensor noise.
    """

    enabled: bool = False
    mode: str = "baseband"
    detector: str = "phase"
    noise_level: float = 0.5
    angles: tuple = (-45.0, 45.0, 2.0)
    min_range: float = 2.0
    max_range: float = 35.0
    sample_rate: float = 5e6
    baseband_rate: float = 500e3
    bandwidth: float = 100e3
    ping_interval: float = 1.0
    scatterer_spacing: float = 0.005
    cell_size: float = 0.25
    prior_elevation: float = 0.0
    mosaic_resolution: float = 0.05
    store_envelopes: bool = False
    range_gating: bool = True

    def ping_config(self):
        """The PingConfig of each ping."""
        from .imaging import PingConfig

        return PingConfig(
            mode=self.mode,
            sample_rate=self.sample_rate,
            bandwidth=self.bandwidth,
            angles_deg=self.angles,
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


def _reader(table, raw):
    """get(key) -> (dotted key name, the raw value or the table's default)."""
    defaults = TABLES[table]()

    def get(key):
        return f"{table}.{key}", raw.get(key, getattr(defaults, key))

    return get


def _validate_seabed(raw):
    get = _reader("seabed", raw)
    return SeabedConfig(
        shape=_choice(*get("shape"), SEABED_SHAPES),
        slope=_real(*get("slope")),
        elevation=_real(*get("elevation")),
        length=_real(*get("length"), low=0.0, low_open=True),
        n_points=_integer(*get("n_points"), low=3, high=10_000_000),
    )


def _validate_fleet(raw, seabed):
    get = _reader("fleet", raw)
    n_vehicles = _integer(*get("n_vehicles"), low=1, high=10_000)
    line_height = _real(*get("line_height"))
    half = 0.5 * seabed.length
    line_start = _real("fleet.line_start", raw.get("line_start", -half))
    line_end = _real("fleet.line_end", raw.get("line_end", half))
    if line_end - line_start > 1e7:
        raise ScenarioError(f"fleet.line_end = {line_end!r}: the line is longer than 10,000 km")
    if line_end <= line_start:
        raise ScenarioError(
            f"fleet.line_end = {line_end!r}: must be greater than fleet.line_start = {line_start!r}"
        )
    x = np.linspace(-half, half, seabed.n_points)
    highest = float(np.max(seabed.elevation_at(x)))
    if highest >= line_height:
        raise ScenarioError(
            f"fleet.line_height = {line_height!r}: the seabed rises to z = {highest:g} m; "
            "the line must lie above every seabed point"
        )
    positions = raw.get("initial_positions")
    if positions is not None:
        key = "fleet.initial_positions"
        if not isinstance(positions, list) or len(positions) != n_vehicles:
            raise ScenarioError(
                f"{key} = {positions!r}: must be a list of {n_vehicles} positions (m), "
                "one per vehicle"
            )
        positions = tuple(_real(f"{key}[{i}]", p) for i, p in enumerate(positions))
        for i, p in enumerate(positions):
            if not line_start <= p <= line_end:
                raise ScenarioError(
                    f"{key}[{i}] = {p!r}: vehicle outside the line [{line_start:g}, {line_end:g}] m"
                )
    return FleetConfig(n_vehicles, line_height, line_start, line_end, positions)


def _validate_sensor(raw):
    get = _reader("sensor", raw)
    return SensorConfig(
        n_elements=_integer(*get("n_elements"), low=2, high=10_000),
        spacing=_real(*get("spacing"), low=0.0, low_open=True),
        frequency=_real(*get("frequency"), low=0.0, low_open=True),
        sound_speed=_real(*get("sound_speed"), low=0.0, low_open=True),
        steering_angle=_real(*get("steering_angle"), low=-89.0, high=89.0),
    )


def _failures(key, value, n_vehicles):
    rule = (
        f"must be a list of [vehicle, time] pairs: an integer index from 0 to {n_vehicles - 1} "
        "and a failure time >= 0 s"
    )
    _check(key, value, isinstance(value, (list, tuple)), rule)
    pairs = []
    for pair in value:
        ok = isinstance(pair, (list, tuple)) and len(pair) == 2
        ok = ok and is_integer(pair[0])
        ok = ok and 0 <= pair[0] < n_vehicles and is_real(pair[1]) and math.isfinite(pair[1])
        _check(key, value, ok and pair[1] >= 0, rule)
        pairs.append((int(pair[0]), float(pair[1])))
    _check(key, value, len({p[0] for p in pairs}) == len(pairs), "lists a vehicle twice")
    return tuple(pairs)


def _validate_control(raw, n_vehicles):
    get = _reader("control", raw)
    return ControlConfig(
        c_star=_real(*get("c_star"), low=0.0, low_open=True),
        exponent=_real(*get("exponent"), low=1.0, low_open=True),
        nominal_gain=_real(*get("nominal_gain"), low=0.0, low_open=True),
        perturbation_gain=_real(*get("perturbation_gain"), low=0.0, low_open=True),
        saturate=_boolean(*get("saturate")),
        max_speed=_real(*get("max_speed"), low=0.0, low_open=True),
        stall_speed=_real(*get("stall_speed"), low=0.0),
        footprint_fraction=_real(*get("footprint_fraction"), low=0.0, low_open=True, high=0.999),
        target_selection=_choice(*get("target_selection"), TARGET_SELECTIONS),
        claim_radius=_real(*get("claim_radius"), low=0.0),
        law=_choice(*get("law"), LAWS),
        coverage_margin=_real(*get("coverage_margin"), low=0.0, high=1.0),
        min_separation=_real(*get("min_separation"), low=0.0),
        failures=_failures(*get("failures"), n_vehicles),
    )


def _validate_simulation(raw):
    get = _reader("simulation", raw)
    time_step = _real(*get("time_step"), low=0.0, low_open=True, high=10.0)
    duration = _real(*get("duration"), low=0.0, low_open=True)
    if duration <= time_step:
        raise ScenarioError(
            f"simulation.duration = {duration!r}: must be longer than simulation.time_step"
        )
    if duration / time_step > 5e7:
        raise ScenarioError(
            f"simulation.duration = {duration!r}: {duration / time_step:.3g} steps of "
            f"{time_step} s is more than 5e7; shorten it or use a longer time_step"
        )
    snapshot = _real(*get("snapshot_interval"), low=0.0, low_open=True)
    return SimulationConfig(time_step, duration, snapshot)


def _validate_imaging(raw, sensor, simulation):
    from .detection import DETECTORS
    from .imaging import MODES

    get = _reader("imaging", raw)
    key, angles = get("angles")
    if not (isinstance(angles, (list, tuple)) and len(angles) == 3):
        raise ScenarioError(f"{key} = {angles!r}: must be [start, stop, step] in degrees")
    start = _real(f"{key}[0]", angles[0], low=-89.0, high=89.0)
    stop = _real(f"{key}[1]", angles[1], low=start, high=89.0)
    step = _real(f"{key}[2]", angles[2], low=0.0, low_open=True, high=90.0)
    if (stop - start) / step > 2000:
        raise ScenarioError(f"{key} = {angles!r}: more than 2000 beams")
    min_range = _real(*get("min_range"), low=0.0, low_open=True)
    max_range = _real(*get("max_range"), low=min_range, low_open=True, high=1000.0)
    bandwidth = _real(*get("bandwidth"), low=0.0, low_open=True, high=1.9 * sensor.frequency)
    sample_rate = _real(
        *get("sample_rate"), low=2 * (sensor.frequency + bandwidth), low_open=True, high=1e9
    )
    ping_interval = _real(*get("ping_interval"), low=simulation.time_step, high=1e6)
    return ImagingConfig(
        enabled=_boolean(*get("enabled")),
        mode=_choice(*get("mode"), MODES),
        detector=_choice(*get("detector"), DETECTORS),
        noise_level=_real(*get("noise_level"), low=0.0, high=100.0),
        angles=(start, stop, step),
        min_range=min_range,
        max_range=max_range,
        sample_rate=sample_rate,
        baseband_rate=_real(*get("baseband_rate"), low=bandwidth, low_open=True, high=1e9),
        bandwidth=bandwidth,
        ping_interval=ping_interval,
        scatterer_spacing=_real(*get("scatterer_spacing"), low=1e-4, high=1.0),
        cell_size=_real(*get("cell_size"), low=1e-3, high=100.0),
        prior_elevation=_real(*get("prior_elevation")),
        mosaic_resolution=_real(*get("mosaic_resolution"), low=1e-3, high=10.0),
        store_envelopes=_boolean(*get("store_envelopes")),
        range_gating=_boolean(*get("range_gating")),
    )


@dataclass(frozen=True)
class Scenario:
    """A validated mission description; build it with load_scenario or parse_scenario."""

    name: str
    seabed: SeabedConfig
    fleet: FleetConfig
    sensor: SensorConfig
    control: ControlConfig
    simulation: SimulationConfig
    imaging: ImagingConfig = ImagingConfig()

    def domain(self):
        """The seabed as a dyncov.Domain (trapezoid weights, phi = 1)."""
        half = 0.5 * self.seabed.length
        x = np.linspace(-half, half, self.seabed.n_points)
        return Domain(x, self.seabed.elevation_at(x))

    def line_array(self):
        """The vehicles' LineArray."""
        s = self.sensor
        return LineArray(s.n_elements, s.spacing, s.frequency, s.sound_speed)

    def coverage_sensor(self):
        """The beam-pattern sensor model of the coverage controller."""
        return BeamPatternSensor(
            self.line_array(),
            line_height=self.fleet.line_height,
            steering_angle=math.radians(self.sensor.steering_angle),
        )

    def controller_config(self):
        """The dyncov.ControllerConfig of this scenario."""
        c = self.control
        return ControllerConfig(
            c_star=c.c_star,
            exponent=c.exponent,
            nominal_gain=c.nominal_gain,
            perturbation_gain=c.perturbation_gain,
            max_speed=c.max_speed if c.saturate else None,
            stall_speed=c.stall_speed,
            footprint_fraction=c.footprint_fraction,
            target_selection=c.target_selection,
            claim_radius=c.claim_radius,
            law=c.law,
            coverage_margin=c.coverage_margin,
            min_separation=c.min_separation,
            failures=c.failures,
            time_step=self.simulation.time_step,
            duration=self.simulation.duration,
            line_start=self.fleet.line_start,
            line_end=self.fleet.line_end,
        )

    def initial_positions(self, seed):
        """Initial vehicle positions (m): the scenario's, or uniform on the line from ``seed``."""
        if self.fleet.initial_positions is not None:
            return np.array(self.fleet.initial_positions, dtype=np.float64)
        rng = np.random.default_rng(seed)
        return rng.uniform(self.fleet.line_start, self.fleet.line_end, self.fleet.n_vehicles)

    def replace(self, **tables):
        """A copy with some tables replaced, re-validated (e.g. ``control=...``)."""
        return parse_scenario(_dump_tables(dataclasses.replace(self, **tables)), name=self.name)

    def to_toml(self):
        """The scenario as TOML text, every key written; ``parse_scenario`` reads it back equal."""
        return _dump_tables(self)


def _toml_value(value):
    if isinstance(value, np.generic):  # NumPy scalars are written as the Python number
        value = value.item()
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, (tuple, list)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    return repr(value)


def _dump_tables(scenario):
    lines = [f"name = {_toml_value(scenario.name)}"]
    for table in TABLES:
        lines.append(f"\n[{table}]")
        for field in dataclasses.fields(TABLES[table]):
            value = getattr(getattr(scenario, table), field.name)
            if value is not None:
                lines.append(f"{field.name} = {_toml_value(value)}")
    return "\n".join(lines) + "\n"


def parse_scenario(text, *, name="scenario"):
    """Validate TOML ``text`` into a :class:`Scenario`; raise ScenarioError naming what is wrong."""
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(f"not valid TOML: {exc}") from None
    unknown = sorted(set(raw) - set(TABLES) - {"name"})
    if unknown:
        raise ScenarioError(
            f"unknown key {unknown[0]!r}: a scenario has the tables {', '.join(TABLES)} "
            "and an optional name"
        )
    scenario_name = raw.get("name", name)
    if not isinstance(scenario_name, str) or not scenario_name.strip():
        raise ScenarioError(f"name = {scenario_name!r}: must be a non-empty string")
    tables = {}
    for table, config in TABLES.items():
        section = raw.get(table, {})
        if not isinstance(section, dict):
            raise ScenarioError(f"{table} = {section!r}: must be a table [{table}]")
        allowed = [f.name for f in dataclasses.fields(config)]
        extra = sorted(set(section) - set(allowed))
        if extra:
            raise ScenarioError(
                f"unknown key {table}.{extra[0]}: [{table}] accepts {', '.join(allowed)}"
            )
        tables[table] = section
    seabed = _validate_seabed(tables["seabed"])
    sensor = _validate_sensor(tables["sensor"])
    simulation = _validate_simulation(tables["simulation"])
    fleet = _validate_fleet(tables["fleet"], seabed)
    return Scenario(
        name=scenario_name,
        seabed=seabed,
        fleet=fleet,
        sensor=sensor,
        control=_validate_control(tables["control"], fleet.n_vehicles),
        simulation=simulation,
        imaging=_validate_imaging(tables["imaging"], sensor, simulation),
    )


def load_scenario(path=None):
    """Load and validate a scenario file; ``None`` loads the paper's mission.

    Parameters
    ----------
    path : str or Path or None

    Returns
    -------
    Scenario

    Raises
    ------
    ScenarioError
        The file is missing or unreadable, is not TOML, holds no keys at all, or holds a bad
        or unknown value.
    """
    path = PAPER_SCENARIO if path is None else Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ScenarioError(f"cannot read scenario {str(path)!r}: {exc}") from None
    try:
        if not tomllib.loads(text):
            raise ScenarioError(
                "the file holds no keys, so it would run the paper's mission under the name "
                f'{path.stem!r}; to use every default on purpose write name = "..." in it'
            )
        return parse_scenario(text, name=path.stem)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(f"{path.name}: not valid TOML: {exc}") from None
    except ScenarioError as exc:
        raise ScenarioError(f"{path.name}: {exc}") from None
