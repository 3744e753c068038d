"""Scenario loading: every bad value gets one clear error naming the key; fuzzed with hypothesis."""

import math
import tomllib

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import sonarsim
from sonarsim import ScenarioError, load_scenario, parse_scenario
from sonarsim.scenario.line_tables import TABLES


def test_paper_scenario_holds_the_papers_numbers(paper):
    assert paper.fleet.n_vehicles == 2
    assert paper.control.c_star == 6000.0
    assert paper.control.nominal_gain == 0.05
    assert paper.seabed.length == 20.0 and paper.seabed.slope == 2.5
    assert paper.fleet.line_height == 30.0
    s = paper.sensor
    assert (s.n_elements, s.spacing, s.frequency, s.sound_speed) == (40, 1.5e-3, 500e3, 1500.0)
    assert (paper.fleet.line_start, paper.fleet.line_end) == (-10.0, 10.0)
    assert paper.domain().size == 2001


def test_empty_file_is_the_paper_defaults(paper):
    assert parse_scenario("", name="paper") == paper


def test_to_toml_round_trips(paper):
    assert parse_scenario(paper.to_toml()) == paper
    fixed = parse_scenario("[fleet]\ninitial_positions = [-1.5, 2.0]\n")
    assert parse_scenario(fixed.to_toml()) == fixed


@pytest.mark.parametrize(
    "text, key",
    [
        ("[sensor]\nsound_speed = -1500.0", "sensor.sound_speed"),
        ("[sensor]\nn_elements = 1", "sensor.n_elements"),
        ("[sensor]\nn_elements = 4.5", "sensor.n_elements"),
        ("[control]\nc_star = 0.0", "control.c_star"),
        ("[control]\nc_star = -6000.0", "control.c_star"),
        ("[control]\nnominal_gain = nan", "control.nominal_gain"),
        ("[seabed]\nslope = nan", "seabed.slope"),
        ("[seabed]\nlength = inf", "seabed.length"),
        ("[fleet]\ninitial_positions = [-3.0, 12.0]", "fleet.initial_positions[1]"),
        ("[fleet]\ninitial_positions = [0.0]", "fleet.initial_positions"),
        ("[fleet]\nline_height = 20.0", "fleet.line_height"),
        ("[fleet]\nline_start = 5.0\nline_end = 1.0", "fleet.line_end"),
        ("[fleet]\nn_vehicles = 0", "fleet.n_vehicles"),
        ("[control]\ntarget_selection = 'greedy'", "control.target_selection"),
        ("[control]\nsaturate = 'yes'", "control.saturate"),
        ("[simulation]\ntime_step = 0.0", "simulation.time_step"),
        ("[simulation]\nduration = 0.001", "simulation.duration"),
        ("[control]\nspeed = 2.0", "control.speed"),
        ("[sonar]\nn_elements = 40", "sonar"),
        ("name = 3", "name"),
        ("control = 5", "control"),
        ("[sensor]\nn_elements = 99999999999999999999999", "sensor.n_elements"),
        ("[seabed]\nslope = 99999999999999999999999999999999999999999999999999999999999", None),
    ],
)
def test_bad_values_name_the_key(text, key):
    if key is None:  # a huge TOML integer: either rejected or (if finite as float) accepted
        try:
            parse_scenario(text)
        except ScenarioError as exc:
            assert "seabed" in str(exc)
        return
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text)
    message = str(info.value)
    assert key in message
    assert "\n" not in message


def test_unknown_key_lists_the_valid_ones():
    with pytest.raises(ScenarioError, match="accepts c_star, exponent"):
        parse_scenario("[control]\nc_stra = 1.0")


def test_not_toml_and_missing_file(tmp_path):
    with pytest.raises(ScenarioError, match="not valid TOML"):
        parse_scenario("[seabed\nslope = 1")
    with pytest.raises(ScenarioError, match="cannot read scenario"):
        load_scenario(tmp_path / "missing.toml")
    binary = tmp_path / "binary.toml"
    binary.write_bytes(b"\xff\xfe\x00garbage")
    with pytest.raises(ScenarioError):
        load_scenario(binary)


def test_file_errors_name_the_file(tmp_path):
    path = tmp_path / "mine.toml"
    path.write_text("[control]\nc_star = -1.0\n")
    with pytest.raises(ScenarioError, match=r"mine.toml: control.c_star = -1.0"):
        load_scenario(path)


def test_replace_revalidates(paper):
    import dataclasses

    with pytest.raises(ScenarioError, match="control.c_star"):
        paper.replace(control=dataclasses.replace(paper.control, c_star=-1.0))


def test_replace_takes_numpy_values(paper):
    """Positions computed with NumPy (np.float64 in a tuple, an array) are written as numbers:
    repr() would write np.float64(...) into the TOML and the copy would not parse."""
    import dataclasses

    import numpy as np

    rng = np.random.default_rng(5)
    starts = np.sort(rng.uniform(-9.0, 9.0, 3))
    for supplied in (tuple(starts), starts):
        fleet = dataclasses.replace(paper.fleet, n_vehicles=np.int64(3), initial_positions=supplied)
        copy = paper.replace(fleet=fleet)
        assert copy.fleet.n_vehicles == 3
        np.testing.assert_array_equal(copy.initial_positions(0), starts)


# ---- fuzzing: any input gives a valid scenario or our one clear error, never a crash ----
FIELDS = {table: [f for f in config.__dataclass_fields__] for table, config in TABLES.items()}
values = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(min_value=-(10**30), max_value=10**30),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=8),
    st.lists(st.floats(min_value=-50, max_value=50), max_size=4),
    st.sampled_from(["v", "flat", "slope", "step", "sine", "profile", "nearest", "fleet_aware"]),
    st.lists(st.lists(st.floats(min_value=-50, max_value=50), min_size=2, max_size=2), max_size=5),
)


def toml_value(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return '"' + value.encode("unicode_escape").decode("ascii").replace('"', '\\"') + '"'
    if isinstance(value, list):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    return str(value)


@st.composite
def scenario_texts(draw):
    lines = []
    for table in draw(st.lists(st.sampled_from(list(FIELDS) + ["extra"]), unique=True)):
        lines.append(f"[{table}]")
        keys = FIELDS.get(table, []) + ["unknown_key"]
        for key in draw(st.lists(st.sampled_from(keys), unique=True, max_size=4)):
            value = draw(values)
            if value is not None:
                lines.append(f"{key} = {toml_value(value)}")
    return "\n".join(lines)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scenario_texts())
def test_fuzzed_scenarios_load_or_raise_scenario_error(text):
    try:
        tomllib.loads(text)
    except tomllib.TOMLDecodeError:
        pass
    try:
        scenario = parse_scenario(text)
    except ScenarioError as exc:
        assert str(exc) and "\n" not in str(exc)
        return
    assert isinstance(scenario, sonarsim.Scenario)
    assert scenario.controller_config().c_star > 0
    assert scenario.domain().size == scenario.seabed.n_points


@settings(max_examples=200, deadline=None)
@given(st.text(max_size=200))
def test_fuzzed_text_loads_or_raises_scenario_error(text):
    try:
        parse_scenario(text)
    except ScenarioError:
        pass


# ---- the reference of scenario keys is generated from the tables and enforced by them ----
def test_the_shipped_reference_is_in_sync_with_the_code():
    from pathlib import Path

    from sonarsim.scenario import keys_reference
    from sonarsim.scenario.plane_tables import PLANAR_TABLES

    shipped = Path(__file__).parent.parent / "docs" / "scenario_keys.md"
    expected = keys_reference(markdown=True) + "\n"
    assert shipped.read_text(encoding="utf-8") == expected, "run: sonarsim keys --markdown"
    for table, config in [*TABLES.items(), *PLANAR_TABLES.items()]:
        for field in config.__dataclass_fields__.values():
            assert field.metadata["doc"], f"{table}.{field.name} has no meaning written"
            assert f"| `{field.name}` |" in expected


def bounded_keys():
    """(dotted key, a value just past each plain numeric bound) for every such key."""
    for table, config in TABLES.items():
        for field in config.__dataclass_fields__.values():
            meta = field.metadata
            if meta["kind"] not in ("real", "integer") or meta["rule"] is not None:
                continue
            for side in ("low", "high"):
                bound = meta[side]
                if not isinstance(bound, (int, float)):
                    continue
                inclusive = not (side == "low" and meta["low_open"])
                if meta["kind"] == "integer":
                    value = bound - 1 if side == "low" else bound + 1
                else:
                    step = max(1e-9, abs(bound) * 1e-9)
                    value = bound - step if side == "low" else bound + step
                    if not inclusive:
                        value = bound
                yield f"{table}.{field.name}", value, bound


@pytest.mark.parametrize(("dotted", "value", "bound"), list(bounded_keys()))
def test_every_documented_bound_is_enforced(dotted, value, bound):
    table, _, name = dotted.partition(".")
    text = f"[{table}]\n{name} = {value!r}\n"
    with pytest.raises(ScenarioError, match=dotted.replace(".", r"\.")):
        parse_scenario(text)
    # and the bound itself is accepted unless it is an open one
    field = TABLES[table].__dataclass_fields__[name]
    if not (field.metadata["low_open"] and bound == field.metadata["low"]):
        try:
            parse_scenario(f"[{table}]\n{name} = {bound!r}\n")
        except ScenarioError as exc:  # only another key's rule may refuse it
            assert not str(exc).startswith(dotted + " "), exc


def test_keys_command_prints_every_key():
    import contextlib
    import io

    from sonarsim.cli import main

    buffer = io.StringIO()
    with contextlib.redirect_stdout(buffer):
        assert main(["keys"]) == 0
    text = buffer.getvalue()
    for table, config in TABLES.items():
        for name in config.__dataclass_fields__:
            assert f"{table}.{name} (" in text


@pytest.mark.parametrize(
    ("text", "new"),
    [
        ("[sensor]\nsteering_angle = 3.0", "sensor.steering_angle_deg"),
        ("[imaging]\nangles = [-10.0, 10.0, 1.0]", "imaging.angles_deg"),
    ],
)
def test_renamed_angle_keys_say_their_new_name(text, new):
    with pytest.raises(ScenarioError, match=f"is now called {new}"):
        parse_scenario(text)


# where a scenario key and a library class share a name, the default is the library's, except
# these, chosen for missions on purpose (and said so in docs/scenario_keys.md)
MISSION_DEFAULTS = {
    "imaging.mode": "baseband: eq. 2 in complex baseband, fast in the loop (a ping: signal)",
    "imaging.detector": "phase: the split aperture, cm-level profiles (a ping: peak, the paper's)",
    "imaging.angles_deg": "2 deg steps, enough for 0.25 m cells (a ping: 1 deg)",
}


def test_scenario_defaults_are_the_library_classes():
    import dataclasses

    from dyncov import ControllerConfig
    from sonarsim.acoustics import LineArray
    from sonarsim.ping import PingConfig

    library = {
        "sensor": LineArray,
        "control": ControllerConfig,
        "simulation": ControllerConfig,
        "imaging": PingConfig,
    }
    compared = 0
    for table, config_class in library.items():
        ours = {f.name: f.default for f in dataclasses.fields(TABLES[table])}
        theirs = {f.name: f.default for f in dataclasses.fields(config_class)}
        for name in sorted(set(ours) & set(theirs)):
            if f"{table}.{name}" in MISSION_DEFAULTS:
                assert ours[name] != theirs[name]
                continue
            assert ours[name] == theirs[name], f"{table}.{name}"
            compared += 1
    assert compared >= 25
    for dotted in MISSION_DEFAULTS:
        table, _, name = dotted.partition(".")
        doc = TABLES[table].__dataclass_fields__[name].metadata["doc"]
        assert "ping" in doc.lower(), f"{dotted}: say in its meaning why it differs"
