"""The six tables of a scenario file, each key declared once (see scenario.schema); the
[imaging] table is in scenario.imaging_table.

The defaults are the paper's mission, or this project's choice where the paper is silent
(docs/model.md). The checks that need more than one key are in scenario.line_rules.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from dyncov.config import TARGET_SELECTIONS, ControllerConfig
from dyncov.laws.table import laws_for
from sonarsim.acoustics.array import LineArray
from sonarsim.scenario.imaging_table import ImagingConfig, key_value
from sonarsim.scenario.kinds import SEABED_KINDS
from sonarsim.scenario.schema import field_default, key, law_docs
from sonarsim.seabed.shapes import SEABED_SHAPES, elevation

if TYPE_CHECKING:
    import numpy as np
    from numpy.typing import ArrayLike

MAX_VEHICLES = 100
"""Largest fleet: the figures draw every vehicle's trace, and T x N of four arrays is kept."""

MAX_RECORDED_VALUES = 1.6e8
"""Largest steps x vehicles of a mission (4 GB of recorded positions, controls, modes and
targets at 25 B each)."""


def _array(name):  # each shared default is the library class's own: one definition
    return field_default(LineArray, name)


def _control(name):
    return field_default(ControllerConfig, name)


@dataclass(frozen=True)
class SeabedConfig:
    """The domain D, the seabed curve under the line (paper §5: the V, slope 2.5, 20 m).
    Shapes (x0 = origin, z0 = elevation): v z0 + slope |x - x0|; flat z0; slope
    z0 + slope (x - x0); step z0, and z0 + step_height from x0 on; sine
    z0 + amplitude sin(2 pi (x - x0) / wavelength); profile straight lines through points (x, z)
    given in the table or in a CSV, NPY or netCDF file.

    Attributes
    ----------
    kind : str
        line: this table, a seabed curve under the line; "surface": a planar survey (its own tables:
        The plane, below) (default "line"; one of line, surface).
    shape : str
        The seabed's shape (default "v"; one of v, flat, slope, step, sine, profile).
    slope : float
        v, slope: dz/dx (v: negative for a ridge) (m/m; default 2.5; a finite number).
    elevation : float
        z0: v apex, flat depth, slope at x0, step's low side, sine mean (m; default 0; a finite
        number).
    origin : float
        x0: v apex, slope reference, step edge, sine zero (m; default 0; a finite number).
    step_height : float
        step: rise at x0 (negative: a drop) (m; default 1; a finite number).
    amplitude : float
        sine: amplitude (m; default 1; a finite number).
    wavelength : float
        sine: wavelength (m; default 10; a finite number > 0).
    points : tuple of (float, float) or None
        profile: the seabed's vertices (joined by straight lines) (m; default none; profile only; >=
        2 finite pairs, x strictly increasing).
    file : str or None
        profile: a file of vertices, relative to the scenario file (the run file keeps the points)
        (default none; profile only, instead of points; .csv/.txt (x, z columns), .npy (n, 2) or
        .nc).
    center : float
        The domain's middle (m; default 0 (profile: the middle of its points); a finite number).
    length : float
        The domain's length l: D spans center +- l/2 (m; default 20 (profile: the longest span
        around center within its points); > 0; profile: the domain lies within the points' x span).
    n_points : int
        Domain points (trapezoid weights) (a count; default 2001; an integer >= 3 and <=
        10,000,000).
    """

    kind: str = key(
        "line", kind="choice", choices=SEABED_KINDS,
        doc='line: this table, a seabed curve under the line; "surface": a planar survey '
        "(its own tables: The plane, below)",
    )  # fmt: skip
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
    def x_start(self) -> float:
        """The domain's left end, m."""
        return self.center - 0.5 * self.length

    @property
    def x_end(self) -> float:
        """The domain's right end, m."""
        return self.center + 0.5 * self.length

    def elevation_at(self, x: ArrayLike) -> np.ndarray:
        """Seabed elevation z_b(x), m.

        Parameters
        ----------
        x : array_like
            Horizontal positions, m, any shape.

        Returns
        -------
        ndarray
            z_b at each x, m, of x's shape.
        """
        return elevation(self, x)


@dataclass(frozen=True)
class FleetConfig:
    """The vehicles and their line z = line_height (default 30 m: not in the paper).

    Attributes
    ----------
    n_vehicles : int
        Vehicles N (a count; default 2; an integer >= 1 and <= 100).
    line_height : float
        The line's height z_line (m; default 30; a finite number above every seabed point).
    line_start : float or None
        The line's left end (m; default the seabed's left end; a finite number).
    line_end : float or None
        The line's right end (m; default the seabed's right end; > fleet.line_start, at most 10,000
        km longer).
    initial_positions : tuple of float or None
        The vehicles' starting positions (m; default uniform random on the line, from the seed; one
        per vehicle, on the line).
    """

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
    """The 40-element line array of paper §5.

    Attributes
    ----------
    n_elements : int
        Array elements N_s (a count; default 40; an integer >= 2 and <= 10,000).
    spacing : float
        Element spacing d (m; default 0.0015; a finite number > 0).
    frequency : float
        Carrier f (Hz; default 500000; a finite number > 0).
    sound_speed : float
        Sound speed c (m/s; default 1500; a finite number > 0).
    steering_angle_deg : float
        The coverage beam's steering from nadir (deg; default 0; a finite number >= -89 and <= 89).
    """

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
    """Controller gains and switching rules (paper §4; docs/model.md §3).

    Attributes
    ----------
    c_star : float
        Required coverage C* (units of P) (default 6000; a finite number > 0).
    exponent : float
        Penalty exponent n (dimensionless; default 2; a finite number > 1).
    nominal_gain : float
        k of law (7) (m/s; default 0.05; a finite number > 0).
    perturbation_gain : float
        k-bar of law (8) (1/s; default 0.05; a finite number > 0).
    saturate : bool
        Clip ``abs(u)`` to max_speed (false: the literal laws) (default true; true or false).
    max_speed : float
        Speed limit (m/s; default 2; a finite number > 0).
    stall_speed : float
        a slower nominal command has stalled (m/s; default 0.001; a finite number >= 0).
    footprint_fraction : float
        Footprint W: rate >= this x peak rate (a fraction; default 0.5; a finite number > 0 and <=
        0.999).
    target_selection : str
        paper: nearest; fleet_aware skips claimed points (default "nearest"; one of nearest,
        fleet_aware).
    claim_radius : float
        fleet_aware: radius of a claim (m; default 1; a finite number >= 0).
    law : str
        paper: the paper's laws (7) and (8), switched by the supervisor (§4); front: this project's
        coverage-front law, not the paper's (dyncov.laws.front) (default "paper"; one of paper,
        front).
    coverage_margin : float
        front: aim at C* (1 + margin) (a fraction; default 0.01; a finite number >= 0 and <= 1).
    min_separation : float
        front: least gap between vehicles (m; default 0.2; a finite number >= 0).
    failures : tuple of (int, float)
        Vehicles lost at those times (vehicle index, s; default []; vehicle index 0..N-1 listed
        once, time >= 0).
    stalls : tuple of (int, float, float)
        Vehicles held still from start to end (vehicle index, s, s; default []; vehicle index
        0..N-1, 0 <= start < end, one vehicle's windows apart).
    """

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
        choices=laws_for("line"),
        doc=law_docs("line"),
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
    stalls: tuple = key(
        _control("stalls"), kind="custom", type_text="list of [vehicle, start, end]",
        unit="–, s, s", rule="vehicle index 0..N-1, 0 <= start < end, one vehicle's windows apart",
        doc="vehicles held still from start to end",
    )  # fmt: skip


@dataclass(frozen=True)
class SimulationConfig:
    """Time stepping (defaults: dt = 0.01 s, not in the paper).

    Attributes
    ----------
    time_step : float
        Euler step dt (s; default 0.01; a finite number > 0 and <= 10).
    duration : float
        Time limit (the run stops at e = 0) (s; default 1200; > simulation.time_step; at most 5e7
        steps, and steps x vehicles <= 1.6e8).
    snapshot_interval : float
        P kept every ... (s; default 5; a finite number > 0).
    """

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
        _control("duration"), kind="real", unit="s", low=key_value("simulation.time_step"),
        low_open=True,
        rule="> simulation.time_step; at most 5e7 steps, and steps x vehicles <= 1.6e8",
        doc="time limit (the run stops at e = 0)",
    )  # fmt: skip
    snapshot_interval: float = key(
        5.0, kind="real", unit="s", low=0.0, low_open=True, doc="P kept every ..."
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
TABLE_DOCS = {  # each table's description: its docstring before the Attributes (the keys)
    name: " ".join(cls.__doc__.partition("\n    Attributes\n")[0].split())
    for name, cls in TABLES.items()
}
