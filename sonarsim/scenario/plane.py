"""Planar scenarios: TOML files with ``[seabed] kind = "surface"``, validated when loaded and run
by ``sonarsim run`` like the 1-D ones.

The tables and every key's default, unit and rule are in scenario.plane_tables; the reference
is the "The plane" part of docs/scenario_keys.md (``sonarsim keys``). This module holds the
checks that need more than one key (the surface before the fleet's plane, the fleet's
positions against the surface and d_min) and what a scenario builds: the SurfaceDomain, the
deployment, and the sensor, controller settings, workspace and pings of its mission
(sonarsim.missions.plane).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from dyncov import ControllerConfig, PlaneWorkspace
from dyncov.errors import InputError
from sonarsim.acoustics.array import LineArray
from sonarsim.coverage.mills_cross import MillsCrossSensor
from sonarsim.errors import ScenarioError
from sonarsim.ping.strip import gate_for
from sonarsim.scenario.plane_tables import (
    MAX_SURFACE_POINTS,
    PLANAR_TABLES,
    PlanarControlConfig,
    PlanarFleetConfig,
    PlanarImagingConfig,
    PlanarSensorConfig,
    PlanarSimulationConfig,
    SurfaceSeabedConfig,
)
from sonarsim.scenario.schema import (
    check_value,
    field_default,
    real_rule,
    split_tables,
    validate_table,
)
from sonarsim.seabed.bathymetry import read_bathymetry
from sonarsim.seabed.surfaces import analytic_surface

if TYPE_CHECKING:
    from dyncov import SurfaceDomain
    from sonarsim.ping.chain import PingConfig
    from sonarsim.seabed.bathymetry import Georeference

MAX_PLANAR_STEPS = 1e7
MAX_PINGS = 1_000_000
MAX_MOSAIC_PIXELS = 100_000_000  # sonarsim.products.SwathMosaic's
DEPLOYMENT_TRIES = 100_000
SHAPE_KEYS = {"slope": "v", "gradient": "slope", "height": "seamount", "width": "seamount"}
"""The [seabed] keys of one analytic shape each."""


@dataclass(frozen=True)
class PlanarScenario:
    """A validated planar survey; build it with sonarsim.load_scenario or parse_scenario.
    ``surface`` is the SurfaceDomain the scenario describes, ``georeference`` the file's
    placement (None for an analytic shape), ``text`` the TOML it was read from.

    Attributes
    ----------
    name : str
        The scenario's name (figures, run files).
    seabed : SurfaceSeabedConfig
        The ``[seabed]`` table (``kind = "surface"``): an analytic shape or a bathymetry
        file, m.
    fleet : PlanarFleetConfig
        The ``[fleet]`` table: the vehicles in the plane z = line_height, m.
    sensor : PlanarSensorConfig
        The ``[sensor]`` table: the Mills cross (elements, spacing m, carrier Hz, sound
        speed m/s, swath deg).
    control : PlanarControlConfig
        The ``[control]`` table: the coverage goal C*, the law and the speed limit, m/s.
    simulation : PlanarSimulationConfig
        The ``[simulation]`` table: time stepping, s, and the lower bound.
    imaging : PlanarImagingConfig
        The ``[imaging]`` table: the pings along the tracks and the products' cells, m.
    surface : dyncov.SurfaceDomain
        The seabed surface the scenario describes (grid in m, z up).
    georeference : Georeference or None
        The file's placement of the local frame (sonarsim.seabed.bathymetry); None for an
        analytic shape.
    text : str
        The TOML the scenario was read from.
    """

    name: str
    seabed: SurfaceSeabedConfig
    fleet: PlanarFleetConfig
    sensor: PlanarSensorConfig
    control: PlanarControlConfig
    simulation: PlanarSimulationConfig
    imaging: PlanarImagingConfig
    surface: object
    georeference: object
    text: str

    def arrays(self) -> tuple[LineArray, LineArray]:
        """The Mills cross's receive and transmit LineArray (the same elements).

        Returns
        -------
        tuple of (LineArray, LineArray)
            The receive array (across track) and the transmit array (along track): one
            object, the ``[sensor]`` elements, spacing (m), frequency (Hz) and sound speed
            (m/s).
        """
        s = self.sensor
        array = LineArray(s.n_elements, s.spacing, s.frequency, s.sound_speed)
        return array, array

    def initial_positions(self, seed: int) -> np.ndarray:
        """(N, 2) m: the scenario's, or uniform on the surface, d_min apart, from ``seed``.

        Parameters
        ----------
        seed : int
            Seeds the uniform draw when the scenario gives no ``fleet.initial_positions``.

        Returns
        -------
        ndarray, shape (N, 2)
            One (x, y) position per vehicle, m.

        Raises
        ------
        ScenarioError
            No random deployment d_min apart fits the surface (after DEPLOYMENT_TRIES
            draws).
        """
        if self.fleet.initial_positions is not None:
            return np.array(self.fleet.initial_positions, dtype=np.float64)
        x_min, x_max, y_min, y_max = self.surface.bounds
        rng = np.random.default_rng(seed)
        positions = []
        for _ in range(DEPLOYMENT_TRIES):
            candidate = rng.uniform((x_min, y_min), (x_max, y_max))
            if all(np.hypot(*(candidate - p)) >= self.fleet.min_separation for p in positions):
                positions.append(candidate)
                if len(positions) == self.fleet.n_vehicles:
                    return np.array(positions)
        raise ScenarioError(
            f"fleet.n_vehicles = {self.fleet.n_vehicles}: no random deployment "
            f"{self.fleet.min_separation:g} m apart fits the surface; give fewer vehicles or "
            "fleet.initial_positions"
        )

    kind = "plane"
    """The mission kind (vehicles on the plane), as dyncov.laws.table.KINDS names it."""

    @property
    def frame(self) -> str:
        """Where the survey's local (x, y) lie, in words (a planar run file's ``frame``).

        Returns
        -------
        str
            An analytic surface's local metres; a bathymetry file's, in its CRS; or a
            warning that the file has no CRS, so that its survey is placed on no map.
        """
        if self.seabed.file is None:
            return "local metres of an analytic surface (no CRS)"
        where = f"local metres from the first pixel centre of {self.seabed.file}"
        if self.unplaced:
            return f"{where}, which has NO CRS: the survey and its mosaic are placed on no map"
        return f"{where}, in its CRS"

    @property
    def unplaced(self) -> bool:
        """Whether the surface is a bathymetry file that has no CRS (so its survey is placed
        on no map)."""
        return self.seabed.file is not None and not (self.georeference and self.georeference.crs)

    def coverage_sensor(self) -> MillsCrossSensor:
        """The Mills cross the controller steers by: windowed to the cross of its main lobes
        (``window_nulls=1``), which never credits more than the full model.

        Returns
        -------
        MillsCrossSensor
            At ``fleet.line_height`` (m), with the swath's half-angle ``sensor.swath_deg``
            (deg).
        """
        receive, transmit = self.arrays()
        return MillsCrossSensor(
            line_height=self.fleet.line_height, receive=receive, transmit=transmit,
            swath_deg=self.sensor.swath_deg, window_nulls=1,
        )  # fmt: skip

    def controller_config(self) -> ControllerConfig:
        """The dyncov.ControllerConfig of this survey (its ``[control] law``).

        Returns
        -------
        dyncov.ControllerConfig
            C*, the law, the speed limit (m/s), the time step and the duration (s).
        """
        return ControllerConfig(
            c_star=self.control.c_star, max_speed=self.control.max_speed,
            time_step=self.simulation.time_step, duration=self.simulation.duration,
            law=self.control.law,
        )  # fmt: skip

    def workspace(self) -> PlaneWorkspace:
        """Where the vehicles may go and how close they may come (dyncov.PlaneWorkspace).

        Returns
        -------
        dyncov.PlaneWorkspace
            The margin beyond the surface's edge and the collision distance d_min, m.
        """
        return PlaneWorkspace(
            margin=self.fleet.margin, collision_distance=self.fleet.min_separation
        )

    def ping_config(self) -> PingConfig:
        """The pings' PingConfig: ``[imaging] mode``, the gate reaching the deepest point.

        Returns
        -------
        PingConfig
            The ``[imaging] mode``, with a range gate (m) that reaches the deepest point of
            the surface from ``fleet.line_height``.
        """
        return gate_for(self.surface, self.fleet.line_height, mode=self.imaging.mode)


def _pair(dotted, value, *, positive=False):
    if not (isinstance(value, (list, tuple)) and len(value) == 2):
        raise ScenarioError(f"{dotted} = {value!r}: must be a pair [a, b] of numbers")
    rule = real_rule(low=0.0, low_open=True) if positive else real_rule()
    return tuple(check_value(f"{dotted}[{i}]", v, rule, {}) for i, v in enumerate(value))


def _seabed_checks(raw, base_dir):
    from_file = raw.get("file") is not None
    grid_keys = ("shape", "size", "center", "cell", "origin", "elevation", "slope", "gradient",
                 "height", "width")  # fmt: skip
    if from_file:
        given = [k for k in grid_keys if k in raw]
        if given:
            raise ScenarioError(
                f"seabed.{given[0]}: not with seabed.file (the file's grid is the surface)"
            )
    else:
        for name in ("variable", "positive_down"):
            if name in raw:
                raise ScenarioError(f"seabed.{name}: only with seabed.file (a bathymetry grid)")
        shape = raw.get("shape", field_default(SurfaceSeabedConfig, "shape"))
        for name, owner in SHAPE_KEYS.items():
            if name in raw and shape != owner:
                takes = [k for k, o in SHAPE_KEYS.items() if o == shape]
                raise ScenarioError(
                    f'seabed.{name}: only for shape = "{owner}" (shape {shape!r} takes '
                    + (", ".join(takes) if takes else "no shape key")
                    + ", with elevation and origin)"
                )

    def pair(positive=False):
        def check(dotted, value, known):
            name = dotted.partition(".")[2]
            default = field_default(SurfaceSeabedConfig, name)
            return _pair(dotted, default if value is None else value, positive=positive)

        return check

    def file(dotted, value, known):
        if value is None:
            return None
        if not isinstance(value, str) or not value.strip():
            raise ScenarioError(f"{dotted} = {value!r}: must be a file path (a string)")
        path = Path(value)
        if not path.is_absolute() and base_dir is not None:
            path = Path(base_dir) / path
        known["seabed.file_path"] = path
        return value

    def variable(dotted, value, known):
        if value is not None and not (isinstance(value, str) and value.strip()):
            raise ScenarioError(f"{dotted} = {value!r}: must be a variable name (a string)")
        return value

    return {"origin": pair(), "gradient": pair(), "size": pair(positive=True),
            "center": pair(), "file": file, "variable": variable}  # fmt: skip


def _surface(seabed, known):
    """The SurfaceDomain and Georeference of a validated [seabed] table."""
    if seabed.file is not None:
        try:
            surface, georeference = read_bathymetry(
                known["seabed.file_path"], variable=seabed.variable,
                positive_down=seabed.positive_down,
            )  # fmt: skip
        except InputError as exc:  # sonarsim's and dyncov's (the grid itself)
            raise ScenarioError(f"seabed.file = {seabed.file!r}: {exc}") from None
        if surface.size > MAX_SURFACE_POINTS:
            raise ScenarioError(
                f"seabed.file = {seabed.file!r}: {surface.shape[1]} x {surface.shape[0]} grid "
                f"points, more than {MAX_SURFACE_POINTS:,}; crop or coarsen the grid"
            )
        return surface, georeference
    axes = []
    for i, name in enumerate("xy"):
        count = int(math.floor(seabed.size[i] / seabed.cell + 1e-9)) + 1
        if count < 2:
            raise ScenarioError(
                f"seabed.cell = {seabed.cell!r}: larger than seabed.size's {name} length "
                f"{seabed.size[i]:g} m"
            )
        half = 0.5 * (count - 1) * seabed.cell
        axes.append(seabed.center[i] + np.linspace(-half, half, count))
    if axes[0].size * axes[1].size > MAX_SURFACE_POINTS:
        raise ScenarioError(
            f"seabed.cell = {seabed.cell!r}: {axes[0].size} x {axes[1].size} grid points, more "
            f"than {MAX_SURFACE_POINTS:,}"
        )
    parameters = {"flat": {}, "slope": {"gradient": seabed.gradient}, "v": {"slope": seabed.slope},
                  "seamount": {"height": seabed.height, "width": seabed.width}}  # fmt: skip
    surface = analytic_surface(
        seabed.shape, axes[0], axes[1], elevation=seabed.elevation, origin=seabed.origin,
        **parameters[seabed.shape],
    )  # fmt: skip
    return surface, None


def _fleet_checks(surface):
    def line_height(dotted, value, known):
        height = check_value(
            dotted,
            field_default(PlanarFleetConfig, "line_height") if value is None else value,
            real_rule(),
            known,
        )
        highest = float(np.max(surface.z))
        if highest >= height:
            raise ScenarioError(
                f"{dotted} = {height!r}: the seabed rises to z = {highest:g} m; the vehicles' "
                "plane must lie above every seabed point"
            )
        return height

    def initial_positions(dotted, value, known):
        if value is None:
            return None
        n = known["fleet.n_vehicles"]
        if not isinstance(value, (list, tuple)) or len(value) != n:
            raise ScenarioError(
                f"{dotted} = {value!r}: must be a list of {n} pairs [x, y] (m), one per vehicle"
            )
        positions = np.array([_pair(f"{dotted}[{i}]", p) for i, p in enumerate(value)])
        x_min, x_max, y_min, y_max = surface.bounds
        grow = known["fleet.margin"]
        for i, (x, y) in enumerate(positions):
            if not (x_min - grow <= x <= x_max + grow and y_min - grow <= y <= y_max + grow):
                raise ScenarioError(
                    f"{dotted}[{i}] = [{x:g}, {y:g}]: outside the surface [{x_min:g}, {x_max:g}] "
                    f"x [{y_min:g}, {y_max:g}] m grown by fleet.margin = {grow:g} m"
                )
        gaps = np.hypot(*(positions[:, None, :] - positions[None, :, :]).transpose(2, 0, 1))
        gaps[np.diag_indices(n)] = np.inf
        if n > 1 and gaps.min() < known["fleet.min_separation"]:
            i, j = np.unravel_index(np.argmin(gaps), gaps.shape)
            raise ScenarioError(
                f"{dotted}: vehicles {i} and {j} start {gaps[i, j]:.3g} m apart, closer than "
                f"fleet.min_separation = {known['fleet.min_separation']:g} m"
            )
        return tuple(tuple(p) for p in positions.tolist())

    return {"line_height": line_height, "initial_positions": initial_positions}


def parse_planar_scenario(
    raw: dict,
    *,
    name: str = "scenario",
    base_dir: str | os.PathLike | None = None,
    text: str = "",
    surface: tuple[SurfaceDomain, Georeference | None] | None = None,
) -> PlanarScenario:
    """Validate the TOML tables ``raw`` (a dict, seabed.kind = "surface") into a
    PlanarScenario; raise ScenarioError naming what is wrong.

    Parameters
    ----------
    raw : dict
        The scenario's TOML tables, as ``tomllib.loads`` gives them.
    name : str
        Its name when the tables give none.
    base_dir : str or os.PathLike or None
        Where a relative ``seabed.file`` is looked for (None: the working folder).
    text : str
        The TOML text the tables were read from (kept as ``PlanarScenario.text``).
    surface : tuple of (dyncov.SurfaceDomain, Georeference or None), or None
        A (SurfaceDomain, Georeference or None) pair that is the surface, instead of
        building it from ``[seabed]`` (its keys are still checked; a ``file`` is not read):
        a run file's stored grid, so that a survey of a bathymetry file re-runs without the
        file.

    Returns
    -------
    PlanarScenario
        The validated planar survey.

    Raises
    ------
    ScenarioError
        An unknown table or key, a bad value, or limits exceeded (grid points, steps, pings,
        mosaic pixels).
    """
    scenario_name, tables = split_tables(
        raw, PLANAR_TABLES, name, what="a planar scenario",
        accepts=lambda table: f'[{table}] of a planar scenario (seabed.kind = "surface")',
    )  # fmt: skip
    known = {}
    seabed = validate_table(
        "seabed", SurfaceSeabedConfig, tables["seabed"], known,
        _seabed_checks(tables["seabed"], base_dir),
    )  # fmt: skip
    surface, georeference = _surface(seabed, known) if surface is None else surface
    fleet = validate_table(
        "fleet", PlanarFleetConfig, tables["fleet"], known,
        _fleet_checks(surface),
    )  # fmt: skip
    sensor = validate_table("sensor", PlanarSensorConfig, tables["sensor"], known)
    control = validate_table("control", PlanarControlConfig, tables["control"], known)
    simulation = validate_table("simulation", PlanarSimulationConfig, tables["simulation"], known)
    steps = simulation.duration / simulation.time_step
    if steps > MAX_PLANAR_STEPS:
        raise ScenarioError(
            f"simulation.duration = {simulation.duration!r}: {steps:.3g} steps of "
            f"simulation.time_step, more than {MAX_PLANAR_STEPS:.0e}"
        )
    imaging = validate_table("imaging", PlanarImagingConfig, tables["imaging"], known)
    _check_imaging(imaging, surface, fleet, simulation)
    return PlanarScenario(
        scenario_name, seabed, fleet, sensor, control, simulation, imaging, surface,
        georeference, text,
    )  # fmt: skip


def _check_imaging(imaging, surface, fleet, simulation):
    """The products' grids and the number of pings, before anything runs."""
    x_min, x_max, y_min, y_max = surface.bounds
    for name, spacing, limit in (("cell", imaging.cell, MAX_SURFACE_POINTS),
                                 ("mosaic_resolution", imaging.mosaic_resolution,
                                  MAX_MOSAIC_PIXELS)):  # fmt: skip
        count = (math.floor((x_max - x_min) / spacing) + 1) * (
            math.floor((y_max - y_min) / spacing) + 1
        )
        if count > limit:
            raise ScenarioError(
                f"imaging.{name} = {spacing!r}: {count:,} cells on the surface, more than {limit:,}"
            )
    if imaging.ping_interval < simulation.time_step:
        raise ScenarioError(
            f"imaging.ping_interval = {imaging.ping_interval!r}: must be >= simulation.time_step "
            f"= {simulation.time_step!r} s (pings are made at recorded steps)"
        )
    pings = fleet.n_vehicles * simulation.duration / imaging.ping_interval
    if pings > MAX_PINGS:
        raise ScenarioError(
            f"imaging.ping_interval = {imaging.ping_interval!r}: up to {pings:,.0f} pings over "
            f"simulation.duration, more than {MAX_PINGS:,}"
        )
