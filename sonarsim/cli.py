"""The ``sonarsim`` command line."""

import argparse
import os
import sys
from pathlib import Path

import numpy as np

from dyncov.errors import InputError
from sonarsim.errors import SonarsimInputError
from sonarsim.missions.line import STRATEGIES, run_mission
from sonarsim.scenario.load import load_scenario
from sonarsim.scenario.plane import PlanarScenario
from sonarsim.scenario.shipped import PAPER_SCENARIO, with_shipped_front_law

RUN_FILE = "mission.h5"
PLANAR_RUN_FILE = "run.h5"
KEYS_REFERENCE = "docs/scenario_keys.md (or: sonarsim keys)"


def _seed(text):
    """--seed: an integer >= 0, refused before anything is created."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"{value} < 0: a seed is an integer >= 0")
    return value


def _parser():
    from sonarsim._version import __version__

    parser = argparse.ArgumentParser(
        prog="sonarsim", description="Sonar imaging and coverage missions of AUV fleets."
    )
    parser.add_argument("--version", action="version", version=f"sonarsim {__version__}")
    commands = parser.add_subparsers(dest="command", required=True)
    run = commands.add_parser(
        "run", help="run a coverage mission; write its figures and its HDF5 run file"
    )
    run.add_argument(
        "scenario",
        nargs="?",
        default=None,
        help=f"scenario TOML file (default: the paper's, {PAPER_SCENARIO.name}); every key, "
        f"its unit, default and rule: {KEYS_REFERENCE}",
    )
    run.add_argument("--out", default="out", help="output folder (default: ./out)")
    run.add_argument(
        "--seed",
        type=_seed,
        default=0,
        help="seed of the random initial deployment, the speckle and the noise (default: 0)",
    )
    run.add_argument(
        "--strategy",
        choices=STRATEGIES,
        default="controller",
        help="controller: the scenario's feedback law ([control] law, the paper's by default; "
        "the lane law on the plane); lawnmower: the planned, depth-matched sweep baseline "
        "(on the plane: the planned boustrophedon) (default: controller)",
    )
    run.add_argument(
        "--overwrite",
        action="store_true",
        help=f"replace an existing {RUN_FILE} ({PLANAR_RUN_FILE} and its products on the plane)",
    )
    run.add_argument(
        "--no-progress",
        action="store_true",
        help="no progress bar (the bar fills as the coverage error e falls from 1 to 0; "
        "its time left is a rough extrapolation)",
    )
    sweep = commands.add_parser(
        "sweep",
        help="run a grid of scenarios x seeds on Dask; resumable; writes index.h5",
        description='A sweep spec is TOML: name = "..."; base = "paper" (a shipped scenario '
        'or a path relative to the spec); seeds = [0, 1, 2]; strategy = "controller"; a [grid] '
        'table of "table.key" = [values...] (every combination is run) and a [set] table of '
        '"table.key" = value for every run. Keys as in docs/scenario_keys.md (sonarsim keys). '
        "Open the result with sonarsim.open_sweep(OUT).",
    )
    sweep.add_argument("spec", help="sweep spec TOML file (format above)")
    sweep.add_argument("--out", required=True, help="output folder (one file per run)")
    sweep.add_argument(
        "--scheduler",
        default=None,
        help="address of an existing Dask scheduler (default: a LocalCluster)",
    )
    sweep.add_argument(
        "--workers",
        type=int,
        default=None,
        help="LocalCluster worker processes (default: the number of cores)",
    )
    sweep.add_argument("--no-progress", action="store_true", help="no progress bar")
    keys = commands.add_parser(
        "keys",
        help="print every scenario key: type, unit, default, rule and meaning",
        description="The reference of scenario keys, generated from the code that checks them.",
    )
    keys.add_argument(
        "--markdown", action="store_true", help="as the Markdown of docs/scenario_keys.md"
    )
    commands.add_parser(
        "bench",
        help="the benchmark suite (source checkout only): kernels, twins, peers, floors",
        description="Runs python -m benchmarks from the source checkout; options as there "
        "(--quick, --peers, --peer-envs DIR, --json PATH, --no-start).",
    )
    return parser


def _bench(args):
    """The suite lives in benchmarks/ of the source tree, which is not installed."""
    root = Path(__file__).resolve().parent.parent
    if not (root / "benchmarks" / "suite.py").is_file():
        raise SonarsimInputError(
            "sonarsim bench needs the source checkout (benchmarks/ is not part of the "
            "installed package): pip install -e . from a clone"
        )
    if str(root) not in sys.path:
        sys.path.insert(0, str(root))
    from benchmarks.suite import main as suite_main

    return suite_main(args.options, prog="sonarsim bench")


def _keys(args):
    from sonarsim.scenario.line_tables import TABLE_DOCS, TABLES
    from sonarsim.scenario.plane_tables import PLANAR_TABLE_DOCS, PLANAR_TABLES
    from sonarsim.scenario.schema import reference_markdown, reference_text

    if args.markdown:
        print(reference_markdown(TABLES, TABLE_DOCS, PLANAR_TABLES, PLANAR_TABLE_DOCS))
    else:
        print(reference_text(TABLES, PLANAR_TABLES))
    return 0


def _sweep(args):
    from sonarsim.sweep import read_index, run_sweep

    if args.workers is not None and args.workers < 1:
        raise SonarsimInputError(f"--workers = {args.workers}: must be >= 1")
    index = run_sweep(
        args.spec,
        args.out,
        scheduler=args.scheduler,
        n_workers=args.workers,
        progress=not args.no_progress,
    )
    table = read_index(index)
    covered = np.isfinite(table["time_to_cover"])
    print(f"{len(table['file'])} runs ({covered.sum()} covered); index: {index}")
    return 0


def _prepare_output(folder, overwrite, run_file=RUN_FILE):
    """The output folder, created if need be; returns (folder, the folders this call made)."""
    folder = Path(folder)
    made = [parent for parent in (folder, *folder.parents) if not parent.exists()]
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise SonarsimInputError(
            f"--out {folder}: cannot create the folder ({exc.strerror})"
        ) from None
    if not os.access(folder, os.W_OK | os.X_OK):
        raise SonarsimInputError(f"--out {folder}: the folder is not writable")
    if (folder / run_file).exists() and not overwrite:
        raise SonarsimInputError(
            f"--out {folder}: {run_file} exists; pass --overwrite to replace it"
        )
    return folder, made


def _remove_if_empty(made):
    """Remove the folders a failed or interrupted run created, where they are still empty."""
    for folder in made:  # innermost first
        try:
            folder.rmdir()
        except OSError:
            return


def _run(args):
    scenario = load_scenario(args.scenario)
    planar = isinstance(scenario, PlanarScenario)
    folder, made = _prepare_output(
        args.out, args.overwrite, PLANAR_RUN_FILE if planar else RUN_FILE
    )
    try:
        return (_run_planar_into if planar else _run_into)(args, scenario, folder)
    except BaseException:
        _remove_if_empty(made)
        raise


def _run_planar_into(args, scenario, folder):
    from sonarsim.missions.plane import run_planar_survey

    strategy = "lanes" if args.strategy == "controller" else "lawnmower"
    survey = run_planar_survey(
        output=folder, strategy=strategy, progress=not args.no_progress,
        overwrite=args.overwrite, **scenario.survey_arguments(args.seed),
    )  # fmt: skip
    c_star, t, bound = scenario.control.c_star, survey.time_to_cover, survey.time_lower_bound
    covered = (
        f"covered at t = {t:.1f} s"
        if t is not None
        else f"NOT covered within {scenario.simulation.duration:g} s "
        f"(final e = {survey.history.error[-1]:.3g})"
    )
    if np.isfinite(bound):
        covered += f"; dual dwell-time bound {bound:.1f} s"
        covered += f" ({t / bound:.2f}x)" if t is not None else ""
    print(
        f"{scenario.name}, seed {args.seed}, {strategy}: {covered}; true seabed min P = "
        f"{survey.true_min_coverage:.3f} C* (C* = {c_star:g}, full sensor model on the "
        f"recorded tracks, {survey.checked}); "
        + (
            f"least separation {survey.min_separation:.2f} m (d_min "
            f"{scenario.fleet.min_separation:g} m)"
            if np.isfinite(survey.min_separation)
            else "one vehicle"
        )
        + f"; depth RMSE {survey.depth_rmse:.3f} m over "
        f"{100 * survey.cells_filled:.1f} % of cells from {survey.n_pings} pings; wall time "
        f"{survey.wall_time:.1f} s"
    )
    print(f"run file: {survey.paths['run']}")
    print(f"geotiff:  {survey.paths['geotiff']}")
    for name in ("figure", "products"):
        print(f"figure:   {survey.paths[name]}")
    return 0


def _run_into(args, scenario, folder):
    from tqdm import tqdm

    duration = scenario.simulation.duration
    name = f"{scenario.name} seed {args.seed}"
    with tqdm(
        total=1.0,
        desc=f"{name} (compiling kernels unless cached)",
        disable=True if args.no_progress else None,
        bar_format="{desc}: {percentage:3.0f}% of the way to e = 0 |{bar}| "
        "[{elapsed}<~{remaining}{postfix}]",
    ) as bar:

        def progress(time_s, error):
            if bar.n == 0:
                bar.set_description_str(name, refresh=False)
            bar.set_postfix_str(f"t = {time_s:.0f}/{duration:g} s, e = {error:.4f}", refresh=False)
            bar.update(min(1.0, max(0.0, 1.0 - error)) - bar.n)

        result = run_mission(scenario, seed=args.seed, strategy=args.strategy, progress=progress)
    from sonarsim.io.line import write_run
    from sonarsim.plots.line import write_mission_figures

    run_path = write_run(folder / RUN_FILE, result, overwrite=args.overwrite)
    figures = write_mission_figures(folder, result)
    comparison = None
    if (
        args.strategy == "controller"
        and scenario.control.law == "paper"
        and not scenario.imaging.enabled
    ):
        # the main command's comparison: the same scenario and seed under the front law
        from sonarsim.plots.line import plot_error_comparison

        front = with_shipped_front_law(scenario)
        comparison = run_mission(front, seed=args.seed)
        figures.append(
            plot_error_comparison(
                folder / "fig6_error_comparison.png",
                {"paper's laws (7)+(8)": result, "coverage-front law": comparison},
            )
        )
    covered = (
        f"covered at t = {result.time_to_cover:.2f} s"
        if result.time_to_cover is not None
        else f"NOT covered within {duration:g} s (final e = {result.error[-1]:.3g})"
    )
    if result.imaging is not None:
        truth = result.true_min_coverage
        imaging = result.imaging
        covered = (
            f"{covered} on the estimate after {imaging.ping_time.size} pings (profile RMSE "
            f"{imaging.profile_rmse:.3f} m); true seabed min P = {truth:.3f} C* ("
            + ("covered" if result.covered_on_true_seabed else "NOT covered on the true seabed")
            + ")"
        )
    print(
        f"{scenario.name}, seed {args.seed}, {args.strategy}: {covered}; "
        f"dwell-time limit {result.time_lower_bound:.2f} s"
        + (
            f" ({result.time_to_cover / result.time_lower_bound:.2f}x)"
            if result.time_to_cover is not None
            else ""
        )
        + (
            f"; least separation after 10 s {result.min_separation:.3g} m"
            if np.isfinite(result.min_separation)
            else ""
        )
        + f"; wall time {result.wall_time:.1f} s"
    )
    if comparison is not None:
        covered_front = (
            f"{comparison.time_to_cover:.2f} s" if comparison.time_to_cover is not None else "never"
        )
        print(f"the same with the front law (as paper_efficient.toml): covered at {covered_front}")
    print(f"run file: {run_path}")
    for path in figures:
        print(f"figure:   {path}")
    return 0


def main(argv=None):
    """Entry point; returns the exit status (2 for bad input, with a one-line message)."""
    parser = _parser()
    args, options = parser.parse_known_args(argv)
    if options and args.command != "bench":
        parser.error(f"unrecognized arguments: {' '.join(options)}")
    args.options = options  # the suite's own options (sonarsim bench ...)
    try:
        commands = {"run": _run, "sweep": _sweep, "bench": _bench, "keys": _keys}
        return commands[args.command](args)
    except InputError as exc:  # every input error of sonarsim and dyncov
        print(f"sonarsim: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        left = {
            "run": "; no partial run file was left",
            "sweep": "; finished runs are kept, the same command resumes",
        }.get(args.command, "")
        print(f"sonarsim: interrupted{left}", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
