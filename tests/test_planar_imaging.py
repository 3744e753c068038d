"""Imaging on the plane: the strip's equivalent scatterers against 3-D geometry, soundings of
one ping against the surface, gridding and mosaics against values placed by hand, GeoTIFF and
netCDF bathymetry in and mosaics out, the planar run file in xarray, and bad input."""

import math

import h5py
import numpy as np
import pytest
import rasterio
import xarray as xr

from sonarsim.acoustics.array import LineArray
from sonarsim.errors import SonarsimInputError
from sonarsim.io.geotiff import write_geotiff
from sonarsim.ping.chain import PingConfig
from sonarsim.ping.strip import (
    PlanarPing,
    elevation_on,
    gate_for,
    planar_ping,
    strip_scatterers,
)
from sonarsim.products.swath import SwathMosaic, grid_soundings
from sonarsim.seabed.bathymetry import Georeference, read_bathymetry
from sonarsim.seabed.surfaces import analytic_surface

HEIGHT = 30.0


def _slope(half=30.0, cell=0.25):
    axis = np.arange(-half, half + 1e-9, cell)
    return analytic_surface("slope", axis, axis, elevation=5.0, gradient=(0.05, -0.08))


def test_equivalent_scatterers_have_the_element_distances_of_the_3d_ones(rng):
    """Each element of the across-track array at q + e a (z = z_line) is as far from the
    scatterer's 3-D position as from its equivalent point (s, z_line - r) in the 1-D plane."""
    surface = _slope()
    receive = LineArray()
    q, heading = np.array([1.5, -2.0]), rng.uniform(-math.pi, math.pi)
    (s, z_equivalent, reflectivity), xyz = strip_scatterers(
        elevation_on(surface), q, heading, HEIGHT, config=PingConfig(max_range=32.0),
        receive=receive, transmit=LineArray(), rng=rng,
    )  # fmt: skip
    a = np.array([-math.sin(heading), math.cos(heading)])
    h = np.array([math.cos(heading), math.sin(heading)])
    pick = rng.choice(s.size, 500, replace=False)
    for e in receive.element_x[[0, 17, 39]]:
        element = np.array([*(q + e * a), HEIGHT])
        direct = np.linalg.norm(xyz[pick] - element, axis=1)
        equivalent = np.hypot(s[pick] - e, HEIGHT - z_equivalent[pick])
        np.testing.assert_allclose(equivalent, direct, rtol=1e-12)
    # on the surface, inside the transmit beam's first null (sin = 0.05) along track at the
    # depth under the vehicle, H_q
    np.testing.assert_allclose(xyz[:, 2], 5.0 + 0.05 * xyz[:, 0] - 0.08 * xyz[:, 1], atol=1e-9)
    along = (xyz[:, :2] - q) @ h
    depth_under = HEIGHT - (5.0 + 0.05 * q[0] - 0.08 * q[1])
    reach = math.tan(math.asin(0.05)) * np.hypot((xyz[:, :2] - q) @ a, depth_under)
    assert np.all(np.abs(along) <= reach + 1e-9)
    assert np.mean(np.abs(along) > 0.5 * reach) == pytest.approx(0.5, abs=0.02)  # uniform
    # five per range cell across: 1.5 mm apart
    assert np.median(np.diff(np.sort(s))) == pytest.approx(1.5e-3, rel=1e-6)
    assert np.all(np.isfinite(reflectivity))


@pytest.mark.parametrize(
    ("settings", "named"),
    [({"projector": "laser"}, "projector = 'laser'"), ({"nulls": 0}, "nulls")],
)
def test_strip_settings_are_checked(settings, named, rng):
    with pytest.raises(SonarsimInputError, match=named):
        strip_scatterers(
            elevation_on(_slope()), (0.0, 0.0), 0.0, HEIGHT, config=PingConfig(max_range=32.0),
            receive=LineArray(), transmit=LineArray(), rng=rng, **settings,
        )  # fmt: skip


@pytest.mark.parametrize("nulls", [1, 2])
def test_the_broadband_projector_is_a_physical_one(nulls):
    """The element signals of a strip (10 m below, a slope) against those of a physical
    40-element along-track projector, written here: every scatterer echoes the pulse of each
    element at q + e h (z = z_line) with the delay of its exact distance from it, and the
    element's share 1/N of the amplitude. The "carrier" projector (its pattern BP_tx(alpha)
    at the carrier, per scatterer) is 6-9 % RMS off; the "broadband" one (8 sub-arrays, each
    pulse with its own delay) within 0.5 %. ``nulls`` = 2 takes in the first sidelobe, whose
    phase is flipped."""
    from sonarsim.acoustics.echoes import synthesize_echoes

    height, max_range = 10.0, 13.0
    axis = np.arange(-15.0, 15.001, 0.25)
    surface = analytic_surface("slope", axis, axis, elevation=0.0, gradient=(0.05, -0.08))
    array = LineArray()
    q, heading = np.array([0.5, -1.0]), 0.6
    h = np.array([math.cos(heading), math.sin(heading)])

    def draw(projector):
        return strip_scatterers(
            elevation_on(surface), q, heading, height, config=PingConfig(max_range=max_range),
            receive=array, transmit=array, rng=np.random.default_rng(3), projector=projector,
            nulls=nulls,
        )  # fmt: skip

    def signals(scatterers):
        s, z, c = scatterers
        return synthesize_echoes(
            s, z, c, vehicle_x=0.0, vehicle_z=height, array=array, sample_rate=5e6,
            start_time=2 * height / 1500.0 - 2e-4, n_samples=12_000, tvg=False, noise_level=0.0,
        )  # fmt: skip

    (s, z, c), xyz = draw("carrier")
    offset = np.column_stack((xyz[:, :2] - q, xyz[:, 2] - height))
    distance = np.linalg.norm(offset, axis=1)
    sin_alpha = (offset[:, :2] @ h) / distance
    assert np.max(np.abs(sin_alpha)) > (nulls - 0.1) * array.wavelength / (40 * array.spacing)
    psi = math.pi * array.spacing * sin_alpha / array.wavelength
    pattern = np.sin(40 * psi) / np.sin(psi)  # eq. 3, signed; no scatterer lies at psi = 0
    unweighted = c / (pattern / 40)  # the area each stands for x its speckle
    copies = []
    for e in array.element_x:
        path = np.linalg.norm(xyz - np.array([*(q + e * h), height]), axis=1)
        scale = 1.0 + (path - distance) / (2.0 * distance)  # the copy's two-way delay
        copies.append((s * scale, height - (height - z) * scale, unweighted / 40))
    physical = signals(tuple(np.concatenate(part) for part in zip(*copies, strict=True)))

    def off(projector_signals):
        return np.sqrt(np.mean((projector_signals - physical) ** 2) / np.mean(physical**2))

    assert 0.03 < off(signals((s, z, c))) < 0.15
    assert off(signals(draw("broadband")[0])) < 0.005


@pytest.mark.parametrize("mode", ["signal", "baseband"])
def test_a_ping_sounds_the_surface_across_track(rng, mode):
    surface = _slope()
    q, heading = np.array([2.0, 1.0]), 0.7
    config = gate_for(surface, HEIGHT, mode=mode)
    assert config.max_range > (HEIGHT - surface.z.min()) / math.cos(math.radians(45.0))
    result = planar_ping(surface, q, heading, HEIGHT, config=config, rng=rng)
    assert isinstance(result, PlanarPing)
    valid = np.all(np.isfinite(result.soundings), axis=1)
    assert valid.sum() >= 80  # of 91 beams
    xy = result.soundings[valid, :2] - q
    h = np.array([math.cos(heading), math.sin(heading)])
    np.testing.assert_allclose(xy @ h, 0.0, atol=1e-9)  # placed in the transmit plane
    truth = 5.0 + 0.05 * result.soundings[valid, 0] - 0.08 * result.soundings[valid, 1]
    error = result.soundings[valid, 2] - truth
    assert abs(np.median(error)) < 0.05
    assert np.sqrt(np.mean(error**2)) < 0.3


def test_gridding_counts_means_and_spreads(rng):
    soundings = np.column_stack((rng.uniform(0, 2, 400), rng.uniform(0, 1, 400),
                                 rng.normal(-20, 0.3, 400)))  # fmt: skip
    soundings[::37] = np.nan
    gridded = grid_soundings(soundings, [0.0, 1.0, 2.0], [0.0, 0.5, 1.0])
    valid = soundings[np.all(np.isfinite(soundings), axis=1)]
    for row, (y0, y1) in enumerate(((0.0, 0.5), (0.5, 1.0))):
        for column, (x0, x1) in enumerate(((0.0, 1.0), (1.0, 2.0))):
            inside = valid[(valid[:, 0] >= x0) & (valid[:, 0] < x1) & (valid[:, 1] >= y0)
                           & (valid[:, 1] < y1), 2]  # fmt: skip
            assert gridded.count[row, column] == inside.size
            assert gridded.z[row, column] == pytest.approx(inside.mean(), rel=1e-12)
            assert gridded.spread[row, column] == pytest.approx(inside.std(ddof=1), rel=1e-9)
    np.testing.assert_allclose(gridded.x, [0.5, 1.5])


def test_a_swath_is_placed_where_its_soundings_are():
    """One ping heading 30 deg, soundings on a line across track with z = -20 + 0.1 s: the
    mosaic holds them under the line, and nothing away from the swath."""
    heading = math.radians(30.0)
    q = np.array([1.0, -1.0])
    a = np.array([-math.sin(heading), math.cos(heading)])
    s = np.linspace(-6.0, 6.0, 49)
    soundings = np.column_stack((q + s[:, None] * a, -20.0 + 0.1 * s))
    ping = PlanarPing(q, heading, soundings, np.full(s.size, 10.0), np.zeros(s.size))
    mosaic = SwathMosaic((-10.0, 10.0), (-10.0, 10.0), 0.1)
    mosaic.add(ping, along_width=1.0)
    depth = mosaic.image("elevation")
    grid_x, grid_y = np.meshgrid(mosaic.x, mosaic.y)
    offset = np.column_stack((grid_x.ravel() - q[0], grid_y.ravel() - q[1]))
    across = offset @ a
    along = offset @ np.array([math.cos(heading), math.sin(heading)])
    inner = (np.abs(across) < 5.5) & (np.abs(along) < 0.35)
    np.testing.assert_allclose(depth.ravel()[inner], -20.0 + 0.1 * across[inner], atol=0.02)
    outside = (np.abs(across) > 6.3) | (np.abs(along) > 0.7)
    assert np.all(np.isnan(depth.ravel()[outside]))
    np.testing.assert_allclose(mosaic.image("backscatter").ravel()[inner], 20.0, atol=1e-4)


def test_geotiff_round_trip_and_bathymetry_in(tmp_path, rng):
    x = np.arange(0.0, 12.0, 0.5)
    y = np.arange(0.0, 8.0, 0.5)
    depth = -20.0 + rng.standard_normal((y.size, x.size))
    origin = Georeference((500_000.0, 4_100_000.0), "EPSG:32631")
    path = write_geotiff(tmp_path / "m.tif", x, y, {"depth": depth}, georeference=origin)
    with rasterio.open(path) as dataset:
        transform = dataset.transform
        assert (transform.a, transform.e) == (0.5, -0.5)
        assert transform.c == pytest.approx(500_000.0 - 0.25)  # west edge of the first cell
        assert transform.f == pytest.approx(4_100_000.0 + y[-1] + 0.25)
        assert dataset.crs.to_epsg() == 32631
        assert dataset.descriptions == ("depth",)
        np.testing.assert_allclose(dataset.read(1), depth[::-1].astype(np.float32))
    surface, georeference = read_bathymetry(path)
    np.testing.assert_allclose(surface.x, x)
    np.testing.assert_allclose(surface.y, y)
    np.testing.assert_allclose(surface.z, depth.astype(np.float32))
    assert georeference.origin == pytest.approx((500_000.0, 4_100_000.0))
    with pytest.raises(SonarsimInputError, match="exists"):
        write_geotiff(path, x, y, {"depth": depth})
    with rasterio.open(path) as dataset:  # the refused write left the file as it was
        np.testing.assert_allclose(dataset.read(1), depth[::-1].astype(np.float32))


def test_netcdf_bathymetry_with_cf_coordinates(tmp_path):
    east = 300.0 + np.arange(10) * 2.0
    north = 900.0 + np.arange(6)[::-1] * 2.0  # stored north to south
    depth = 10.0 + np.add.outer(north, east) * 1e-3
    data = xr.Dataset(
        {"elevation": (("northing", "easting"), -depth)},
        coords={
            "easting": ("easting", east, {"standard_name": "projection_x_coordinate"}),
            "northing": ("northing", north, {"standard_name": "projection_y_coordinate"}),
        },
    )  # fmt: skip
    data.to_netcdf(tmp_path / "b.nc", engine="h5netcdf")
    surface, georeference = read_bathymetry(tmp_path / "b.nc")
    assert georeference.origin == (300.0, 900.0)
    np.testing.assert_allclose(surface.x, np.arange(10) * 2.0)
    np.testing.assert_allclose(surface.y, np.arange(6) * 2.0)
    np.testing.assert_allclose(surface.z[0, 0], -(10.0 + (900.0 + 300.0) * 1e-3))
    depths, _ = read_bathymetry(tmp_path / "b.nc", positive_down=True)
    np.testing.assert_allclose(depths.z, -surface.z)


def test_bathymetry_files_that_are_not_grids_are_refused(tmp_path):
    (tmp_path / "notes.tif").write_text("not a raster")
    with pytest.raises(SonarsimInputError, match="GeoTIFF"):
        read_bathymetry(tmp_path / "notes.tif")
    (tmp_path / "grid.csv").write_text("1,2\n3,4\n")
    with pytest.raises(SonarsimInputError, match="tif"):
        read_bathymetry(tmp_path / "grid.csv")
    xr.Dataset({"v": (("lat", "lon"), np.zeros((2, 2)))},
               coords={"lat": [0.0, 1.0], "lon": [0.0, 1.0]}).to_netcdf(
        tmp_path / "geo.nc", engine="h5netcdf")  # fmt: skip
    with pytest.raises(SonarsimInputError, match="metres"):
        read_bathymetry(tmp_path / "geo.nc")


SMALL_SURVEY = """
name = "knoll"
[seabed]
kind = "surface"
shape = "seamount"
size = [12.0, 12.0]
cell = 0.25
elevation = 5.0
height = 3.0
width = 2.0
[fleet]
line_height = 30.0
initial_positions = [[-4.0, -3.0], [3.0, 4.0]]
[control]
c_star = 600.0
[simulation]
lower_bound = false
[imaging]
ping_interval = 1.5
cell = 1.0
"""


@pytest.mark.slow
def test_a_small_survey_end_to_end(tmp_path):
    """The lane law on a small seamount, imaged: covered on the full model, soundings in
    nearly every depth cell, the gridded depth within 0.2 m RMS of the surface, and the run
    file (read back whole), GeoTIFF and figures written and readable."""
    import sonarsim

    scenario = sonarsim.parse_scenario(SMALL_SURVEY)
    report = sonarsim.run(scenario, tmp_path, progress=False)
    result, paths = report.result, report.paths
    axis = np.arange(-6.0, 6.0 + 1e-9, 0.25)
    assert isinstance(result, sonarsim.PlanarMissionResult) and result.strategy == "controller"
    assert result.time_to_cover is not None and result.covered_on_true_seabed
    assert result.true_min_coverage >= 1.0
    assert result.cells_filled > 0.95
    assert result.depth_rmse < 0.2
    data = xr.open_dataset(paths["run"], engine="h5netcdf")
    assert data.sizes["x"] == axis.size and data.sizes["vehicle"] == 2
    assert float(data["true_coverage"].min()) / 600.0 == pytest.approx(result.true_min_coverage)
    assert float(data["elevation_estimate"].count()) > 0.95 * data["elevation_estimate"].size
    assert float(data.attrs["time_to_cover"]) == pytest.approx(result.time_to_cover)
    assert data.attrs["law"] == "lanes" and data.attrs["kernel_layout"]  # provenance
    np.testing.assert_allclose(data["seabed_z"].values, scenario.surface.z)
    data.close()
    back = sonarsim.open_run(paths["run"])  # the same result, read back from the file alone
    assert isinstance(back, sonarsim.PlanarMissionResult)
    assert back.scenario.text == scenario.text and back.scenario.name == "knoll"
    for table in ("seabed", "fleet", "sensor", "control", "simulation", "imaging"):
        assert getattr(back.scenario, table) == getattr(scenario, table), table
    np.testing.assert_array_equal(back.surface.z, scenario.surface.z)
    for name in ("time", "positions", "headings", "controls", "modes", "coverage", "snapshots"):
        np.testing.assert_array_equal(getattr(back, name), getattr(result, name))
    np.testing.assert_array_equal(back.true_coverage, result.true_coverage)
    np.testing.assert_array_equal(back.gridded.z, result.gridded.z)
    np.testing.assert_array_equal(back.mosaic.elevation, result.mosaic.elevation)
    assert (back.n_pings, back.depth_rmse, back.seed) == (result.n_pings, result.depth_rmse, 0)
    assert back.true_min_coverage == result.true_min_coverage
    with rasterio.open(paths["geotiff"]) as dataset:
        assert dataset.count == 2 and dataset.transform.a == 0.25
        assert dataset.descriptions == ("elevation", "backscatter")
        assert dataset.units == ("m", "dB") and "z up" in dataset.tags()["elevation"]
    for figure in paths["figures"]:
        assert figure.stat().st_size > 10_000
    with pytest.raises(SonarsimInputError, match="exists"):
        sonarsim.run(scenario, tmp_path, progress=False)


def test_files_that_are_not_run_files_are_refused(tmp_path):
    import sonarsim

    with h5py.File(tmp_path / "other.h5", "w") as handle:
        handle.attrs["format"] = "something else"
    with pytest.raises(sonarsim.RunFileError, match="not a sonarsim run file"):
        sonarsim.open_run(tmp_path / "other.h5")
    (tmp_path / "text.h5").write_text("hello")
    with pytest.raises(sonarsim.RunFileError, match="not an HDF5"):
        sonarsim.open_run(tmp_path / "text.h5")


def test_bad_ping_input_is_refused(rng):
    surface = _slope(half=5.0)
    with pytest.raises(SonarsimInputError, match="position"):
        planar_ping(surface, (np.nan, 0.0), 0.0, HEIGHT, rng=rng)
    with pytest.raises(SonarsimInputError, match="no seabed"):
        planar_ping(elevation_on(surface, beyond="nothing"), (500.0, 0.0), 0.0, HEIGHT,
                    config=gate_for(surface, HEIGHT), rng=rng)  # fmt: skip
    with pytest.raises(SonarsimInputError, match="beyond"):
        elevation_on(surface, beyond="mirror")
    with pytest.raises(SonarsimInputError, match="resolution"):
        SwathMosaic((0, 1), (0, 1), 0.0)
    with pytest.raises(SonarsimInputError, match="shape"):
        grid_soundings(np.zeros((3, 2)), [0, 1], [0, 1])


def test_the_seabed_goes_on_at_its_edge_values_beyond_the_grid(rng):
    surface = _slope(half=5.0)  # z = 5 + 0.05 x - 0.08 y on [-5, 5]^2
    inside = elevation_on(surface)
    x, y = np.array([-9.0, 12.0, 2.0, 30.0]), np.array([1.0, -3.0, 40.0, -50.0])
    # the nearest point of the square: x and y clipped to [-5, 5]
    expected = 5.0 + 0.05 * np.clip(x, -5, 5) - 0.08 * np.clip(y, -5, 5)
    assert np.allclose(inside(x, y), expected, atol=1e-12)
    assert np.all(np.isnan(elevation_on(surface, beyond="nothing")(x, y)))
    # a flat seabed ends nowhere: a ping straddling its edge sounds the same depth both sides
    axis = np.arange(-5.0, 5.001, 0.25)
    flat = analytic_surface("flat", axis, axis, elevation=5.0)
    ping = planar_ping(flat, (4.0, 0.0), math.pi / 2, HEIGHT, rng=rng)  # swath along x
    found = np.isfinite(ping.soundings[:, 2])
    beyond = found & (ping.soundings[:, 0] > 6.0)
    assert np.count_nonzero(beyond) > 10
    # the peak detector's scatter (0.19 m RMS in one ping over a seamount), no edge bias
    assert abs(np.median(ping.soundings[beyond, 2]) - 5.0) < 0.05
