"""Run files: round trip, atomic writes, and clear errors for files that are not ours."""

import dataclasses

import h5py
import numpy as np
import pytest

import sonarsim
from sonarsim import RunFileError, open_run, write_run
from sonarsim.io import line as line_run_file


@pytest.fixture(scope="module")
def small_result():
    from .conftest import SMALL_SCENARIO

    return sonarsim.run_mission(sonarsim.parse_scenario(SMALL_SCENARIO), seed=0)


def test_round_trip_every_field(tmp_path, small_result):
    path = write_run(tmp_path / "run.h5", small_result)
    back = open_run(path)
    pairs = [(small_result, back, f.name) for f in dataclasses.fields(small_result)]
    history = (small_result.history, back.history)
    pairs += [(*history, f.name) for f in dataclasses.fields(small_result.history)]
    for original, copy, name in pairs:
        a, b = getattr(original, name), getattr(copy, name)
        if dataclasses.is_dataclass(a) and name == "history":
            continue  # compared field by field
        if isinstance(a, np.ndarray):
            np.testing.assert_array_equal(a, b)
            assert a.dtype == b.dtype
        else:
            assert a == b, name


def test_file_has_units_and_dimension_scales(tmp_path, small_result):
    path = write_run(tmp_path / "run.h5", small_result)
    with h5py.File(path, "r") as handle:
        assert handle.attrs["format"] == "sonarsim-run"
        assert handle["positions"].attrs["units"] == "m"
        assert handle["positions"].dims[0][0].name == "/time"
        assert handle["positions"].dims[1][0].name == "/vehicle"
        assert handle["coverage_snapshots"].dims[1][0].name == "/x"
        assert handle["scenario"].attrs["control.c_star"] == 6000.0
        assert "c_star = 6000.0" in handle["scenario"].attrs["toml"]
        # what the numbers depend on beyond scenario and seed (sonarsim.io.provenance)
        from sonarsim._kernels.das_polyphase import GROUP

        assert f"das_polyphase_group={GROUP};" in handle.attrs["kernel_layout"]
        assert "fma_contraction=on" in handle.attrs["kernel_layout"]
        assert handle.attrs["cpu"] and "avx2" in handle.attrs["cpu_features"]


def test_existing_file_is_not_overwritten_silently(tmp_path, small_result):
    path = tmp_path / "run.h5"
    path.write_bytes(b"precious")
    with pytest.raises(sonarsim.SonarsimInputError, match="overwrite"):
        write_run(path, small_result)
    assert path.read_bytes() == b"precious"
    write_run(path, small_result, overwrite=True)
    assert open_run(path).seed == 0


def test_interrupted_write_leaves_no_file(tmp_path, small_result, monkeypatch):
    path = tmp_path / "run.h5"
    path.write_bytes(b"previous run")

    def broken(handle, result):
        handle.create_dataset("time", data=result.time)
        raise KeyboardInterrupt

    monkeypatch.setattr(line_run_file, "_write", broken)
    with pytest.raises(KeyboardInterrupt):
        write_run(path, small_result, overwrite=True)
    assert path.read_bytes() == b"previous run"  # the old file survives
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.h5"]  # no temporary left


def test_not_ours_unknown_version_truncated(tmp_path, small_result):
    text = tmp_path / "notes.h5"
    text.write_text("not hdf5 at all")
    with pytest.raises(RunFileError, match="not an HDF5 file"):
        open_run(text)
    foreign = tmp_path / "foreign.h5"
    with h5py.File(foreign, "w") as handle:
        handle["data"] = np.arange(3)
    with pytest.raises(RunFileError, match="not a sonarsim run"):
        open_run(foreign)
    future = write_run(tmp_path / "future.h5", small_result)
    with h5py.File(future, "r+") as handle:
        handle.attrs["layout_version"] = 99
    with pytest.raises(RunFileError, match="layout version 99"):
        open_run(future)
    good = write_run(tmp_path / "good.h5", small_result)
    truncated = tmp_path / "truncated.h5"
    truncated.write_bytes(good.read_bytes()[: good.stat().st_size // 2])
    with pytest.raises(RunFileError):
        open_run(truncated)
    missing = write_run(tmp_path / "missing.h5", small_result)
    with h5py.File(missing, "r+") as handle:
        del handle["coverage"]
    with pytest.raises(RunFileError, match="missing coverage"):
        open_run(missing)
    with pytest.raises(RunFileError, match="no such file"):
        open_run(tmp_path / "nothing.h5")


def test_xarray_opens_a_run_with_named_dimensions_and_units(tmp_path, small_result):
    import xarray

    path = write_run(tmp_path / "run.h5", small_result)
    with xarray.open_dataset(path, engine="h5netcdf") as ds:
        assert ds["positions"].dims == ("time", "vehicle")
        assert ds["coverage_snapshots"].dims == ("snapshot_time", "x")
        assert ds["positions"].attrs["units"] == "m"
        np.testing.assert_array_equal(ds["time"].values, small_result.time)
        np.testing.assert_array_equal(ds["x"].values, small_result.domain_x)
        np.testing.assert_array_equal(ds["coverage"].values, small_result.coverage)
        assert ds.attrs["format"] == "sonarsim-run"


def test_one_reader_and_one_error_family_for_both_kinds():
    """open_run reads either kind by the file's format; every refusal is a RunFileError."""
    from sonarsim.io.header import FORMATS
    from sonarsim.io.runfile import RUN_FILE_KINDS

    assert {kind for kind, _ in FORMATS.values()} == set(RUN_FILE_KINDS) == {"line", "plane"}
    assert issubclass(RunFileError, sonarsim.SonarsimInputError)
    assert not hasattr(sonarsim, "read_run")


def test_a_run_file_of_an_earlier_version_reads_with_renamed_keys(tmp_path, small_result):
    """Run files written before the angle keys took _deg still read back (their scenario
    migrated); a scenario file a user types with the old name gets an error instead."""
    path = write_run(tmp_path / "run.h5", small_result)
    with h5py.File(path, "r+") as handle:
        text = str(handle["scenario"].attrs["toml"])
        assert "steering_angle_deg = 0.0" in text
        handle["scenario"].attrs["toml"] = text.replace("steering_angle_deg", "steering_angle")
    back = open_run(path)
    assert back.scenario == small_result.scenario
