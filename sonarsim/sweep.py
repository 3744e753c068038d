"""Sweeps: a grid of scenario parameters x seeds, run in parallel on Dask, resumable.

A sweep spec is a TOML file:

    name = "fleet-size"              # optional
    base = "paper"                   # a shipped scenario name, or a path relative to the spec
    seeds = [0, 1, 2]                # default [0]
    strategy = "controller"          # or "lawnmower"
    [grid]                           # every combination of these values is run
    "fleet.n_vehicles" = [1, 2, 4]
    "control.target_selection" = ["nearest", "fleet_aware"]
    [set]                            # fixed overrides for every run
    "simulation.duration" = 600.0

The base may be a line scenario or a planar survey (``[seabed] kind = "surface"``, e.g.
``base = "plane_seamount"`` with ``"fleet.n_vehicles" = [2, 4]``); the keys are those of the
base's kind (docs/scenario_keys.md). A planar run's scenario is the base's TOML tables with the
overrides applied, its ``seabed.file`` (a bathymetry grid) made absolute, so every run's text
stands alone on this machine. Every run is checked (its scenario validated) before any work
starts. Each run is stored as
``run_<id>.h5`` where id hashes the scenario text, the seed and the strategy, written to a
temporary name and renamed by the worker, so a sweep killed at any moment loses only the
runs in flight. Running the same sweep again skips the finished runs after verifying them
(their stored scenario, seed and strategy must be the expected ones) and computes the rest;
a file under a run's name that is not that finished run stops the sweep with an error, never
overwritten. ``index.h5`` holds a table of parameters and outcomes and an HDF5 external link
to every run file.
"""

from __future__ import annotations

import dataclasses
import difflib
import hashlib
import itertools
import os
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numba
import numpy as np

from sonarsim.display import CountDisplay
from sonarsim.errors import RunFileError, ScenarioError, SweepSpecError
from sonarsim.io.runfile import open_run, write_run
from sonarsim.io.sweep_index import write_index
from sonarsim.missions.run import STRATEGIES, run_mission
from sonarsim.scenario.line_tables import TABLES
from sonarsim.scenario.load import load_scenario, parse_scenario
from sonarsim.scenario.plane import PlanarScenario
from sonarsim.scenario.plane_tables import PLANAR_TABLES
from sonarsim.scenario.schema import toml_text
from sonarsim.scenario.shipped import shipped_scenario_path

SPEC_KEYS = ("name", "base", "seeds", "strategy", "grid", "set")


@dataclass(frozen=True)
class PlannedRun:
    """One run of a sweep: its parameters, scenario text, seed, strategy and file name.

    Attributes
    ----------
    parameters : dict
        Swept key ("table.key") -> its value in this run (the grid's combination).
    scenario_toml : str
        The run's scenario as TOML text (the base, the ``[set]`` overrides and the
        parameters).
    seed : int
        The run's seed, >= 0.
    strategy : str
        "controller" or "lawnmower".
    """

    parameters: dict
    scenario_toml: str
    seed: int
    strategy: str

    @property
    def run_id(self) -> str:
        """The run's id: 16 hex digits of the SHA-1 of its scenario text, seed and strategy."""
        text = f"{self.scenario_toml}\nseed={self.seed}\nstrategy={self.strategy}\n"
        return hashlib.sha1(text.encode()).hexdigest()[:16]

    @property
    def file_name(self) -> str:
        """The run file's name in the sweep's folder, ``run_<id>.h5``."""
        return f"run_{self.run_id}.h5"


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep: its name and every planned run.

    Attributes
    ----------
    name : str
        The sweep's name (the spec's ``name``, else the spec file's name).
    runs : tuple of PlannedRun
        Every planned run: each grid combination times each seed.
    grid_keys : tuple of str
        The swept keys ("table.key"), in the spec's order.
    """

    name: str
    runs: tuple
    grid_keys: tuple


def _base_scenario(base, spec_dir):
    path = shipped_scenario_path(base) or spec_dir / base
    scenario = load_scenario(path)
    if isinstance(scenario, PlanarScenario):
        return PlanarBase.of(scenario, Path(path).parent)
    return scenario


@dataclass(frozen=True)
class PlanarBase:
    """A planar sweep's base: the survey's TOML tables, to which a run's overrides are
    applied before the whole text is validated (a PlanarScenario is built from its tables,
    so the overrides are made on them).

    Attributes
    ----------
    name : str
        The base scenario's name.
    tables : dict
        Its TOML tables (``tomllib.loads`` of its text), ``seabed.file`` made absolute.
    """

    name: str
    tables: dict

    @classmethod
    def of(cls, scenario: PlanarScenario, folder: Path) -> PlanarBase:
        """The base of a planar survey read from a file in ``folder``."""
        tables = tomllib.loads(scenario.text)
        tables.pop("name", None)
        seabed = tables.setdefault("seabed", {})
        if isinstance(seabed.get("file"), str) and not Path(seabed["file"]).is_absolute():
            seabed["file"] = str((folder / seabed["file"]).resolve())
        return cls(scenario.name, tables)

    def replace_key(self, table: str, key: str, value: object) -> PlanarBase:
        """A copy with ``[table] key = value`` (checked when the text is validated)."""
        tables = {name: dict(section) for name, section in self.tables.items()}
        tables.setdefault(table, {})[key] = list(value) if isinstance(value, tuple) else value
        return PlanarBase(self.name, tables)

    def to_toml(self) -> str:
        """The survey's TOML text, validated (a bad value raises ScenarioError)."""
        lines = [f"name = {toml_text(self.name)}"]
        for table, section in self.tables.items():
            lines.append(f"\n[{table}]")
            lines.extend(f"{key} = {toml_text(value)}" for key, value in section.items())
        text = "\n".join(lines) + "\n"
        parse_scenario(text)
        return text


def _scenario_keys(scenario):
    tables = PLANAR_TABLES if isinstance(scenario, PlanarBase) else TABLES
    return [
        f"{table}.{f.name}" for table, config in tables.items() for f in dataclasses.fields(config)
    ]


def _override(scenario, dotted, value):
    keys = _scenario_keys(scenario)
    if dotted not in keys:
        likely = difflib.get_close_matches(dotted, keys, n=1, cutoff=0.6)
        hint = f"; did you mean {likely[0]!r}?" if likely else " (table.key, e.g. fleet.n_vehicles)"
        raise SweepSpecError(f"{dotted!r}: not a scenario key{hint}")
    table, _, key = dotted.partition(".")
    if isinstance(scenario, PlanarBase):
        return scenario.replace_key(table, key, value)
    if isinstance(value, list):
        value = tuple(value)
    section = dataclasses.replace(getattr(scenario, table), **{key: value})
    return scenario.replace(**{table: section})


def load_sweep_spec(path: str | os.PathLike) -> SweepSpec:
    """Read and validate a sweep spec; every run's scenario is validated here.

    Parameters
    ----------
    path : str or os.PathLike
        The sweep spec (TOML); a relative ``base`` path is looked for beside it.

    Returns
    -------
    SweepSpec
        The sweep's name, its planned runs and its grid's keys.

    Raises
    ------
    SweepSpecError
        The spec cannot be read, is not TOML, holds an unknown or bad key, a base or an
        override that is not a valid scenario, or more than 100,000 runs.
    """
    path = Path(path)
    try:
        raw = tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError) as exc:
        raise SweepSpecError(f"cannot read sweep spec {str(path)!r}: {exc}") from None
    except tomllib.TOMLDecodeError as exc:
        raise SweepSpecError(f"{path.name}: not valid TOML: {exc}") from None
    unknown = sorted(set(raw) - set(SPEC_KEYS))
    if unknown:
        raise SweepSpecError(
            f"{path.name}: unknown key {unknown[0]!r}: a sweep spec has {', '.join(SPEC_KEYS)}"
        )
    name = raw.get("name", path.stem)
    if not isinstance(name, str) or not name:
        raise SweepSpecError(f"{path.name}: name = {name!r}: must be a non-empty string")
    base = raw.get("base", "paper")
    seeds = raw.get("seeds", [0])
    if not (
        isinstance(seeds, list)
        and seeds
        and all(isinstance(s, int) and not isinstance(s, bool) and s >= 0 for s in seeds)
        and len(set(seeds)) == len(seeds)
    ):
        raise SweepSpecError(f"{path.name}: seeds = {seeds!r}: must be distinct integers >= 0")
    strategy = raw.get("strategy", "controller")
    if strategy not in STRATEGIES:
        raise SweepSpecError(
            f"{path.name}: strategy = {strategy!r}: must be one of {', '.join(STRATEGIES)}"
        )
    grid = raw.get("grid", {})
    fixed = raw.get("set", {})
    for key, table in (("grid", grid), ("set", fixed)):
        if not isinstance(table, dict):
            raise SweepSpecError(f"{path.name}: {key} must be a table [{key}]")
    for key, values in grid.items():
        if not isinstance(values, list) or not values:
            raise SweepSpecError(
                f"{path.name}: grid {key!r} = {values!r}: must be a non-empty list"
            )
    try:
        scenario = _base_scenario(str(base), path.parent)
        for key, value in fixed.items():
            scenario = _override(scenario, key, value)
    except (ScenarioError, SweepSpecError) as exc:
        raise SweepSpecError(f"{path.name}: base or [set]: {exc}") from None
    keys = tuple(grid)
    runs = []
    for combination in itertools.product(*(grid[k] for k in keys)):
        parameters = dict(zip(keys, combination, strict=True))
        variant = scenario
        try:
            for key, value in parameters.items():
                variant = _override(variant, key, value)
            text = variant.to_toml()
        except (ScenarioError, SweepSpecError, TypeError) as exc:
            raise SweepSpecError(f"{path.name}: grid {parameters}: {exc}") from None
        for seed in seeds:
            runs.append(PlannedRun(parameters, text, seed, strategy))
    if len(runs) > 100_000:
        raise SweepSpecError(f"{path.name}: {len(runs)} runs is more than 100,000")
    return SweepSpec(name=name, runs=tuple(runs), grid_keys=keys)


def run_one(
    scenario_toml: str, seed: int, strategy: str, path: str | os.PathLike
) -> dict[str, float]:
    """Run one mission and write it (a Dask task: module-level and picklable). The mission
    uses one Numba thread: the parallelism is across Dask workers.

    Parameters
    ----------
    scenario_toml : str
        The scenario's TOML (a line scenario or a planar survey).
    seed : int
        >= 0: the deployment, speckle and noise.
    strategy : str
        "controller" or "lawnmower".
    path : str or os.PathLike
        The run file to write (atomically; an existing file raises).

    Returns
    -------
    dict of str to float
        The run's outcomes as the index keeps them (SUMMARY_UNITS names them, in their
        units).
    """
    numba.set_num_threads(1)
    result = run_mission(parse_scenario(scenario_toml), seed=seed, strategy=strategy)
    write_run(path, result)
    return _summary(result)


def _summary(result):
    """A run's outcomes as the index keeps them (SUMMARY_UNITS names them)."""
    imaging = getattr(result, "imaging", None)  # the line's imaging outcome
    cover = np.nan if result.time_to_cover is None else result.time_to_cover
    return {
        "time_to_cover": cover,
        "time_lower_bound": result.time_lower_bound,
        "cover_over_limit": cover / result.time_lower_bound,
        "energy_bound": getattr(result, "energy_bound", np.nan),  # the line's only
        "min_separation": result.min_separation,
        "true_min_coverage": result.true_min_coverage,
        "covered_on_true_seabed": float(result.covered_on_true_seabed),
        "profile_rmse": np.nan if imaging is None else imaging.profile_rmse,
        "depth_rmse": getattr(result, "depth_rmse", np.nan),
        "wall_time": result.wall_time,
    }


def verify_run(path: str | os.PathLike, run: PlannedRun) -> dict[str, float]:
    """The summary of a finished run file, after checking it is the planned run.

    Parameters
    ----------
    path : str or os.PathLike
        The run file found under the planned run's name.
    run : PlannedRun
        The run the sweep planned under that name.

    Returns
    -------
    dict of str to float
        The run's outcomes as the index keeps them (SUMMARY_UNITS names them).

    Raises
    ------
    RunFileError
        The file is not a readable run file, or holds another run (its scenario, seed or
        strategy differ).
    """
    result = open_run(path)
    planned = parse_scenario(run.scenario_toml)
    stored, expected = (
        (result.scenario.text, run.scenario_toml)
        if isinstance(planned, PlanarScenario)  # a planar run file keeps the text it ran
        else (result.scenario.to_toml(), planned.to_toml())
    )
    if (
        result.kind != planned.kind
        or stored != expected
        or result.seed != run.seed
        or result.strategy != run.strategy
    ):
        raise RunFileError(f"{path}: holds another run than the sweep planned under this name")
    return _summary(result)


def _prepare_folder(folder):
    folder = Path(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        probe = folder / f".write-test-{os.getpid()}"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as exc:
        raise SweepSpecError(f"--out {folder}: not writable ({exc.strerror})") from None
    for stale in folder.glob(".run_*.h5.*.part"):  # temporaries of runs killed in flight
        stale.unlink(missing_ok=True)
    return folder


def run_sweep(
    spec_path: str | os.PathLike,
    out: str | os.PathLike,
    *,
    scheduler: str | None = None,
    n_workers: int | None = None,
    progress: bool = True,
) -> Path:
    """Run (or resume) a sweep. Returns the path of its index file.

    Parameters
    ----------
    spec_path : str or os.PathLike
        The sweep spec (TOML).
    out : str or os.PathLike
        Output folder.
    scheduler : str or None
        Address of an existing Dask scheduler; None starts a LocalCluster on this machine
        (one single-threaded worker process per core).
    n_workers : int or None
        LocalCluster workers (default: the number of cores).
    progress : bool
        Show a progress bar over tasks.

    Returns
    -------
    Path
        The sweep's index file, ``out/index.h5``.

    Raises
    ------
    SweepSpecError
        A bad spec, an output folder that is not writable, or a file under a run's name
        that is not that finished run (it is not overwritten).
    """
    spec = load_sweep_spec(spec_path)
    folder = _prepare_folder(out)
    summaries = {}
    pending = []
    for run in spec.runs:
        path = folder / run.file_name
        if path.exists():
            try:
                summaries[run.run_id] = verify_run(path, run)
            except RunFileError as exc:
                raise SweepSpecError(
                    f"{exc}; it is not overwritten: move it away to recompute that run"
                ) from None
        else:
            pending.append(run)
    if pending:
        summaries.update(_compute(pending, folder, scheduler, n_workers, progress))
    return write_index(folder, spec, summaries)


def _compute(pending, folder, scheduler, n_workers, progress):
    # deferred: import cost (dask.distributed, about 1 s), paid by sweeps only
    from dask.distributed import Client, LocalCluster, as_completed

    if scheduler is None:
        workers = n_workers or os.cpu_count() or 1
        cluster = LocalCluster(
            # ":0": any free port (None still starts its HTTP server, on 8787, and a second
            # cluster on the machine then warns that the port is taken)
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            dashboard_address=":0",
        )
        client = Client(cluster)
    else:
        cluster = None
        client = Client(scheduler)
    summaries = {}
    try:
        futures = {
            client.submit(
                run_one,
                run.scenario_toml,
                run.seed,
                run.strategy,
                str(folder / run.file_name),
                key=f"sonarsim-run-{run.run_id}",
                pure=False,
            ): run
            for run in pending
        }
        shown = CountDisplay("sweep", len(futures), unit="run", enabled=progress)
        try:
            for future in as_completed(futures):
                run = futures[future]
                summaries[run.run_id] = future.result()
                shown.update(1)
        finally:
            shown.close()
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    return summaries
