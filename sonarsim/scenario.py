"""Scenarios: TOML files that describe a mission, validated when loaded.

A scenario has five tables, every key optional (the defaults are the paper's mission, or this
project's choice where the paper is silent; see MODEL.md):

[seabed]      shape ("v": z = elevation + slope |x|; "flat": z = elevation), slope,
              elevation (m), length (m, centred on x = 0), n_points
[fleet]       n_vehicles, line_height (m), line_start / line_end (m, default the seabed's ends),
              initial_positions (m; omitted: uniform random on the line, from the seed)
[sensor]      n_elements, spacing (m), frequency (Hz), sound_speed (m/s), steering_angle (deg)
[control]     c_star, exponent, nominal_gain, perturbation_gain, saturate, max_speed (m/s),
              stall_speed (m/s), footprint_fraction, target_selection, claim_radius (m)
[simulation]  time_step (s), duration (s), snapshot_interval (s)

Any bad value raises ScenarioError naming the key, the value and what would be valid.
"""

import dataclasses
import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dyncov import ControllerConfig, Domain
from dyncov.config import TARGET_SELECTIONS

from .array import LineArray
from .errors import ScenarioError
from .sensor import BeamPatternSensor

PAPER_SCENARIO = Path(__file__).parent / "scenarios" / "paper.toml"
SEABED_SHAPES = ("v", "flat")


# ---- one rule per kind of value -------------------------------------------------------------
def _number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _check(key, value, ok, rule):
    if not ok:
        raise ScenarioError(f"{key} = {value!r}: {rule}")
    return value


def _real(key, value, *, low=None, high=None, low_open=False):
    try:
        ok = _number(value) and math.isfinite(value)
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
    ok = isinstance(value, int) and not isinstance(value, bool) and low <= value <= high
    return int(_check(key, value, ok, f"must be an integer from {low} to {high}"))


def _choice(key, value, choices):
    return _check(key, value, value in choices, f"must be one of {', '.join(choices)}")


def _boolean(key, value):
    return _check(key, value, isinstance(value, bool), "must be true or false")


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


@dataclass(frozen=True)
class SimulationConfig:
    """Time stepping (defaults: dt = 0.01 s, not in the paper)."""

    time_step: float = 0.01
    duration: float = 1200.0
    snapshot_interval: float = 5.0


TABLES = {
    "seabed": SeabedConfig,
    "fleet": FleetConfig,
    "sensor": SensorConfig,
    "control": ControlConfig,
    "simulation": SimulationConfig,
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


def _validate_control(raw):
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


@dataclass(frozen=True)
class Scenario:
    """A validated mission description; build it with load_scenario or parse_scenario."""

    name: str
    seabed: SeabedConfig
    fleet: FleetConfig
    sensor: SensorConfig
    control: ControlConfig
    simulation: SimulationConfig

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
    return Scenario(
        name=scenario_name,
        seabed=seabed,
        fleet=_validate_fleet(tables["fleet"], seabed),
        sensor=_validate_sensor(tables["sensor"]),
        control=_validate_control(tables["control"]),
        simulation=_validate_simulation(tables["simulation"]),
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
        The file is missing or unreadable, is not TOML, or holds a bad or unknown value.
    """
    path = PAPER_SCENARIO if path is None else Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ScenarioError(f"cannot read scenario {str(path)!r}: {exc}") from None
    try:
        return parse_scenario(text, name=path.stem)
    except ScenarioError as exc:
        raise ScenarioError(f"{path.name}: {exc}") from None
