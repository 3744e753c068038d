"""The checks of scenario keys that need more than one rule (see scenario.line_tables).

A key whose default or bounds depend on other keys (a profile's domain, the fleet's line above
the seabed, a failure's vehicle index, the steering fan, the recorded trace size) is checked
here; every other key by its metadata alone (scenario.schema). ``validate_tables`` checks the
tables in the order these rules need: the seabed before the fleet's line, the sensor before the
imaging band.
"""

import math
import os
from pathlib import Path

import numpy as np

from sonarsim.checks import is_integer, is_real
from sonarsim.errors import ScenarioError
from sonarsim.scenario.kinds import seabed_kind
from sonarsim.scenario.line_tables import (
    MAX_RECORDED_VALUES,
    ControlConfig,
    FleetConfig,
    ImagingConfig,
    SeabedConfig,
    SensorConfig,
    SimulationConfig,
)
from sonarsim.scenario.schema import check_value, field_default, real_rule, validate_table
from sonarsim.seabed.shapes import checked_points, read_profile_file


def _real(dotted, value):
    return check_value(dotted, value, real_rule(), {})


def _seabed_checks(raw, base_dir):
    shape = raw.get("shape", "v")
    profile = shape == "profile"

    def points(dotted, value, known):
        if value is None:
            return None
        if not profile:
            raise ScenarioError(f'{dotted}: only for seabed.shape = "profile" (shape is {shape!r})')
        if raw.get("file") is not None:
            raise ScenarioError(f"{dotted}: give seabed.points or seabed.file, not both")
        return checked_points(dotted, value)

    def file(dotted, value, known):
        if value is None:
            if profile and known["seabed.points"] is None:
                raise ScenarioError(
                    'seabed.shape = "profile": give its vertices as seabed.points = [[x, z], ...] '
                    'or seabed.file = "profile.csv"'
                )
            return None
        if not isinstance(value, str) or not value.strip():
            raise ScenarioError(f"{dotted} = {value!r}: must be a file path (a string)")
        if not profile:
            raise ScenarioError(f'{dotted}: only for seabed.shape = "profile" (shape is {shape!r})')
        path = Path(value)
        path = path if path.is_absolute() or base_dir is None else Path(base_dir) / path
        known["seabed.points"] = checked_points(dotted, read_profile_file(dotted, path))
        return value

    def center(dotted, value, known):
        if not profile:
            return _real(dotted, field_default(SeabedConfig, "center") if value is None else value)
        first, last = known["seabed.points"][0][0], known["seabed.points"][-1][0]
        if value is None:
            return 0.5 * (first + last)
        value = _real(dotted, value)
        if not first < value < last:
            raise ScenarioError(
                f"{dotted} = {value!r}: must lie within the profile's points [{first:g}, "
                f"{last:g}] m"
            )
        return value

    def length(dotted, value, known):
        meta = SeabedConfig.__dataclass_fields__["length"].metadata
        if not profile:
            default = field_default(SeabedConfig, "length")
            return check_value(dotted, default if value is None else value, meta, known)
        first, last = known["seabed.points"][0][0], known["seabed.points"][-1][0]
        if value is None:
            value = (last - first) - 2.0 * abs(known["seabed.center"] - 0.5 * (first + last))
        value = check_value(dotted, value, meta, known)
        low, high = known["seabed.center"] - 0.5 * value, known["seabed.center"] + 0.5 * value
        tolerance = 1e-9 * max(1.0, abs(first), abs(last))
        if low < first - tolerance or high > last + tolerance:
            raise ScenarioError(
                f"{dotted} = {value!r}: the domain [{low:g}, {high:g}] m reaches beyond the "
                f"profile's points [{first:g}, {last:g}] m"
            )
        return value

    def kind(dotted, value, known):
        if seabed_kind({"seabed": {} if value is None else {"kind": value}}) != "line":
            raise ScenarioError(f'{dotted} = {value!r}: a line scenario has kind "line"')
        return "line"

    return {"kind": kind, "points": points, "file": file, "center": center, "length": length}


def _fleet_checks(raw, seabed):
    def line_start(dotted, value, known):
        return _real(dotted, seabed.x_start if value is None else value)

    def line_end(dotted, value, known):
        end = _real(dotted, seabed.x_end if value is None else value)
        start = known["fleet.line_start"]
        if end <= start:
            raise ScenarioError(
                f"{dotted} = {end!r}: must be greater than fleet.line_start = {start!r}"
            )
        if end - start > 1e7:
            raise ScenarioError(f"{dotted} = {end!r}: the line is longer than 10,000 km")
        return end

    def line_height(dotted, value, known):
        height = _real(
            dotted, field_default(FleetConfig, "line_height") if value is None else value
        )
        x = np.linspace(seabed.x_start, seabed.x_end, seabed.n_points)
        highest = float(np.max(seabed.elevation_at(x)))
        if seabed.points is not None:
            vertices = np.asarray(seabed.points)
            inside = (vertices[:, 0] >= seabed.x_start) & (vertices[:, 0] <= seabed.x_end)
            highest = max(highest, float(np.max(vertices[inside, 1], initial=-np.inf)))
        if highest >= height:
            raise ScenarioError(
                f"{dotted} = {height!r}: the seabed rises to z = {highest:g} m; "
                "the line must lie above every seabed point"
            )
        return height

    def initial_positions(dotted, positions, known):
        if positions is None:
            return None
        n_vehicles = known["fleet.n_vehicles"]
        if not isinstance(positions, (list, tuple)) or len(positions) != n_vehicles:
            raise ScenarioError(
                f"{dotted} = {positions!r}: must be a list of {n_vehicles} positions (m), "
                "one per vehicle"
            )
        positions = tuple(_real(f"{dotted}[{i}]", p) for i, p in enumerate(positions))
        start, end = known["fleet.line_start"], known["fleet.line_end"]
        for i, p in enumerate(positions):
            if not start <= p <= end:
                raise ScenarioError(
                    f"{dotted}[{i}] = {p!r}: vehicle outside the line [{start:g}, {end:g}] m"
                )
        return positions

    return {
        "line_height": line_height,
        "line_start": line_start,
        "line_end": line_end,
        "initial_positions": initial_positions,
    }


def _failures(dotted, value, known):
    value = () if value is None else value
    n_vehicles = known["fleet.n_vehicles"]
    rule = (
        f"must be a list of [vehicle, time] pairs: an integer index from 0 to {n_vehicles - 1} "
        "and a failure time >= 0 s"
    )
    if not isinstance(value, (list, tuple)):
        raise ScenarioError(f"{dotted} = {value!r}: {rule}")
    pairs = []
    for pair in value:
        ok = isinstance(pair, (list, tuple)) and len(pair) == 2
        ok = ok and is_integer(pair[0])
        ok = ok and 0 <= pair[0] < n_vehicles and is_real(pair[1]) and math.isfinite(pair[1])
        if not (ok and pair[1] >= 0):
            raise ScenarioError(f"{dotted} = {value!r}: {rule}")
        pairs.append((int(pair[0]), float(pair[1])))
    if len({p[0] for p in pairs}) != len(pairs):
        raise ScenarioError(f"{dotted} = {value!r}: lists a vehicle twice")
    return tuple(pairs)


def _stalls(dotted, value, known):
    value = () if value is None else value
    n_vehicles = known["fleet.n_vehicles"]
    rule = (
        f"must be a list of [vehicle, start, end] triples: an integer index from 0 to "
        f"{n_vehicles - 1}, then 0 <= start < end in s"
    )
    if not isinstance(value, (list, tuple)):
        raise ScenarioError(f"{dotted} = {value!r}: {rule}")
    triples = []
    for i, triple in enumerate(value):
        ok = isinstance(triple, (list, tuple)) and len(triple) == 3
        ok = ok and is_integer(triple[0]) and 0 <= triple[0] < n_vehicles
        ok = ok and all(is_real(t) and math.isfinite(t) for t in triple[1:])
        if not (ok and 0 <= triple[1] < triple[2]):
            raise ScenarioError(f"{dotted}[{i}] = {triple!r}: {rule}")
        triples.append((int(triple[0]), float(triple[1]), float(triple[2])))
    for vehicle in {t[0] for t in triples}:
        windows = sorted(t[1:] for t in triples if t[0] == vehicle)
        for a, b in zip(windows, windows[1:], strict=False):
            if b[0] < a[1]:
                raise ScenarioError(
                    f"{dotted}: vehicle {vehicle}'s stalls [{a[0]:g}, {a[1]:g}] and "
                    f"[{b[0]:g}, {b[1]:g}] s overlap"
                )
    return tuple(triples)


def _angles(dotted, value, known):
    angles = field_default(ImagingConfig, "angles_deg") if value is None else value
    if not (isinstance(angles, (list, tuple)) and len(angles) == 3):
        raise ScenarioError(f"{dotted} = {angles!r}: must be [start, stop, step] in degrees")

    def real(i, low, high, low_open=False):
        rule = real_rule(low=low, high=high, low_open=low_open)
        return check_value(f"{dotted}[{i}]", angles[i], rule, known)

    start = real(0, -89.0, 89.0)
    stop = real(1, start, 89.0)
    step = real(2, 0.0, 90.0, low_open=True)
    if (stop - start) / step > 2000:
        raise ScenarioError(f"{dotted} = {angles!r}: more than 2000 beams")
    return (start, stop, step)


def _check_recording(known):
    steps = known["simulation.duration"] / known["simulation.time_step"]
    if steps > 5e7:
        raise ScenarioError(
            f"simulation.duration = {known['simulation.duration']!r}: {steps:.3g} steps of "
            f"{known['simulation.time_step']} s is more than 5e7; shorten it or use a longer "
            "time_step"
        )
    n_vehicles = known["fleet.n_vehicles"]
    if steps * n_vehicles > MAX_RECORDED_VALUES:
        raise ScenarioError(
            f"simulation.duration = {known['simulation.duration']!r}: {steps:.3g} steps x "
            f"{n_vehicles} vehicles would record {steps * n_vehicles:.3g} values per trace, more "
            f"than {MAX_RECORDED_VALUES:.3g} (about 4 GB); shorten it, use a longer time_step or "
            "fewer vehicles"
        )


def validate_tables(
    tables: dict[str, dict], *, base_dir: str | os.PathLike | None = None
) -> dict[str, object]:
    """The six validated config objects of raw TOML ``tables`` (a dict per table name).

    Parameters
    ----------
    tables : dict
        Table name -> dict of raw values (absent keys take their defaults).
    base_dir : str or os.PathLike or None
        Where a relative seabed.file is looked for (None: the working folder).

    Returns
    -------
    dict
        Table name -> config object (SeabedConfig, FleetConfig, SensorConfig, ControlConfig,
        SimulationConfig, ImagingConfig).

    Raises
    ------
    ScenarioError
        A bad value, or a rule between keys broken.
    """
    known = {}
    seabed = validate_table(
        "seabed", SeabedConfig, tables["seabed"], known, _seabed_checks(tables["seabed"], base_dir)
    )
    sensor = validate_table("sensor", SensorConfig, tables["sensor"], known)
    simulation = validate_table("simulation", SimulationConfig, tables["simulation"], known)
    fleet = validate_table(
        "fleet", FleetConfig, tables["fleet"], known, _fleet_checks(tables["fleet"], seabed)
    )
    _check_recording(known)
    control = validate_table(
        "control",
        ControlConfig,
        tables["control"],
        known,
        {"failures": _failures, "stalls": _stalls},
    )
    imaging = validate_table(
        "imaging", ImagingConfig, tables["imaging"], known, {"angles_deg": _angles}
    )
    return {
        "seabed": seabed,
        "fleet": fleet,
        "sensor": sensor,
        "control": control,
        "simulation": simulation,
        "imaging": imaging,
    }
