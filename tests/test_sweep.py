"""Sweeps on Dask: a 12-run grid completes; a SIGKILLed sweep resumes without recomputing."""

from pathlib import Path

import h5py
import pytest

import sonarsim
from sonarsim import SweepSpecError, read_index
from sonarsim.sweep import load_sweep_spec, run_sweep
from tests.conftest import sweep_killed_after

pytestmark = pytest.mark.slow

SPEC = """
name = "test-grid"
base = "paper"
seeds = [0, 1, 2]
[grid]
"fleet.n_vehicles" = [1, 2]
"control.target_selection" = ["nearest", "fleet_aware"]
[set]
"seabed.n_points" = 401
"simulation.time_step" = 0.05
"simulation.duration" = {duration}
"""


def write_spec(folder, duration=10.0, text=None):
    path = Path(folder) / "spec.toml"
    path.write_text(text if text is not None else SPEC.format(duration=duration))
    return path


def finished_runs(folder):
    return sorted(p for p in Path(folder).glob("run_*.h5"))


def test_sweep_of_12_runs_on_the_local_cluster(tmp_path):
    spec = write_spec(tmp_path)
    index = run_sweep(spec, tmp_path / "out", n_workers=2, progress=False)
    table = read_index(index)
    assert len(table["file"]) == 12 == len(finished_runs(tmp_path / "out"))
    assert sorted(set(table["fleet.n_vehicles"])) == [1, 2]
    assert set(table["control.target_selection"]) == {"nearest", "fleet_aware"}
    with h5py.File(index, "r") as handle:
        first = next(iter(handle["runs"]))
        assert handle["runs"][first].attrs["format"] == "sonarsim-run"  # external link resolves
    runs = {p.name: sonarsim.open_run(p) for p in finished_runs(tmp_path / "out")}
    for name, n_vehicles, seed in zip(
        table["file"], table["fleet.n_vehicles"], table["seed"], strict=True
    ):
        assert runs[name].positions.shape[1] == n_vehicles and runs[name].seed == seed
    check_xarray_views(tmp_path / "out", table, runs)


def check_xarray_views(folder, table, runs):
    """index.h5 opens in xarray over a named run dimension; open_sweep holds every run."""
    import warnings

    import numpy as np
    import xarray as xr

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no phony_dim warning
        with xr.open_dataset(folder / "index.h5", engine="h5netcdf") as index:
            assert index["seed"].dims == ("run",) and index.sizes["run"] == 12
            assert list(index["file"].values) == list(table["file"])
    swept = sonarsim.open_sweep(folder)
    assert swept.sizes["run"] == 12 and set(swept["vehicle"].values) == {0, 1}
    for run_id, name in zip(table["run"], table["file"], strict=True):
        one = swept.sel(run=run_id)
        result = runs[name]
        assert str(one["file"].values) == name
        steps = result.error.shape[0]
        np.testing.assert_array_equal(one["error"].values[:steps], result.error)
        assert np.all(np.isnan(one["error"].values[steps:]))  # padded after its end
        n_vehicles = result.positions.shape[1]
        np.testing.assert_array_equal(
            one["positions"].values[:steps, :n_vehicles], result.positions
        )
        cover = np.nan if result.time_to_cover is None else result.time_to_cover
        np.testing.assert_equal(float(one["time_to_cover"]), cover)
        assert float(one["time_lower_bound"]) == result.time_lower_bound
        np.testing.assert_equal(float(one["min_separation"]), result.min_separation)
        assert float(one["true_min_coverage"]) == result.true_min_coverage
        assert bool(one["covered_on_true_seabed"]) == result.covered_on_true_seabed
        np.testing.assert_equal(float(one["cover_over_limit"]), cover / result.time_lower_bound)
    assert swept["fleet.n_vehicles"].dtype == np.int64
    assert "time_to_cover" not in swept.attrs and swept.attrs["format"] == "sonarsim-sweep"
    by_folder = sonarsim.read_index(folder)  # the folder, as open_sweep takes it
    assert list(by_folder["file"]) == list(table["file"])


def test_killed_sweep_resumes_without_recomputing_finished_runs(tmp_path):
    spec = write_spec(tmp_path, duration=150.0)
    out = tmp_path / "out"
    before = sweep_killed_after(spec, out, finished_runs, least=3, timeout=240)
    assert 3 <= len(before) < 12, "the kill should land half-way"
    for path in before:
        sonarsim.open_run(out / path)  # every file left under a final name is complete
    index = run_sweep(spec, out, n_workers=2, progress=False)
    after = {p.name: (p.stat().st_ino, p.stat().st_mtime_ns) for p in finished_runs(out)}
    assert len(after) == 12
    for name, stamp in before.items():
        assert after[name] == stamp, f"{name} was recomputed"
    assert not list(out.glob(".*.part")), "temporaries of the killed runs are cleaned up"
    table = read_index(index)
    assert len(table["file"]) == 12
    for path in finished_runs(out):
        sonarsim.open_run(path)


def test_a_foreign_file_under_a_run_name_is_never_overwritten(tmp_path):
    spec = write_spec(tmp_path)
    plan = load_sweep_spec(spec)
    out = tmp_path / "out"
    out.mkdir()
    squatter = out / plan.runs[0].file_name
    squatter.write_bytes(b"not a run")
    with pytest.raises(SweepSpecError, match="not overwritten"):
        run_sweep(spec, out, n_workers=1, progress=False)
    assert squatter.read_bytes() == b"not a run"


@pytest.mark.parametrize(
    "text, fragment",
    [
        ('seeds = [0]\n[grid]\n"fleet.n_vehicles" = [0, 2]\n', "fleet.n_vehicles"),
        ('[grid]\n"fleet.wheels" = [1]\n', "fleet.wheels"),
        ('[grid]\n"control.c_star" = []\n', "non-empty list"),
        ('colour = "red"\n', "unknown key 'colour'"),
        ("seeds = [-1]\n", "seeds"),
        ('strategy = "spiral"\n', "strategy"),
        ('[set]\n"sensor.sound_speed" = -1.0\n', "sensor.sound_speed"),
        ('base = "nowhere.toml"\n', "cannot read scenario"),
    ],
)
def test_bad_specs_fail_before_any_work(tmp_path, text, fragment):
    spec = write_spec(tmp_path, text=text)
    out = tmp_path / "out"
    with pytest.raises(SweepSpecError, match=fragment):
        run_sweep(spec, out, progress=False)
    assert not out.exists()


def test_unwritable_output_fails_before_any_work(tmp_path):
    spec = write_spec(tmp_path)
    blocker = tmp_path / "file"
    blocker.write_text("a file, not a folder")
    with pytest.raises(SweepSpecError, match="not writable"):
        run_sweep(spec, blocker / "out", progress=False)


def test_command_line_reports_bad_spec_in_one_line(tmp_path, capsys):
    from sonarsim.cli import main

    spec = write_spec(tmp_path, text='[grid]\n"fleet.n_vehicles" = "two"\n')
    assert main(["sweep", str(spec), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "fleet.n_vehicles" in err


def test_shipped_sweep_spec_is_valid():
    spec = load_sweep_spec(Path(__file__).resolve().parent.parent / "data/sweeps/fleet_size.toml")
    assert len(spec.runs) == 18 and spec.grid_keys == (
        "fleet.n_vehicles",
        "control.target_selection",
    )


def test_sweep_on_an_existing_scheduler(tmp_path):
    from dask.distributed import LocalCluster

    spec = write_spec(
        tmp_path,
        text='seeds = [0, 1]\n[set]\n"seabed.n_points" = 201\n'
        '"simulation.duration" = 2.0\n"simulation.time_step" = 0.05\n',
    )
    with LocalCluster(
        n_workers=1, threads_per_worker=1, processes=True, dashboard_address=":0"
    ) as cluster:
        index = run_sweep(
            spec, tmp_path / "out", scheduler=cluster.scheduler_address, progress=False
        )
    assert len(read_index(index)["file"]) == 2


def test_a_misspelt_key_names_the_spec_file_and_the_likely_key(tmp_path):
    for table in ("set", "grid"):
        value = "1500" if table == "set" else "[1500, 3000]"
        text = f'name = "typo"\n[{table}]\n"control.cstar" = {value}\n'
        with pytest.raises(SweepSpecError, match=r"spec\.toml: .*did you mean 'control\.c_star'"):
            load_sweep_spec(write_spec(tmp_path, text=text))
