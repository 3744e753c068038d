"""Seabeds a user chooses: analytic shapes, profiles from a table or a file, off-centre domains.

Expected elevations are written here from the shapes' formulas, not read from the package.
"""

import math
import subprocess
import sys

import h5py
import numpy as np
import pytest

from sonarsim import ScenarioError, load_scenario, parse_scenario
from sonarsim.scenario import PAPER_SCENARIO

RIDGE_CSV = PAPER_SCENARIO.parent / "ridge_profile.csv"


def seabed(text):
    return parse_scenario("[seabed]\n" + text).seabed


@pytest.fixture
def x_random():
    return np.random.default_rng(11).uniform(-10.0, 10.0, 200)


def test_analytic_shapes_follow_their_formulas(x_random):
    x = x_random
    v = seabed("shape = 'v'\nslope = -1.5\nelevation = 20.0\norigin = 2.0")
    np.testing.assert_allclose(v.elevation_at(x), [20.0 - 1.5 * abs(xi - 2.0) for xi in x])
    slope = seabed("shape = 'slope'\nslope = 0.4\nelevation = 5.0\norigin = -3.0")
    np.testing.assert_allclose(slope.elevation_at(x), [5.0 + 0.4 * (xi + 3.0) for xi in x])
    step = seabed("shape = 'step'\nelevation = 4.0\nstep_height = -2.5\norigin = 1.0")
    np.testing.assert_allclose(step.elevation_at(x), [1.5 if xi >= 1.0 else 4.0 for xi in x])
    sine = seabed(
        "shape = 'sine'\nelevation = 6.0\namplitude = 0.7\nwavelength = 4.0\norigin = 1.0"
    )
    expected = [6.0 + 0.7 * math.sin(2 * math.pi * (xi - 1.0) / 4.0) for xi in x]
    np.testing.assert_allclose(sine.elevation_at(x), expected, atol=1e-12)
    flat = seabed("shape = 'flat'\nelevation = -3.0")
    assert np.all(flat.elevation_at(x) == -3.0)


def test_a_domain_need_not_be_centred():
    scenario = parse_scenario("[seabed]\nshape = 'flat'\ncenter = 30.0\nlength = 8.0\n")
    domain = scenario.domain()
    assert (domain.x[0], domain.x[-1]) == (26.0, 34.0)
    assert (scenario.fleet.line_start, scenario.fleet.line_end) == (26.0, 34.0)
    assert np.all(scenario.initial_positions(3) >= 26.0)


def interpolate_by_hand(points, x):
    """Straight lines between the vertices, segment by segment."""
    out = []
    for xi in x:
        for (x0, z0), (x1, z1) in zip(points[:-1], points[1:], strict=True):
            if x0 <= xi <= x1:
                out.append(z0 + (z1 - z0) * (xi - x0) / (x1 - x0))
                break
    return np.array(out)


def test_profile_from_the_table_interpolates_and_sets_the_domain():
    points = [[-4.0, 3.0], [-1.0, 0.5], [2.5, 6.0], [8.0, 4.0]]
    scenario = parse_scenario(f"[seabed]\nshape = 'profile'\npoints = {points}\n")
    s = scenario.seabed
    assert (s.x_start, s.x_end) == (-4.0, 8.0)
    x = np.random.default_rng(2).uniform(-4.0, 8.0, 300)
    np.testing.assert_allclose(s.elevation_at(x), interpolate_by_hand(points, x), atol=1e-12)
    domain = scenario.domain()
    np.testing.assert_allclose(domain.z, interpolate_by_hand(points, domain.x), atol=1e-12)
    inner = parse_scenario(
        f"[seabed]\nshape = 'profile'\npoints = {points}\ncenter = 0.0\nlength = 4.0\n"
    ).seabed
    assert (inner.x_start, inner.x_end) == (-2.0, 2.0)


def write_profile_files(folder, points):
    points = np.asarray(points, dtype=np.float64)
    csv = folder / "p.csv"
    rows = "\n".join(f"{x:.17g}, {z:.17g}" for x, z in points)
    csv.write_text("# a comment\nx_m, z_m\n" + rows + "\n")
    txt = folder / "p.txt"
    txt.write_text("\n".join(f"{x:.17g} {z:.17g}" for x, z in points) + "\n")
    npy = folder / "p.npy"
    np.save(npy, points)
    import xarray as xr

    data = xr.Dataset({"z": ("x", points[:, 1]), "other": ("x", -points[:, 1])})
    data = data.assign_coords(x=points[:, 0])
    nc4 = folder / "p.nc"
    data.to_netcdf(nc4, engine="h5netcdf")
    nc3 = folder / "p3.cdf"
    xr.Dataset({"depth": ("x", points[:, 1])}, coords={"x": points[:, 0]}).to_netcdf(
        nc3, engine="scipy"
    )
    return [csv, txt, npy, nc4, nc3]


def test_profile_files_of_every_kind_give_the_same_seabed(tmp_path):
    rng = np.random.default_rng(4)
    points = np.column_stack([np.cumsum(rng.uniform(0.5, 2.0, 9)), rng.uniform(0.0, 8.0, 9)])
    for path in write_profile_files(tmp_path, points):
        scenario_file = tmp_path / f"{path.stem}_{path.suffix[1:]}.toml"
        scenario_file.write_text(f"[seabed]\nshape = 'profile'\nfile = '{path.name}'\n")
        loaded = load_scenario(scenario_file)  # the file is found beside the scenario
        np.testing.assert_array_equal(np.array(loaded.seabed.points), points, err_msg=path.name)
        assert loaded.seabed.file == path.name


def test_a_profile_scenario_stands_alone_once_loaded(tmp_path):
    """The run file's TOML holds the points: it parses anywhere, without the CSV."""
    scenario = load_scenario(PAPER_SCENARIO.parent / "ridge_profile.toml")
    text = scenario.to_toml()
    assert "# points read from file" in text
    copy = parse_scenario(text, base_dir=tmp_path)
    assert copy == scenario and copy.seabed.file is None
    rows = [line.split(",") for line in RIDGE_CSV.read_text().splitlines()[2:] if line.strip()]
    assert np.array(copy.seabed.points).tolist() == [[float(a), float(b)] for a, b in rows]


@pytest.mark.parametrize(
    "text, message",
    [
        ("shape = 'profile'\npoints = [[0.0, 1.0], [0.0, 2.0]]", r"seabed.points\[1\].*increasing"),
        ("shape = 'profile'\npoints = [[0.0, 1.0], [1.0, nan]]", r"seabed.points\[1\].*not finite"),
        ("shape = 'profile'\npoints = [[0.0, 1.0]]", "at least 2"),
        ("shape = 'profile'\npoints = [1.0, 2.0]", "seabed.points"),
        ("shape = 'v'\npoints = [[0.0, 1.0], [1.0, 2.0]]", "only for seabed.shape"),
        ("shape = 'profile'", "give its vertices"),
        ("shape = 'profile'\nfile = 'nowhere.csv'", "no such file"),
        ("shape = 'profile'\nfile = 'seabed.tif'", "unknown kind of file"),
        ("shape = 'profile'\npoints = [[0.0, 1.0], [4.0, 2.0]]\nlength = 5.0", "reaches beyond"),
        ("shape = 'profile'\npoints = [[0.0, 1.0], [4.0, 31.0]]", "fleet.line_height"),
        ("shape = 'sine'\nwavelength = 0.0", "seabed.wavelength"),
        ("shape = 'step'\nstep_height = 40.0", "fleet.line_height"),
        ("shape = 'hill'", "seabed.shape"),
    ],
)
def test_bad_seabeds_name_the_key(text, message):
    with pytest.raises(ScenarioError, match=message) as info:
        parse_scenario("[seabed]\n" + text)
    assert "\n" not in str(info.value)


def test_bad_profile_files_name_the_file(tmp_path):
    three = tmp_path / "three.csv"
    three.write_text("0, 1, 2\n1, 2, 3\n")
    text_in_data = tmp_path / "words.csv"
    text_in_data.write_text("x, z\n0, 1\nten, 2\n")
    import xarray as xr

    two = tmp_path / "two.nc"
    xr.Dataset(
        {"a": ("x", [1.0, 2.0]), "b": ("x", [3.0, 4.0])}, coords={"x": [0.0, 1.0]}
    ).to_netcdf(two, engine="h5netcdf")
    backwards = tmp_path / "backwards.npy"
    np.save(backwards, np.array([[2.0, 1.0], [1.0, 1.0]]))
    for path, message in [
        (three, "3 columns"),
        (text_in_data, "line 3"),
        (two, "name the elevation variable"),
        (backwards, "increasing"),
    ]:
        with pytest.raises(ScenarioError, match=message) as info:
            parse_scenario(f"[seabed]\nshape = 'profile'\nfile = '{path}'\n")
        assert "seabed.file" in str(info.value) and "\n" not in str(info.value)


def test_profile_from_csv_runs_end_to_end(tmp_path):
    """A new user's seabed: the shipped CSV profile, imaging in the loop, through the command
    line (mission, imaging, figures, run file). Shortened to 12 s of mission: too short to
    cover, so the command says so with exit status 3, having written everything."""
    scenario = tmp_path / "mine.toml"
    scenario.write_text(
        "[seabed]\nshape = 'profile'\n"
        f"file = '{RIDGE_CSV}'\nn_points = 481\n"
        "[control]\nlaw = 'front'\n[simulation]\nduration = 12.0\n"
        "[imaging]\nenabled = true\nping_interval = 2.0\n"
    )
    out = tmp_path / "out"
    done = subprocess.run(
        [sys.executable, "-m", "sonarsim.cli", "run", str(scenario), "--out", str(out),
         "--no-progress"],
        capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert done.returncode == 3, done.stderr
    assert "did not reach its goal" in done.stderr
    for name in ("mission.h5", "fig8_profile.png", "mosaic.png", "fig7_coverage.png"):
        assert (out / name).stat().st_size > 1000
    with h5py.File(out / "mission.h5") as handle:
        x = handle["x"][:]
        z = handle["seabed_z"][:]
        sounding_x = handle["imaging/sounding_x"][:]
        sounding_z = handle["imaging/sounding_z"][:]
    assert (x[0], x[-1]) == (0.0, 24.0)
    rows = np.array([r.split(",") for r in RIDGE_CSV.read_text().splitlines()[2:]], float)
    np.testing.assert_allclose(z, interpolate_by_hand(rows, x), atol=1e-9)
    # the soundings describe the CSV's seabed: the median one within 5 cm of it
    inside = (sounding_x > 0.0) & (sounding_x < 24.0)
    assert inside.sum() > 200
    error = sounding_z[inside] - interpolate_by_hand(rows, sounding_x[inside])
    assert np.median(np.abs(error)) < 0.05


def test_a_profile_file_of_the_wrong_shape_says_its_shape_in_one_line(tmp_path):
    wide = tmp_path / "wide.npy"
    np.save(wide, np.random.default_rng(1).uniform(0, 1, (500, 3)))
    with pytest.raises(ScenarioError, match=r"shape \(500, 3\)") as info:
        parse_scenario(f"[seabed]\nshape = 'profile'\nfile = '{wide}'\n")
    assert "\n" not in str(info.value) and "seabed.file" in str(info.value)


def test_a_profile_centre_outside_its_points_names_the_centre():
    with pytest.raises(ScenarioError, match=r"seabed.center = 12.0: must lie within"):
        parse_scenario(
            "[seabed]\nshape = 'profile'\npoints = [[0.0, 1.0], [4.0, 2.0]]\ncenter = 12.0\n"
        )
