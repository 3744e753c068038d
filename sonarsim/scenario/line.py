"""Line scenarios (the paper's 1-D case): TOML files that describe a mission, validated when
loaded (sonarsim.scenario.load reads either kind).

A scenario has six tables, [seabed], [fleet], [sensor], [control], [simulation] and
[imaging], every key optional. Each key is declared once in ``line_tables`` with its
default, unit and rule; the reference of every key is docs/scenario_keys.md (``sonarsim
keys`` prints it). Any bad value raises ScenarioError naming the key, the value and what
would be valid.
"""

import dataclasses
import math
import tomllib
from dataclasses import dataclass

import numpy as np

from dyncov import ControllerConfig, Domain
from sonarsim.acoustics.array import LineArray
from sonarsim.coverage.beam_pattern import BeamPatternSensor
from sonarsim.errors import ScenarioError
from sonarsim.scenario.kinds import seabed_kind
from sonarsim.scenario.line_rules import validate_tables
from sonarsim.scenario.line_tables import (
    RENAMED_KEYS,
    TABLES,
    ControlConfig,
    FleetConfig,
    ImagingConfig,
    SeabedConfig,
    SensorConfig,
    SimulationConfig,
)
from sonarsim.scenario.schema import split_tables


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

    kind = "line"
    """The mission kind (vehicles on a line), as dyncov.laws.table.KINDS names it."""

    def domain(self):
        """The seabed as a dyncov.Domain (trapezoid weights, phi = 1)."""
        x = np.linspace(self.seabed.x_start, self.seabed.x_end, self.seabed.n_points)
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
            steering_angle=math.radians(self.sensor.steering_angle_deg),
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
        return parse_line_scenario(
            _dump_tables(dataclasses.replace(self, **tables)), name=self.name
        )

    def to_toml(self):
        """The scenario as TOML text, every key written; ``parse_scenario`` reads it back
        equal."""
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
            if table == "seabed" and field.name == "file" and value is not None:
                # the points are written below: the TOML stands alone, without the file
                lines.append(f"# points read from file = {_toml_value(value)}")
            elif value is not None:
                lines.append(f"{field.name} = {_toml_value(value)}")
    return "\n".join(lines) + "\n"


def _renamed(table, section):
    """``section`` with the keys of earlier versions under their new names."""
    out = dict(section)
    for old, new in RENAMED_KEYS.items():
        old_table, _, old_key = old.partition(".")
        if old_table == table and old_key in out:
            out.setdefault(new.partition(".")[2], out.pop(old_key))
    return out


def parse_line_scenario(text, *, name="scenario", base_dir=None, accept_renamed=False):
    """Validate TOML ``text`` into a :class:`Scenario` (a line scenario only: a planar one is
    refused); raise ScenarioError naming what is wrong.

    ``base_dir``: where a relative ``seabed.file`` is looked for (None: the working folder).
    ``accept_renamed``: read keys of earlier versions under their new names (RENAMED_KEYS), as
    for the scenario stored in an older run file; otherwise such a key is an error that names
    its new name."""
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(f"not valid TOML: {exc}") from None
    if seabed_kind(raw) != "line":
        raise ScenarioError(
            'seabed.kind = "surface": a planar survey, where a line scenario is needed here '
            "(sonarsim.load_scenario and sonarsim.parse_scenario read either kind)"
        )
    return parse_line_tables(raw, name=name, base_dir=base_dir, accept_renamed=accept_renamed)


def parse_line_tables(raw, *, name="scenario", base_dir=None, accept_renamed=False):
    """A :class:`Scenario` from TOML tables ``raw`` (a dict) whose seabed kind is "line";
    arguments as :func:`parse_line_scenario`."""

    def renamed(table, section):
        section = _renamed(table, section) if accept_renamed else section
        old = [f"{table}.{k}" for k in sorted(section) if f"{table}.{k}" in RENAMED_KEYS]
        if old:
            raise ScenarioError(f"{old[0]} is now called {RENAMED_KEYS[old[0]]} (in degrees)")
        return section

    scenario_name, tables = split_tables(
        raw, TABLES, name, what="a scenario", accepts=lambda table: f"[{table}]",
        section_hook=renamed,
    )  # fmt: skip
    return Scenario(name=scenario_name, **validate_tables(tables, base_dir=base_dir))
