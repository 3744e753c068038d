"""Planar scenario files ([seabed] kind = "surface") and `sonarsim run` on the plane: the
surface a file describes (against its closed form, or against a GeoTIFF written here with
rasterio), the checks that refuse bad values with the key named, and a run end to end."""

import math

import h5py
import numpy as np
import pytest
import rasterio
import xarray as xr
from affine import Affine

from sonarsim import open_run, run_mission
from sonarsim.cli import main
from sonarsim.errors import ScenarioError
from sonarsim.scenario import PlanarScenario, load_scenario, parse_line_scenario, parse_scenario

SHIPPED = "sonarsim/scenario/shipped/plane_seamount.toml"


def write(folder, text, name="survey.toml"):
    path = folder / name
    path.write_text(text)
    return path


def planar(folder, seabed="", fleet="", rest=""):
    text = f'name = "t"\n[seabed]\nkind = "surface"\n{seabed}\n[fleet]\n{fleet}\n{rest}\n'
    return load_scenario(write(folder, text))


def test_the_shipped_seamount_is_its_closed_form():
    scenario = load_scenario(SHIPPED)
    assert isinstance(scenario, PlanarScenario)
    surface = scenario.surface
    assert surface.shape == (81, 81)  # 20 m at 0.25 m, both ends included
    assert surface.x[0] == -10.0 and surface.x[-1] == 10.0
    z = surface.z
    assert z[40, 40] == pytest.approx(5.0 + 4.0)  # the summit, at the origin
    r2 = 10.0**2 + 10.0**2  # a corner
    assert z[0, 0] == pytest.approx(5.0 + 4.0 * math.exp(-r2 / (2 * 3.0**2)))
    j, i = 40, 52  # y = 0, x = 3 m: one width out
    assert z[j, i] == pytest.approx(5.0 + 4.0 * math.exp(-0.5))


def test_shapes_off_centre_and_the_v_and_slope_follow_their_keys(tmp_path):
    v = planar(tmp_path, 'shape = "v"\nslope = 0.2\norigin = [3.0, 0.0]\nsize = [10.0, 6.0]\n'
               "center = [5.0, -1.0]\ncell = 0.5")  # fmt: skip
    assert v.surface.x[0] == 0.0 and v.surface.x[-1] == 10.0
    assert v.surface.y[0] == -4.0 and v.surface.y[-1] == 2.0
    assert np.allclose(v.surface.z, 5.0 + 0.2 * np.abs(v.surface.x - 3.0)[None, :])
    slope = planar(tmp_path, 'shape = "slope"\ngradient = [0.1, -0.05]\nelevation = 2.0')
    gx, gy = np.meshgrid(slope.surface.x, slope.surface.y)
    assert np.allclose(slope.surface.z, 2.0 + 0.1 * gx - 0.05 * gy)


def test_random_deployment_is_on_the_surface_d_min_apart_and_seeded(tmp_path):
    scenario = planar(tmp_path, "size = [6.0, 6.0]", "n_vehicles = 8\nmin_separation = 1.5")
    first = scenario.initial_positions(4)
    assert first.shape == (8, 2)
    assert np.all(np.abs(first) <= 3.0)
    gaps = np.hypot(*(first[:, None] - first[None, :]).transpose(2, 0, 1))
    assert gaps[~np.eye(8, dtype=bool)].min() >= 1.5
    assert np.array_equal(first, scenario.initial_positions(4))
    assert not np.array_equal(first, scenario.initial_positions(5))


@pytest.mark.parametrize(
    ("seabed", "fleet", "named"),
    [
        ('size = [10.0, 10.0]\nfile = "x.tif"', "", "seabed.size: not with seabed.file"),
        ("length = 20.0", "", "unknown key seabed.length"),
        ("cell = 30.0", "", "seabed.cell = 30.0"),
        ("cell = 0.001", "", "more than 4,000,000"),
        ("size = [10.0, -1.0]", "", "seabed.size[1] = -1.0"),
        ('shape = "torus"', "", 'seabed.shape = "torus"'),
        ("height = 40.0", "", "fleet.line_height = 30.0: the seabed rises to z = 45"),
        ("", "n_vehicles = 2\ninitial_positions = [[0.0, 0.0]]", "must be a list of 2 pairs"),
        ("", "initial_positions = [[0.0, 0.0], [1.0, 0.0]]", "closer than fleet.min_separation"),
        ("", "initial_positions = [[0.0, 0.0], [20.0, 0.0]]", "initial_positions[1] = [20, 0]"),
        ("", "initial_positions = [[0.0, 0.0], [5.0, nan]]", "initial_positions[1][1] = nan"),
        ("", "n_vehicles = 65", "fleet.n_vehicles = 65"),
        ("", "n_vehicles = 40\nmin_separation = 6.0", "no random deployment"),
        ('variable = "z"', "", "seabed.variable: only with seabed.file"),
        ("positive_down = true", "", "seabed.positive_down: only with seabed.file"),
        ('file = "missing.tif"', "", "seabed.file = 'missing.tif': .*no such file"),
    ],
)
def test_bad_values_are_refused_with_the_key_named(tmp_path, seabed, fleet, named):
    with pytest.raises(ScenarioError, match=named.replace("[", r"\[").replace("]", r"\]")):
        planar(tmp_path, seabed, fleet).initial_positions(0)


def test_tables_the_plane_lacks_and_the_line_loader_refuse_planar_files(tmp_path):
    with pytest.raises(ScenarioError, match="unknown key control.nominal_gain"):
        planar(tmp_path, rest="[control]\nnominal_gain = 0.05")
    with pytest.raises(ScenarioError, match=r"simulation.duration = 1000000000.0: 1e\+10 steps"):
        planar(tmp_path, rest="[simulation]\nduration = 1e9")
    with pytest.raises(ScenarioError, match="a planar survey, where a line scenario is needed"):
        parse_line_scenario('[seabed]\nkind = "surface"')
    assert isinstance(parse_scenario('[seabed]\nkind = "surface"'), PlanarScenario)
    # a line scenario with the kind written is the line scenario
    assert parse_scenario('[seabed]\nkind = "line"') == parse_scenario("")


def write_bathymetry_geotiff(path, easting, northing, depth, crs="EPSG:32633"):
    """A projected, north-up depth grid written with rasterio alone (not the package)."""
    rows, columns = depth.shape
    transform = Affine(1.0, 0.0, easting - 0.5, 0.0, -1.0, northing + 0.5)
    with rasterio.open(
        path, "w", driver="GTiff", width=columns, height=rows, count=1, dtype="float64",
        crs=crs, transform=transform,
    ) as dataset:  # fmt: skip
        dataset.write(depth, 1)  # row 0 is the north edge


def test_a_geotiff_scenario_is_the_file_in_local_metres(tmp_path):
    rows, columns = 9, 12
    east = 500_000.0 + np.arange(columns)  # pixel centres, 1 m apart
    north = 4_100_000.0 - np.arange(rows)  # row 0 northmost
    depth = 24.0 - 0.1 * (east - east[0])[None, :] + 0.2 * (north - north[-1])[:, None]
    write_bathymetry_geotiff(tmp_path / "bay.tif", east[0], north[0], depth)
    scenario = planar(tmp_path, 'file = "bay.tif"\npositive_down = true')
    surface = scenario.surface
    assert scenario.georeference.origin == (east[0], north[-1])  # the south-west pixel centre
    assert "32633" in scenario.georeference.crs or "UTM zone 33N" in scenario.georeference.crs
    assert np.allclose(surface.x, np.arange(columns)) and np.allclose(surface.y, np.arange(rows))
    # elevation = -depth; local y grows northwards, so row j of the surface is row rows-1-j
    assert np.allclose(surface.z, -depth[::-1])
    (tmp_path / "notes.txt").write_text("x z\n0 1\n")
    with pytest.raises(ScenarioError, match="a bathymetry grid is a .tif/.tiff or .nc"):
        planar(tmp_path, 'file = "notes.txt"')


@pytest.mark.slow
def test_sonarsim_run_on_a_planar_file_writes_a_covered_survey(tmp_path, capsys):
    rows = columns = 17
    east, north = 300_000.0 + np.arange(columns), 5_000_000.0 - np.arange(rows)
    grid_x, grid_y = np.meshgrid(east - east[8], north - north[8])
    depth = 25.0 - 2.0 * np.exp(-(grid_x**2 + grid_y**2) / 8.0)  # a knoll, 2 m high
    write_bathymetry_geotiff(tmp_path / "knoll.tif", east[0], north[0], depth)
    path = write(
        tmp_path,
        'name = "knoll"\n[seabed]\nkind = "surface"\nfile = "knoll.tif"\npositive_down = true\n'
        "[fleet]\nn_vehicles = 2\nline_height = 5.0\n[control]\nc_star = 300.0\n"
        "[imaging]\nping_interval = 3.0\ncell = 1.0\n",  # 3 s: the pings are most of the run
    )
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out), "--no-progress", "--seed", "2"]) == 0
    last = capsys.readouterr().out
    assert "knoll, seed 2, controller (lanes): covered at t = " in last
    with h5py.File(out / "mission.h5", "r") as run:
        true_min = float(run.attrs["true_min_coverage"])
        assert true_min >= 1.0
        assert run.attrs["strategy"] == "controller" and run.attrs["law"] == "lanes"
        assert 0 < float(run.attrs["time_lower_bound"]) < float(run.attrs["time_to_cover"])
        assert 'file = "knoll.tif"' in run["scenario"].attrs["toml"]
        assert run.attrs["crs"] and run.attrs["kernel_layout"]  # placed, and its provenance
        west, dx, _, top, _, dy = run.attrs["geotransform"]  # the grid on the map, as GDAL's
        assert (west, dx, top, dy) == pytest.approx((east[0] - 0.5, 1.0, north[0] + 0.5, -1.0))
        assert float(np.min(run["true_coverage"][...])) / 300.0 == pytest.approx(true_min)
    assert f"true seabed min P = {true_min:.3f} C*" in last
    with rasterio.open(out / "mosaic.tif") as mosaic:  # placed by the file's georeference
        x_min, y_max = mosaic.transform.c, mosaic.transform.f  # the north-west corner
        assert x_min == pytest.approx(east[0] - 0.5 * mosaic.transform.a)
        assert y_max == pytest.approx(north[0] + 0.5 * mosaic.transform.a)
        assert mosaic.crs.to_epsg() == 32633
    (tmp_path / "knoll.tif").rename(tmp_path / "moved.tif")  # the run file stands alone
    back = open_run(out / "mission.h5")
    assert back.scenario.georeference.origin == pytest.approx((east[0], north[-1]))
    assert back.true_min_coverage == pytest.approx(true_min)
    np.testing.assert_allclose(back.surface.z, -depth[::-1])
    (tmp_path / "moved.tif").rename(tmp_path / "knoll.tif")
    # the same folder again is refused (the run file is kept), --overwrite replaces it
    assert main(["run", str(path), "--out", str(out), "--no-progress"]) == 2
    assert "mission.h5 exists" in capsys.readouterr().err
    assert (out / "mission.h5").stat().st_size > 0


@pytest.mark.slow
def test_sonarsim_run_lawnmower_on_the_plane_keeps_d_min_and_covers_the_true_surface(
    tmp_path, capsys
):
    path = write(
        tmp_path,
        'name = "patch"\n[seabed]\nkind = "surface"\nshape = "v"\nslope = 0.2\n'
        "size = [8.0, 6.0]\n[fleet]\nn_vehicles = 3\nmin_separation = 1.0\n"
        "[control]\nc_star = 300.0\n[simulation]\nlower_bound = false\n"
        '[imaging]\nping_interval = 1.0\ncell = 1.0\nmode = "baseband"\n',
    )
    out = tmp_path / "out"
    argv = ["run", str(path), "--out", str(out), "--no-progress", "--strategy", "lawnmower"]
    assert main(argv) == 0
    last = capsys.readouterr().out
    assert "patch, seed 0, lawnmower: covered at t = " in last
    assert "dual dwell-time bound" not in last  # lower_bound = false
    with h5py.File(out / "mission.h5", "r") as run:
        assert run.attrs["strategy"] == "lawnmower"
        assert float(run.attrs["true_min_coverage"]) >= 1.0
        positions = run["positions"][...]  # (T, N, 2): the distances from the tracks
    gaps = np.linalg.norm(positions[:, :, None] - positions[:, None, :], axis=3)
    gaps[:, np.arange(3), np.arange(3)] = np.inf
    assert gaps.min() >= 1.0 - 1e-9


def test_the_sampled_check_holds_the_least_credited_points_and_the_full_values(rng):
    import dyncov
    from dyncov.motion import PlaneWorkspace
    from sonarsim.coverage.check import CHECK_LOWEST, check_coverage
    from sonarsim.coverage.mills_cross import MillsCrossSensor
    from sonarsim.seabed.surfaces import analytic_surface

    axis = np.arange(-20.0, 20.001, 0.25)  # 25,921 points: more than the sample
    surface = analytic_surface("v", axis, axis, elevation=5.0, slope=0.1)
    sensor = MillsCrossSensor(line_height=30.0, window_nulls=1)
    config = dyncov.ControllerConfig(c_star=300.0, law="lanes", time_step=0.2, duration=30.0)
    history = dyncov.simulate_coverage(
        surface, sensor, config, [[-15.0, -15.0], [10.0, 12.0]], workspace=PlaneWorkspace()
    )
    full = sensor.full_model()
    every = check_coverage(full, history, surface, 0.2, rng=rng)
    sample = check_coverage(full, history, surface, 0.2, rng=rng, budget=0)
    assert every.complete and not sample.complete
    assert np.all(np.isfinite(every.coverage))
    assert np.count_nonzero(np.isfinite(sample.coverage)) == sample.points.size
    assert set(np.argsort(history.coverage)[:CHECK_LOWEST]) <= set(sample.points)
    # the same sums at the sampled points, block by block or all at once
    assert np.allclose(sample.coverage[sample.points], every.coverage[sample.points], rtol=1e-12)
    # the window drops sidelobe products only: the full model is never below the credit
    assert np.all(every.coverage >= history.coverage * (1 - 1e-12))
    assert sample.least(300.0) >= every.least(300.0)


@pytest.mark.parametrize(
    ("seabed", "rest", "named"),
    [
        ('shape = "slope"\nslope = 0.3', "", 'seabed.slope: only for shape = "v"'),
        ('shape = "v"\nheight = 3.0', "", 'seabed.height: only for shape = "seamount"'),
        ('shape = "flat"\ngradient = [0.1, 0.0]', "", "shape 'flat' takes no shape key"),
        (
            "",
            "[imaging]\ncell = 1e-5",
            "imaging.cell = 1e-05: 4,000,000,000,000 cells on the surface, more than 4,000,000",
        ),
        ("", "[imaging]\nmosaic_resolution = 1e-4", "imaging.mosaic_resolution = 0.0001"),
        ("", "[imaging]\nping_interval = 1e-6", "imaging.ping_interval = 1e-06: must be >= "),
        (
            "",
            "[simulation]\nduration = 1e6\n[imaging]\nping_interval = 1.0",
            "up to 2,000,000 pings",
        ),
    ],
)
def test_keys_of_another_shape_and_oversized_products_are_refused_before_the_run(
    tmp_path, seabed, rest, named
):
    with pytest.raises(ScenarioError, match=named.replace("[", r"\[").replace("]", r"\]")):
        planar(tmp_path, seabed, rest=rest)


def test_the_seabed_kind_is_checked_before_the_keys_it_decides(tmp_path):
    path = write(tmp_path, '[seabed]\nkind = "Surface"\ncell = 0.5\n')
    with pytest.raises(
        ScenarioError, match="seabed.kind = 'Surface': must be one of line, surface"
    ):
        load_scenario(path)
    with pytest.raises(ScenarioError, match="a planar survey, where a line scenario is needed"):
        parse_line_scenario('[seabed]\nkind = "surface"\ncell = 0.5')
    with pytest.raises(ScenarioError, match="seabed.kind = 'Surface': must be one of"):
        parse_scenario('[seabed]\nkind = "Surface"\ncell = 0.5')
    one_pixel = tmp_path / "dot.tif"
    write_bathymetry_geotiff(one_pixel, 500_000.0, 4_100_000.0, np.full((1, 1), 20.0))
    with pytest.raises(ScenarioError, match="seabed.file = 'dot.tif': "):
        planar(tmp_path, 'file = "dot.tif"')


def write_netcdf_grids(path, grids):
    """A netCDF file of several 2-D variables on CF projected coordinates, 2 m cells."""
    east, north = 500_000.0 + 2.0 * np.arange(8), 4_100_000.0 + 2.0 * np.arange(6)
    coords = {
        "easting": ("easting", east, {"standard_name": "projection_x_coordinate", "units": "m"}),
        "northing": ("northing", north, {"standard_name": "projection_y_coordinate", "units": "m"}),
    }
    data = {name: (("northing", "easting"), values) for name, values in grids.items()}
    xr.Dataset(data, coords=coords).to_netcdf(path, engine="h5netcdf")


def test_a_netcdf_of_several_grids_names_them_instead_of_taking_the_first(tmp_path):
    depth = 20.0 + np.add.outer(np.arange(6), np.arange(8)) * 0.1
    write_netcdf_grids(tmp_path / "bay.nc", {"quality": np.ones((6, 8)), "depth": depth})
    base = 'file = "bay.nc"\npositive_down = true'
    with pytest.raises(ScenarioError, match=r"2 grids could be the bathymetry \(quality, depth\)"):
        planar(tmp_path, base)
    scenario = planar(tmp_path, base + '\nvariable = "depth"')
    np.testing.assert_allclose(scenario.surface.z, -depth)
    with pytest.raises(
        ScenarioError, match=r"no variable 'dpth' \(the file's variables: quality, depth\)"
    ):
        planar(tmp_path, base + '\nvariable = "dpth"')


def test_a_bathymetry_file_without_a_crs_is_said_to_be_placed_on_no_map(tmp_path):
    depth = np.full((6, 6), 20.0)
    write_bathymetry_geotiff(tmp_path / "plain.tif", 0.0, 5.0, depth, crs=None)
    scenario = planar(tmp_path, 'file = "plain.tif"\npositive_down = true')
    assert scenario.unplaced and "NO CRS" in scenario.frame
    placed = tmp_path / "placed"
    placed.mkdir()
    write_bathymetry_geotiff(placed / "utm.tif", 500_000.0, 4_100_000.0, depth)
    scenario = planar(placed, 'file = "utm.tif"\npositive_down = true')
    assert not scenario.unplaced and scenario.frame.endswith("in its CRS")
    analytic = planar(tmp_path, 'shape = "flat"\nsize = [6.0, 6.0]')
    assert not analytic.unplaced and "analytic" in analytic.frame


@pytest.mark.parametrize(
    ("size", "cell", "depth", "vehicles"),
    [
        (11.0, 1.0, 18.0, 1),  # the grid's rows (1 m) wider apart than the lanes would be
        (6.0, 1.0, 18.0, 2),
        (12.0, 2.0, 40.0, 1),
        (4.0, 0.5, 3.0, 1),
        (11.0, 1.0, 20.0, 2),
        (3.0, 1.0, 18.0, 1),
    ],
)
def test_small_and_coarse_surfaces_the_validator_accepts_run_and_are_covered(
    tmp_path, size, cell, depth, vehicles
):
    scenario = planar(
        tmp_path,
        f'shape = "flat"\nelevation = {-depth}\nsize = [{size}, {size}]\ncell = {cell}',
        f"n_vehicles = {vehicles}\nline_height = 0.0\nmin_separation = 1.0",
        "[simulation]\nlower_bound = false\n[imaging]\nping_interval = 20.0\ncell = 1.0",
    )
    result = run_mission(scenario, seed=0)
    assert result.covered_on_true_seabed and result.true_min_coverage >= 1.0
    assert result.min_separation >= 1.0 - 1e-9 or vehicles == 1


def test_a_lane_spacing_finer_than_the_grid_is_refused(tmp_path):
    from dyncov import ControllerConfig
    from dyncov.errors import DyncovInputError
    from dyncov.laws import LaneController

    scenario = planar(tmp_path, 'shape = "flat"\nsize = [6.0, 6.0]\ncell = 1.0')
    config = ControllerConfig(law="lanes", c_star=100.0, time_step=0.1, duration=100.0)
    with pytest.raises(DyncovInputError, match="finer than the surface's rows"):
        LaneController(
            1, config, scenario.surface, scenario.coverage_sensor(), 2.0, (-3, 3, -3, 3),
            spacing=0.5,
        )  # fmt: skip


@pytest.mark.slow
def test_a_survey_of_a_file_without_a_crs_says_so_in_its_report_and_run_file(tmp_path):
    import sonarsim

    rows = columns = 12  # a user's 12 x 12-pixel, 1 m grid, 18-20 m below, no CRS
    depth = 18.0 + 2.0 * np.add.outer(np.arange(rows), np.arange(columns)) / 22.0
    write_bathymetry_geotiff(tmp_path / "plain.tif", 0.0, 11.0, depth, crs=None)
    scenario = planar(
        tmp_path,
        'file = "plain.tif"\npositive_down = true',
        "n_vehicles = 2\nline_height = 0.0",
        "[simulation]\nlower_bound = false\n[imaging]\nping_interval = 10.0",
    )
    report = sonarsim.run(scenario, tmp_path / "out", progress=False)
    assert report.result.covered_on_true_seabed
    (note,) = [line for line in report.lines if line.startswith("note:")]
    assert "plain.tif, which has NO CRS" in note
    with h5py.File(report.paths["run"], "r") as run:
        assert run.attrs["crs"] == "" and "NO CRS" in run.attrs["frame"]
    with rasterio.open(report.paths["geotiff"]) as mosaic:
        assert mosaic.crs is None  # as the file: placed on no map, and said so
