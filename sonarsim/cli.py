"""The ``sonarsim`` command line: it parses, calls the workflow (sonarsim.workflow, sonarsim.sweep)
and prints; every input error of sonarsim and dyncov is one line and exit status 2."""

import argparse
import os
import sys
from pathlib import Path

import numpy as np

from dyncov.errors import InputError
from sonarsim._version import __version__
from sonarsim.errors import SonarsimInputError
from sonarsim.io.runfile import open_run
from sonarsim.io.sweep_index import read_index
from sonarsim.missions.run import STRATEGIES
from sonarsim.plots.figures import write_figures
from sonarsim.scenario.load import load_scenario
from sonarsim.scenario.reference import keys_reference
from sonarsim.scenario.shipped import PAPER_SCENARIO, shipped_scenario_path, shipped_scenarios
from sonarsim.sweep import run_sweep
from sonarsim.workflow import GEOTIFF, RUN_FILE, prepare_folder, run

KEYS_REFERENCE = "docs/scenario_keys.md (or: sonarsim keys)"


GOAL_MISSED_STATUS = 3
"""``sonarsim run``'s exit status when the mission ran but did not cover the seabed within its
duration, or covered it only on the estimate (not on the true seabed)."""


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
    parser = argparse.ArgumentParser(
        prog="sonarsim", description="Sonar imaging and coverage missions of AUV fleets."
    )
    parser.add_argument("--version", action="version", version=f"sonarsim {__version__}")
    commands = parser.add_subparsers(dest="command", required=True)
    run_command = commands.add_parser(
        "run", help="run a coverage mission; write its figures and its HDF5 run file"
    )
    run_command.add_argument(
        "scenario",
        nargs="?",
        default=None,
        help=f"scenario TOML file, or the name of a shipped scenario (sonarsim list; default: "
        f"the paper's, {PAPER_SCENARIO.stem}); every key, its unit, default and rule: "
        f"{KEYS_REFERENCE}",
    )
    run_command.add_argument("--out", default="out", help="output folder (default: ./out)")
    run_command.add_argument(
        "--seed",
        type=_seed,
        default=0,
        help="seed of the random initial deployment, the speckle and the noise (default: 0)",
    )
    run_command.add_argument(
        "--strategy",
        choices=STRATEGIES,
        default="controller",
        help="controller: the scenario's feedback law ([control] law, the paper's by default; "
        "the lane law on the plane); lawnmower: the planned, depth-matched sweep baseline "
        "(on the plane: the planned boustrophedon) (default: controller)",
    )
    run_command.add_argument(
        "--overwrite",
        action="store_true",
        help=f"replace an existing {RUN_FILE} (and {GEOTIFF} on the plane)",
    )
    run_command.add_argument(
        "--no-progress",
        action="store_true",
        help="no progress bar (the bar fills as the coverage error e falls from 1 to 0; "
        "its time left is a rough extrapolation)",
    )
    sweep_command = commands.add_parser(
        "sweep",
        help="run a grid of scenarios x seeds on Dask; resumable; writes index.h5",
        description='A sweep spec is TOML: name = "..."; base = "paper" (a shipped scenario, '
        "line or planar, or a path relative to the spec); seeds = [0, 1, 2]; "
        'strategy = "controller"; a [grid] table of "table.key" = [values...] (every '
        "combination is run) and a [set] table of "
        '"table.key" = value for every run. Keys as in docs/scenario_keys.md (sonarsim keys). '
        "Open the result with sonarsim.open_sweep(OUT).",
    )
    sweep_command.add_argument("spec", help="sweep spec TOML file (format above)")
    sweep_command.add_argument("--out", required=True, help="output folder (one file per run)")
    sweep_command.add_argument(
        "--scheduler",
        default=None,
        help="address of an existing Dask scheduler (default: a LocalCluster)",
    )
    sweep_command.add_argument(
        "--workers",
        type=int,
        default=None,
        help="LocalCluster worker processes (default: the number of cores)",
    )
    sweep_command.add_argument("--no-progress", action="store_true", help="no progress bar")
    keys_command = commands.add_parser(
        "keys",
        help="print every scenario key: type, unit, default, rule and meaning",
        description="The reference of scenario keys, generated from the code that checks them.",
    )
    keys_command.add_argument(
        "--markdown", action="store_true", help="as the Markdown of docs/scenario_keys.md"
    )
    commands.add_parser(
        "list",
        help="list the shipped scenarios (sonarsim run NAME runs one)",
        description="The scenarios shipped with sonarsim: name, kind and what each is.",
    )
    plot_command = commands.add_parser(
        "plot",
        help="draw a saved run's figures again from its run file",
        description="Reads a run file of either kind (sonarsim.open_run) and writes its "
        "figures, the ones sonarsim run wrote, into a folder.",
    )
    plot_command.add_argument("run_file", help="a run file (mission.h5) written by sonarsim run")
    plot_command.add_argument(
        "--out", default=None, help="folder for the figures (default: the run file's folder)"
    )
    return parser


def _list(args):
    scenarios = shipped_scenarios()
    width = max(len(s.name) for s in scenarios)
    for scenario in scenarios:
        print(f"{scenario.name:{width}}  {scenario.kind:7}  {scenario.summary}")
    return 0


def _plot(args):
    result = open_run(args.run_file)
    folder = Path(args.run_file).parent if args.out is None else Path(args.out)
    folder, _ = prepare_folder(folder, overwrite=True, files=())
    for path in write_figures(folder, result):
        print(f"figure:   {path}")
    return 0


def _keys(args):
    print(keys_reference(markdown=args.markdown))
    return 0


def _sweep(args):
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


def _scenario_file(name):
    """The scenario file ``name`` names: an existing file, else a shipped scenario's name."""
    if name is None or Path(name).exists():
        return name
    return shipped_scenario_path(name) or name  # a missing file: load_scenario says so


def _run(args):
    scenario = load_scenario(_scenario_file(args.scenario))
    report = run(
        scenario, args.out, seed=args.seed, strategy=args.strategy, overwrite=args.overwrite,
        progress=not args.no_progress,
    )  # fmt: skip
    print("\n".join(report.lines))
    if not report.reached_goal:
        print(
            "sonarsim: the mission did not reach its goal (see the report above): exit status "
            f"{GOAL_MISSED_STATUS}",
            file=sys.stderr,
        )
        return GOAL_MISSED_STATUS
    return 0


def main(argv=None):
    """Entry point; returns the exit status: 0, 2 for bad input (with a one-line message), 3
    (GOAL_MISSED_STATUS) for a run that did not reach its goal, 130 when interrupted."""
    args = _parser().parse_args(argv)
    try:
        commands = {"run": _run, "sweep": _sweep, "keys": _keys, "list": _list, "plot": _plot}
        status = commands[args.command](args)
        sys.stdout.flush()
        return status
    except BrokenPipeError:  # the reader went away (sonarsim keys | head): stop quietly
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())  # so that the flush at exit does not fail too
        return 0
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
