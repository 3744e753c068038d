"""The tables of a planar scenario file (``[seabed] kind = "surface"``), each key declared once
(see scenario.schema); the checks that need more than one key are in scenario.plane.

A planar scenario surveys a seabed surface z_b(x, y) with a fleet in the plane z = line_height
(docs/model.md §6): the lane law (dyncov.laws.lanes) or the planned lawnmower on the windowed Mills
cross, the coverage checked on the full sensor model, then pings along the recorded tracks,
the gridded bathymetry and the OpenCV mosaics (sonarsim.missions.plane). Defaults: a 20 m x
20 m square with a 4 m seamount 25 m below the vehicles, two vehicles, C* = 1500 (none of it
is in the paper, which stays on the line).
"""

from dataclasses import dataclass

from dyncov.laws.table import laws_for
from sonarsim.acoustics.array import LineArray
from sonarsim.ping.modes import MODES
from sonarsim.ping.strip import PROJECTORS
from sonarsim.scenario.imaging_table import key_value
from sonarsim.scenario.kinds import SEABED_KINDS
from sonarsim.scenario.schema import field_default, key, law_docs
from sonarsim.seabed.surfaces import SURFACE_SHAPES

MAX_PLANAR_VEHICLES = 64
MAX_SURFACE_POINTS = 4_000_000
"""Largest surface grid (2000 x 2000 cells: the controller keeps P, its gradient and the
footprints per point, about 0.5 GB)."""


def _array(name):
    return field_default(LineArray, name)


@dataclass(frozen=True)
class SurfaceSeabedConfig:
    """The seabed surface z_b(x, y): an analytic shape on a square grid, or a bathymetry grid
    read from a file. Shapes (x0, y0 = origin, z0 = elevation): flat z0; slope
    z0 + g_x (x - x0) + g_y (y - y0); v (the paper's V extruded along y) z0 + slope |x - x0|;
    seamount z0 + height exp(-r^2 / (2 width^2)), r the distance from (x0, y0).

    Attributes
    ----------
    kind : str
        "surface" for a planar survey (this table); "line" is the 1-D seabed above (default "line";
        one of line, surface).
    shape : str
        The surface's shape (default "seamount"; one of flat, slope, v, seamount).
    elevation : float
        z0: the shape's base level (m; default 5; a finite number).
    origin : tuple of (float, float)
        (x0, y0): the V's axis, the slope's reference, the seamount's top (m; default [0, 0]; two
        finite numbers).
    slope : float
        v: dz/dx either side of the axis (m/m; default 0.3; a finite number; v only).
    gradient : tuple of (float, float)
        slope: dz/dx and dz/dy (m/m; default [0.05, 0]; two finite numbers; slope only).
    height : float
        seamount: its height h (m; default 4; a finite number; seamount only).
    width : float
        seamount: its width w (m; default 3; > 0; seamount only).
    size : tuple of (float, float)
        The surveyed rectangle, centred on center (m; default [20, 20]; two numbers > 0; not with
        seabed.file).
    center : tuple of (float, float)
        The rectangle's centre (m; default [0, 0]; two finite numbers; not with seabed.file).
    cell : float
        Grid spacing of the surface (the controller's points; the grid is the whole cells that fit
        in size, centred on center) (m; default 0.25; > 0; not with seabed.file; at most 4,000,000
        grid points).
    file : str or None
        a bathymetry grid, relative to the scenario file: its grid is the surface, its georeference
        places the GeoTIFF (default none; a .tif/.tiff (band 1) or .nc grid in projected metres,
        instead of the shape).
    variable : str or None
        The netCDF variable of the grid (default the file's one 2-D grid; seabed.file .nc only).
    positive_down : bool
        The file holds depths (positive down), not elevations (default false; true or false).
    """

    kind: str = key(
        "line", kind="choice", choices=SEABED_KINDS,
        doc='"surface" for a planar survey (this table); "line" is the 1-D seabed above',
    )  # fmt: skip
    shape: str = key("seamount", kind="choice", choices=SURFACE_SHAPES, doc="the surface's shape")
    elevation: float = key(5.0, kind="real", unit="m", doc="z0: the shape's base level")
    origin: tuple = key(
        (0.0, 0.0), kind="custom", unit="m", type_text="[x, y]", rule="two finite numbers",
        doc="(x0, y0): the V's axis, the slope's reference, the seamount's top",
    )  # fmt: skip
    slope: float = key(0.3, kind="real", rule="a finite number; v only",
                       doc="v: dz/dx either side of the axis")  # fmt: skip
    gradient: tuple = key(
        (0.05, 0.0), kind="custom", type_text="[g_x, g_y]", rule="two finite numbers; slope only",
        doc="slope: dz/dx and dz/dy",
    )  # fmt: skip
    height: float = key(4.0, kind="real", unit="m", rule="a finite number; seamount only",
                        doc="seamount: its height h")  # fmt: skip
    width: float = key(
        3.0, kind="real", unit="m", low=0.0, low_open=True, rule="> 0; seamount only",
        doc="seamount: its width w",
    )  # fmt: skip
    size: tuple = key(
        (20.0, 20.0), kind="custom", unit="m", type_text="[length x, length y]",
        rule="two numbers > 0; not with seabed.file",
        doc="the surveyed rectangle, centred on center",
    )  # fmt: skip
    center: tuple = key(
        (0.0, 0.0), kind="custom", unit="m", type_text="[x, y]",
        rule="two finite numbers; not with seabed.file", doc="the rectangle's centre",
    )  # fmt: skip
    cell: float = key(
        0.25, kind="real", unit="m", low=0.0, low_open=True,
        rule=f"> 0; not with seabed.file; at most {MAX_SURFACE_POINTS:,} grid points",
        doc="grid spacing of the surface (the controller's points; the grid is the whole cells "
        "that fit in size, centred on center)",
    )  # fmt: skip
    file: str | None = key(
        None, kind="custom", type_text="path", default_text="none",
        rule="a .tif/.tiff (band 1) or .nc grid in projected metres, instead of the shape",
        doc="a bathymetry grid, relative to the scenario file: its grid is the surface, its "
        "georeference places the GeoTIFF",
        compare=False,
    )  # fmt: skip
    variable: str | None = key(
        None, kind="custom", type_text="string", default_text="the file's one 2-D grid",
        rule="seabed.file .nc only", doc="the netCDF variable of the grid",
    )  # fmt: skip
    positive_down: bool = key(
        False, kind="boolean", doc="the file holds depths (positive down), not elevations"
    )


@dataclass(frozen=True)
class PlanarFleetConfig:
    """The vehicles in the plane z = line_height.

    Attributes
    ----------
    n_vehicles : int
        Vehicles N (a count; default 2; an integer >= 1 and <= 64).
    line_height : float
        The vehicles' plane z (m; default 30; a finite number above every seabed point).
    min_separation : float
        d_min: the least distance between two vehicles (0: no collision avoidance) (m; default 2; a
        finite number >= 0).
    margin : float
        How far beyond the surface's edge the vehicles may go (m; default 3; a finite number >= 0).
    initial_positions : tuple of (float, float) or None
        The vehicles' starting positions, in the surface's local frame (a file's: (0, 0) at its
        south-west pixel centre) (m; default uniform random on the surface, d_min apart, from the
        seed; one pair per vehicle, inside the surface grown by margin, d_min apart).
    """

    n_vehicles: int = key(2, kind="integer", low=1, high=MAX_PLANAR_VEHICLES, doc="vehicles N")
    line_height: float = key(
        30.0, kind="real", unit="m", rule="a finite number above every seabed point",
        doc="the vehicles' plane z",
    )  # fmt: skip
    min_separation: float = key(
        2.0, kind="real", unit="m", low=0.0,
        doc="d_min: the least distance between two vehicles (0: no collision avoidance)",
    )  # fmt: skip
    margin: float = key(
        3.0, kind="real", unit="m", low=0.0,
        doc="how far beyond the surface's edge the vehicles may go",
    )  # fmt: skip
    initial_positions: tuple | None = key(
        None, kind="custom", unit="m", type_text="list of [x, y]",
        default_text="uniform random on the surface, d_min apart, from the seed",
        rule="one pair per vehicle, inside the surface grown by margin, d_min apart",
        doc="the vehicles' starting positions, in the surface's local frame (a file's: "
        "(0, 0) at its south-west pixel centre)",
    )  # fmt: skip


@dataclass(frozen=True)
class PlanarSensorConfig:
    """The Mills cross (docs/model.md §6): the paper's 40-element array across track receives, a
    projector of the same elements along track transmits.

    Attributes
    ----------
    n_elements : int
        Elements of each array (a count; default 40; an integer >= 2 and <= 10,000).
    spacing : float
        Element spacing d (m; default 0.0015; a finite number > 0).
    frequency : float
        Carrier f (Hz; default 500000; a finite number > 0).
    sound_speed : float
        Sound speed c (m/s; default 1500; a finite number > 0).
    swath_deg : float
        beta_max: the swath's half-angle from nadir (deg; default 60; a finite number > 0 and <=
        89).
    """

    n_elements: int = key(
        _array("n_elements"), kind="integer", low=2, high=10_000,
        doc="elements of each array",
    )  # fmt: skip
    spacing: float = key(
        _array("spacing"), kind="real", unit="m", low=0.0, low_open=True, doc="element spacing d"
    )
    frequency: float = key(
        _array("frequency"), kind="real", unit="Hz", low=0.0, low_open=True, doc="carrier f"
    )
    sound_speed: float = key(
        _array("sound_speed"), kind="real", unit="m/s", low=0.0, low_open=True,
        doc="sound speed c",
    )  # fmt: skip
    swath_deg: float = key(
        60.0, kind="real", unit="deg", low=0.0, low_open=True, high=89.0,
        doc="beta_max: the swath's half-angle from nadir",
    )  # fmt: skip


@dataclass(frozen=True)
class PlanarControlConfig:
    """The coverage goal and the law (a row of dyncov.laws.table that runs on the plane;
    --strategy lawnmower runs the planned boustrophedon instead).

    Attributes
    ----------
    c_star : float
        Required coverage C* (units of P; default 1500; a finite number > 0).
    law : str
        paper: the paper's laws (7) and (8), switched by the supervisor (§4); lanes: the front law
        carried to the plane: lanes, blocks, paced sweeps (dyncov.laws.lanes) (default "lanes"; one
        of paper, lanes).
    max_speed : float
        Speed limit u_max (m/s; default 2; a finite number > 0).
    """

    c_star: float = key(1500.0, kind="real", low=0.0, low_open=True, doc="required coverage C*")
    law: str = key("lanes", kind="choice", choices=laws_for("plane"), doc=law_docs("plane"))
    max_speed: float = key(
        2.0, kind="real", unit="m/s", low=0.0, low_open=True, doc="speed limit u_max"
    )


@dataclass(frozen=True)
class PlanarSimulationConfig:
    """Time stepping.

    Attributes
    ----------
    time_step : float
        Euler step dt (s; default 0.1; a finite number > 0 and <= 10).
    duration : float
        Time limit (the run stops at e = 0) (s; default 7200; > simulation.time_step, at most 1e7
        steps).
    lower_bound : bool
        Compute the dual dwell-time bound (dyncov.dose.plane; minutes on a 100 m square) (default
        true; true or false).
    """

    time_step: float = key(
        0.1, kind="real", unit="s", low=0.0, low_open=True, high=10.0, doc="Euler step dt"
    )
    duration: float = key(
        7200.0, kind="real", unit="s", low=key_value("simulation.time_step"), low_open=True,
        rule="> simulation.time_step, at most 1e7 steps", doc="time limit (the run stops at e = 0)",
    )  # fmt: skip
    lower_bound: bool = key(
        True, kind="boolean",
        doc="compute the dual dwell-time bound (dyncov.dose.plane; minutes on a 100 m square)",
    )  # fmt: skip


@dataclass(frozen=True)
class PlanarImagingConfig:
    """Pings along the recorded tracks, after the coverage mission (the controller knows the
    surface), gridded and mosaicked.

    Attributes
    ----------
    mode : str
        baseband, beam: eq. 2 beams (fast); signal, iq: element signals (default "baseband"; one of
        signal, iq, beam, baseband).
    ping_interval : float
        Each vehicle pings every ... (s; default 2; >= simulation.time_step; at most 1,000,000 pings
        over simulation.duration).
    cell : float
        Cells of the gridded bathymetry (m; default 0.5; > 0; at most 4,000,000 cells on the
        surface).
    mosaic_resolution : float
        Mosaic pixels (m; default 0.25; > 0; at most 100,000,000 pixels on the surface).
    projector : str
        The along-track projector's pattern: at the carrier per scatterer, or over the pulse's
        band by 8 sub-arrays (8x the scatterers) (default "carrier"; one of carrier,
        broadband).
    along_track_nulls : int
        Scatterers out to this null of the transmit beam along track (1: the main lobe; more:
        its sidelobes too, about 10 % of the echo power) (default 1; 1-10).
    """

    mode: str = key(
        "baseband", kind="choice", choices=MODES,
        doc="baseband, beam: eq. 2 beams (fast); signal, iq: element signals",
    )  # fmt: skip
    ping_interval: float = key(
        2.0, kind="real", unit="s", low=0.0, low_open=True,
        rule=">= simulation.time_step; at most 1,000,000 pings over simulation.duration",
        doc="each vehicle pings every ...",
    )  # fmt: skip
    cell: float = key(
        0.5, kind="real", unit="m", low=0.0, low_open=True,
        rule=f"> 0; at most {MAX_SURFACE_POINTS:,} cells on the surface",
        doc="cells of the gridded bathymetry",
    )  # fmt: skip
    mosaic_resolution: float = key(
        0.25, kind="real", unit="m", low=0.0, low_open=True,
        rule="> 0; at most 100,000,000 pixels on the surface", doc="mosaic pixels",
    )  # fmt: skip
    projector: str = key(
        "carrier", kind="choice", choices=PROJECTORS,
        doc="the along-track projector's pattern: at the carrier per scatterer, or over the "
        "pulse's band by 8 sub-arrays (8x the scatterers)",
    )  # fmt: skip
    along_track_nulls: int = key(
        1, kind="integer", low=1, high=10,
        doc="scatterers out to this null of the transmit beam along track (1: the main lobe; "
        "more: its sidelobes too, about 10 % of the echo power)",
    )  # fmt: skip


PLANAR_TABLES = {
    "seabed": SurfaceSeabedConfig,
    "fleet": PlanarFleetConfig,
    "sensor": PlanarSensorConfig,
    "control": PlanarControlConfig,
    "simulation": PlanarSimulationConfig,
    "imaging": PlanarImagingConfig,
}
PLANAR_TABLE_DOCS = {  # each table's description: its docstring before the Attributes
    name: " ".join(cls.__doc__.partition("\n    Attributes\n")[0].split())
    for name, cls in PLANAR_TABLES.items()
}
