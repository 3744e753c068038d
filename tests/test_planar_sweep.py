"""Sweeps of planar surveys on Dask: a 2 values x 2 seeds grid over a planar base, killed
part-way and resumed without recomputing, indexed, and opened with open_sweep."""

from pathlib import Path

import numpy as np
import pytest
import rasterio
from affine import Affine

import sonarsim
from sonarsim import SweepSpecError, read_index
from sonarsim.sweep import load_sweep_spec, run_sweep
from tests.conftest import sweep_killed_after

BASE = """
name = "tiny-knoll"
[seabed]
kind = "surface"
shape = "seamount"
size = [6.0, 6.0]
cell = 0.5
elevation = 5.0
height = 1.0
width = 1.5
[fleet]
n_vehicles = 2
line_height = 30.0
[control]
c_star = 200.0
[simulation]
duration = 120.0
lower_bound = false
[imaging]
ping_interval = 8.0
cell = 1.0
"""

SPEC = """
name = "plane-grid"
base = "tiny.toml"
seeds = [0, 1]
[grid]
"control.c_star" = [150.0, 200.0]
[set]
"fleet.min_separation" = 1.5
"""


def write_spec(folder, text=SPEC):
    folder = Path(folder)
    (folder / "tiny.toml").write_text(BASE)
    path = folder / "spec.toml"
    path.write_text(text)
    return path


def finished_runs(folder):
    return sorted(Path(folder).glob("run_*.h5"))


def test_a_planar_spec_plans_every_run_on_the_planes_keys(tmp_path):
    plan = load_sweep_spec(write_spec(tmp_path))
    assert len(plan.runs) == 4 and len({r.run_id for r in plan.runs}) == 4
    for run in plan.runs:
        scenario = sonarsim.parse_scenario(run.scenario_toml)
        assert isinstance(scenario, sonarsim.PlanarScenario)
        assert scenario.control.c_star == run.parameters["control.c_star"]
        assert scenario.fleet.min_separation == 1.5  # the [set] override
        assert scenario.seabed.size == (6.0, 6.0) and scenario.name == "tiny-knoll"


@pytest.mark.parametrize(
    "text, fragment",
    [
        ('base = "tiny.toml"\n[grid]\n"seabed.n_points" = [201]\n', "seabed.n_points"),
        ('base = "tiny.toml"\n[grid]\n"control.cstar" = [1.0]\n', "did you mean 'control.c_star'"),
        ('base = "tiny.toml"\n[grid]\n"fleet.n_vehicles" = [2, 0]\n', "fleet.n_vehicles"),
        ('base = "tiny.toml"\n[set]\n"seabed.slope" = 0.2\n', "seabed.slope"),
    ],
)
def test_a_bad_planar_spec_fails_before_any_work(tmp_path, text, fragment):
    spec = write_spec(tmp_path, text)
    out = tmp_path / "out"
    with pytest.raises(SweepSpecError, match=fragment):
        run_sweep(spec, out, progress=False)
    assert not out.exists()


def test_a_planar_base_from_a_bathymetry_file_runs_from_any_folder(tmp_path, monkeypatch):
    """The base's seabed.file is relative to the base; each run's text names it absolutely."""
    rng = np.random.default_rng(7)
    depth = 25.0 + 0.3 * rng.standard_normal((9, 9))
    with rasterio.open(
        tmp_path / "patch.tif", "w", driver="GTiff", width=9, height=9, count=1,
        dtype="float64", crs="EPSG:32631", transform=Affine(0.5, 0.0, 5e5, 0.0, -0.5, 4e6),
    ) as dataset:  # fmt: skip
        dataset.write(depth, 1)
    base = 'name = "patch"\n[seabed]\nkind = "surface"\nfile = "patch.tif"\npositive_down = true\n'
    (tmp_path / "survey").mkdir()
    (tmp_path / "survey" / "base.toml").write_text(base.replace('"patch.tif"', '"../patch.tif"'))
    spec = tmp_path / "survey" / "spec.toml"
    spec.write_text('base = "base.toml"\n[grid]\n"fleet.n_vehicles" = [1, 2]\n')
    plan = load_sweep_spec(spec)
    monkeypatch.chdir("/")  # parsed elsewhere than beside the base, as a Dask worker may
    for run in plan.runs:
        scenario = sonarsim.parse_scenario(run.scenario_toml)
        assert Path(scenario.seabed.file).is_absolute()
        assert Path(scenario.seabed.file) == (tmp_path / "patch.tif").resolve()
        np.testing.assert_allclose(np.sort(scenario.surface.z.ravel()), np.sort(-depth.ravel()))


@pytest.mark.slow
def test_a_killed_planar_sweep_resumes_and_opens_as_one_data_set(tmp_path):
    spec = write_spec(tmp_path)
    out = tmp_path / "out"
    before = sweep_killed_after(spec, out, finished_runs, least=1, timeout=400)
    assert 1 <= len(before) < 4, "the kill should land part-way"
    index = run_sweep(spec, out, n_workers=2, progress=False)
    after = {p.name: (p.stat().st_ino, p.stat().st_mtime_ns) for p in finished_runs(out)}
    assert len(after) == 4
    for name, stamp in before.items():
        assert after[name] == stamp, f"{name} was recomputed"
    assert not list(out.glob(".*.part"))
    table = read_index(index)
    assert sorted(table["control.c_star"]) == [150.0, 150.0, 200.0, 200.0]
    swept = sonarsim.open_sweep(out)
    assert swept.sizes["run"] == 4 and swept.sizes["x"] == 13 and swept.sizes["y"] == 13
    for run_id, name, c_star in zip(table["run"], table["file"], table["control.c_star"],
                                    strict=True):  # fmt: skip
        run = sonarsim.open_run(out / name)
        assert isinstance(run, sonarsim.PlanarMissionResult) and run.c_star == c_star
        assert run.covered_on_true_seabed  # the full model on the recorded tracks
        one = swept.sel(run=run_id)
        assert float(one["depth_rmse"]) == pytest.approx(run.depth_rmse)
        assert float(one["true_min_coverage"]) == pytest.approx(run.true_min_coverage)
        assert bool(one["covered_on_true_seabed"])
        steps = run.error.shape[0]
        np.testing.assert_array_equal(one["error"].values[:steps], run.error)
        np.testing.assert_array_equal(one["seabed_z"].values, run.surface.z)
    assert np.isnan(table["profile_rmse"]).all()  # a line imaging outcome only


def test_the_shipped_planar_sweep_spec_is_valid():
    spec = load_sweep_spec(
        Path(__file__).resolve().parent.parent / "data/sweeps/plane_fleet_size.toml"
    )
    assert len(spec.runs) == 4 and spec.grid_keys == ("fleet.n_vehicles",)
    sizes = sorted(sonarsim.parse_scenario(r.scenario_toml).fleet.n_vehicles for r in spec.runs)
    assert sizes == [2, 2, 4, 4]
