"""Line scenarios (the paper's 1-D case): TOML files that describe a mission, validated when
loaded (sonarsim.scenario.load reads either kind).

A scenario has six tables, [seabed], [fleet], [sensor], [control], [simulation] and
[imaging], every key optional. Each key is declared once in ``line_tables`` with its
default, unit and rule; the reference of every key is docs/scenario_keys.md (``sonarsim
keys`` prints it). Any bad value raises ScenarioError naming the key, the value and what
would be valid.
"""

from __future__ import annotations

import dataclasses
import math
import os
import tomllib
from dataclasses import dataclass

import numpy as np

from dyncov import ControllerConfig, Domain
from sonarsim.acoustics.array import LineArray
from sonarsim.coverage.beam_pattern import BeamPatternSensor
from sonarsim.coverage.imaging import ImagingSensor, vehicle_frame_grid
from sonarsim.errors import ScenarioError
from sonarsim.products.range_image import ImageGrid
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
from sonarsim.scenario.schema import split_tables, toml_text
from sonarsim.seabed.scatterers import seabed_scatterers


@dataclass(frozen=True)
class Scenario:
    """A validated mission description; build it with load_scenario or parse_scenario.

    Every key of the six tables is declared in ``line_tables`` (and ``imaging_table``) with
    its default, unit and rule; docs/scenario_keys.md lists them.

    Attributes
    ----------
    name : str
        The scenario's name (figures, run files).
    seabed : SeabedConfig
        The ``[seabed]`` table: the domain D and the seabed curve under the line, m.
    fleet : FleetConfig
        The ``[fleet]`` table: the vehicles and their line z = line_height, m.
    sensor : SensorConfig
        The ``[sensor]`` table: the line array (elements, spacing m, carrier Hz, sound speed
        m/s, steering deg).
    control : ControlConfig
        The ``[control]`` table: the controller's gains and switching rules.
    simulation : SimulationConfig
        The ``[simulation]`` table: time stepping, s.
    imaging : ImagingConfig
        The ``[imaging]`` table: imaging in the loop (off by default: ``ImagingConfig()``).
    """

    name: str
    seabed: SeabedConfig
    fleet: FleetConfig
    sensor: SensorConfig
    control: ControlConfig
    simulation: SimulationConfig
    imaging: ImagingConfig = ImagingConfig()

    kind = "line"
    """The mission kind (vehicles on a line), as dyncov.laws.table.KINDS names it."""

    def domain(self) -> Domain:
        """The seabed as a dyncov.Domain (trapezoid weights, phi = 1).

        Returns
        -------
        dyncov.Domain
            ``seabed.n_points`` points from ``seabed.x_start`` to ``seabed.x_end`` (m) with
            the seabed's elevation z_b(x), m.
        """
        x = np.linspace(self.seabed.x_start, self.seabed.x_end, self.seabed.n_points)
        return Domain(x, self.seabed.elevation_at(x))

    def line_array(self) -> LineArray:
        """The vehicles' LineArray.

        Returns
        -------
        LineArray
            The ``[sensor]`` table's elements, spacing (m), frequency (Hz) and sound speed
            (m/s).
        """
        s = self.sensor
        return LineArray(s.n_elements, s.spacing, s.frequency, s.sound_speed)

    def coverage_sensor(self) -> BeamPatternSensor:
        """The beam-pattern sensor model of the coverage controller.

        Returns
        -------
        BeamPatternSensor
            The line array at ``fleet.line_height`` (m), steered by
            ``sensor.steering_angle_deg`` (deg).
        """
        return BeamPatternSensor(
            self.line_array(),
            line_height=self.fleet.line_height,
            steering_angle=math.radians(self.sensor.steering_angle_deg),
        )

    def imaging_sensor(self, seed: int) -> ImagingSensor:
        """The ImagingSensor of this scenario (``[imaging] enabled``): the controller's sensor
        when it images in the loop.

        Parameters
        ----------
        seed : int
            The speckle is drawn from it (a stream apart from the initial positions').

        Returns
        -------
        ImagingSensor
            Point scatterers on the true seabed, the ping configuration, the profile's cells,
            the prior elevation, the mosaic's grid and the conservative crediting of
            ``[imaging]``.
        """
        imaging = self.imaging
        array = self.line_array()
        rng = np.random.default_rng([seed, 1])
        seabed = self.seabed
        scatterers = seabed_scatterers(
            (seabed.x_start - 0.5, seabed.x_end + 0.5),
            seabed.elevation_at,
            spacing=imaging.scatterer_spacing,
            rng=rng,
        )
        config = imaging.ping_config()
        n_cells = max(1, int(round(seabed.length / imaging.cell_size)))
        z_low = float(np.min(seabed.elevation_at(np.linspace(seabed.x_start, seabed.x_end, 1001))))
        mosaic_grid = ImageGrid.covering(
            (self.fleet.line_start - 2.0, self.fleet.line_end + 2.0),
            (
                min(z_low, self.fleet.line_height - imaging.max_range) - 1.0,
                self.fleet.line_height,
            ),
            imaging.mosaic_resolution,
        )
        return ImagingSensor(
            scatterers,
            array=array,
            ping_config=config,
            line_height=self.fleet.line_height,
            ping_every=max(1, int(round(imaging.ping_interval / self.simulation.time_step))),
            cell_edges=np.linspace(seabed.x_start, seabed.x_end, n_cells + 1),
            prior_elevation=imaging.prior_elevation,
            rng=rng,
            mosaic_grid=mosaic_grid,
            local_grid=vehicle_frame_grid(config, imaging.mosaic_resolution),
            store_envelopes=imaging.store_envelopes,
            steering_angle=math.radians(self.sensor.steering_angle_deg),
            depth_margin=imaging.depth_margin if imaging.conservative_credit else None,
        )

    def controller_config(self) -> ControllerConfig:
        """The dyncov.ControllerConfig of this scenario.

        Returns
        -------
        dyncov.ControllerConfig
            The ``[control]`` gains and rules (max_speed None unless ``control.saturate``),
            the ``[simulation]`` time step and duration (s) and the fleet's line ends (m).
        """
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
            stalls=c.stalls,
            time_step=self.simulation.time_step,
            duration=self.simulation.duration,
            line_start=self.fleet.line_start,
            line_end=self.fleet.line_end,
        )

    def initial_positions(self, seed: int) -> np.ndarray:
        """Initial vehicle positions (m): the scenario's, or uniform on the line from ``seed``.

        Parameters
        ----------
        seed : int
            Seeds the uniform draw when the scenario gives no ``fleet.initial_positions``.

        Returns
        -------
        ndarray, shape (N,)
            One position per vehicle on the line, m.
        """
        if self.fleet.initial_positions is not None:
            return np.array(self.fleet.initial_positions, dtype=np.float64)
        rng = np.random.default_rng(seed)
        return rng.uniform(self.fleet.line_start, self.fleet.line_end, self.fleet.n_vehicles)

    def replace(self, **tables: object) -> Scenario:
        """A copy with some tables replaced, re-validated (e.g. ``control=...``).

        Each keyword is a table's name (seabed, fleet, sensor, control, simulation, imaging)
        and its value that table's new config object.

        Returns
        -------
        Scenario
            The copy, re-validated as if read from its TOML.

        Raises
        ------
        ScenarioError
            A replaced table holds a bad value.
        """
        return parse_line_scenario(
            _dump_tables(dataclasses.replace(self, **tables)), name=self.name
        )

    def to_toml(self) -> str:
        """The scenario as TOML text, every key written; ``parse_scenario`` reads it back
        equal.

        Returns
        -------
        str
            The TOML text (a profile read from ``seabed.file`` is written as its points).
        """
        return _dump_tables(self)


def _dump_tables(scenario):
    lines = [f"name = {toml_text(scenario.name)}"]
    for table in TABLES:
        lines.append(f"\n[{table}]")
        for field in dataclasses.fields(TABLES[table]):
            value = getattr(getattr(scenario, table), field.name)
            if table == "seabed" and field.name == "file" and value is not None:
                # the points are written below: the TOML stands alone, without the file
                lines.append(f"# points read from file = {toml_text(value)}")
            elif value is not None:
                lines.append(f"{field.name} = {toml_text(value)}")
    return "\n".join(lines) + "\n"


def _renamed(table, section):
    """``section`` with the keys of earlier versions under their new names."""
    out = dict(section)
    for old, new in RENAMED_KEYS.items():
        old_table, _, old_key = old.partition(".")
        if old_table == table and old_key in out:
            out.setdefault(new.partition(".")[2], out.pop(old_key))
    return out


def parse_line_scenario(
    text: str,
    *,
    name: str = "scenario",
    base_dir: str | os.PathLike | None = None,
    accept_renamed: bool = False,
) -> Scenario:
    """Validate TOML ``text`` into a :class:`Scenario` (a line scenario only: a planar one is
    refused); raise ScenarioError naming what is wrong.

    Parameters
    ----------
    text : str
        The scenario's TOML.
    name : str
        Its name when the text gives none (``name = "..."``).
    base_dir : str or os.PathLike or None
        Where a relative ``seabed.file`` is looked for (None: the working folder).
    accept_renamed : bool
        Read keys of earlier versions under their new names (RENAMED_KEYS), as for the
        scenario stored in an older run file; otherwise such a key is an error that names its
        new name.

    Returns
    -------
    Scenario
        The validated line scenario.

    Raises
    ------
    ScenarioError
        Not TOML, a planar scenario (``seabed.kind = "surface"``), an unknown table or key,
        or a bad value.
    """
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


def parse_line_tables(
    raw: dict,
    *,
    name: str = "scenario",
    base_dir: str | os.PathLike | None = None,
    accept_renamed: bool = False,
) -> Scenario:
    """A :class:`Scenario` from TOML tables ``raw`` (a dict) whose seabed kind is "line";
    arguments as :func:`parse_line_scenario`.

    Parameters
    ----------
    raw : dict
        The scenario's TOML tables, as ``tomllib.loads`` gives them.
    name : str
        Its name when the tables give none.
    base_dir : str or os.PathLike or None
        Where a relative ``seabed.file`` is looked for (None: the working folder).
    accept_renamed : bool
        Read keys of earlier versions under their new names (RENAMED_KEYS); otherwise such a
        key is an error that names its new name.

    Returns
    -------
    Scenario
        The validated line scenario.

    Raises
    ------
    ScenarioError
        An unknown table or key, or a bad value.
    """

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
