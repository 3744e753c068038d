"""Large surveys on the plane: 100 m x 100 m at 0.25 m cells (160 801 points), the lane law and
the planned lawnmower against a lower bound, with coverage checked on the full sensor model.

The seabed: the paper's V extruded along y (slope 0.1: 25 m below the vehicles' plane at its
axis, 20 m at the sides) or a seamount (8 m high, width 100/6 m, on a flat seabed 25 m down);
vehicles at z = 30 m, C* = 6000, u_max = 2 m/s, d_min = 2 m, random deployments (seeded),
a 3 m margin. The controllers run on the windowed Mills cross (window_nulls = 1: the two
main lobes' cross, which drops sidelobe products only, so coverage it credits is there in the
full model too) with footprints, dt = 0.2 s (0.4 m per step at u_max, against a 2.5 m main
lobe). Checks per run, outside the controller: the full model's coverage from the recorded
tracks (MillsCrossSensor.track_coverage) at the 1000 points the controller saw least covered
and 4000 random points, and the least pairwise distance. The bound is
dyncov.dose.plane.planar_dose_bound on the full model (a feasible dual of the dwell LP:
points every 0.5 m, which samples the main lobes finely enough that the sum does not
alias, positions every 2 m, 8 headings, 3 re-weighting rounds).

    python -m benchmarks.planar_survey [--shapes v,seamount] [--fleets 16,4] [--seeds 0-4]
                                       [--strategies "lane law,lawnmower"] [--json FILE]
"""

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from benchmarks.coverage_strategies import fleets, seeds  # noqa: E402
from benchmarks.planar_strategies import deployment  # noqa: E402

SIZE = 100.0
CELL = 0.25
HEIGHT = 30.0
MARGIN = 3.0
TIME_STEP = 0.2


BOUND_GRID = {"position_spacing": 2.0, "point_stride": 2, "rounds": 3}


def _cached_bounds(path):
    """One-vehicle bounds already in the JSON lines file (same grid), by shape."""
    if path is None or not path.exists():
        return {}
    found = {}
    for line in path.read_text().splitlines():
        row = json.loads(line)
        if "bound_one_vehicle" in row and row.get("bound_grid") == BOUND_GRID:
            found[row["shape"]] = row["bound_one_vehicle"]
    return found


def survey(shape):
    from sonarsim.seabed.surfaces import analytic_surface

    axis = np.arange(-SIZE / 2, SIZE / 2 + 1e-9, CELL)
    parameters = {"v": {"slope": 0.1}, "seamount": {"height": 8.0, "width": SIZE / 6}}[shape]
    return analytic_surface(shape, axis, axis, elevation=5.0, **parameters)


def run_one(surface, sensor, config, initial, strategy, seed):
    import dyncov
    from dyncov.motion import PlaneWorkspace
    from sonarsim.coverage.check import check_coverage

    simulate = dyncov.simulate_coverage if strategy == "lane law" else dyncov.simulate_lawnmower
    started = time.perf_counter()
    history = simulate(
        surface,
        sensor,
        config,
        initial,
        workspace=PlaneWorkspace(margin=MARGIN),
        snapshot_interval=250.0,
    )
    wall = time.perf_counter() - started
    check = check_coverage(
        sensor.full_model(), history, surface, config.time_step,
        rng=np.random.default_rng(1000 + seed), budget=0,
    )  # fmt: skip
    chosen = check.points
    return {
        "time_to_cover": history.time_to_cover,
        "true_min_coverage": check.least(config.c_star),
        "credited_min_coverage": float(history.coverage.min() / config.c_star),
        "true_over_credited_min": float(np.min(check.coverage[chosen] / history.coverage[chosen])),
        "min_separation": float(history.separation.min()),
        "steps": int(history.time.shape[0]),
        "wall_s": wall,
    }


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--shapes", default="v,seamount")
    parser.add_argument("--fleets", type=fleets, default=fleets("16,4"))
    parser.add_argument("--seeds", type=seeds, default=seeds("0-4"))
    parser.add_argument("--strategies", default="lane law,lawnmower")
    parser.add_argument("--json", type=Path, help="append one JSON line per run")
    args = parser.parse_args(argv)
    import dyncov
    from dyncov.dose.plane import planar_dose_bound
    from sonarsim.coverage.mills_cross import MillsCrossSensor

    sensor = MillsCrossSensor(line_height=HEIGHT, window_nulls=1)
    config = dyncov.ControllerConfig(duration=40000.0, time_step=TIME_STEP, law="lanes")
    half = SIZE / 2 + MARGIN
    for shape in args.shapes.split(","):
        surface = survey(shape)
        started = time.perf_counter()
        cached = _cached_bounds(args.json).get(shape)
        if cached is None:
            cached = planar_dose_bound(
                surface, sensor.full_model(), 1, config.c_star, (-half, half, -half, half),
                **BOUND_GRID,
            ).time  # fmt: skip
        print(
            f"{shape}: one vehicle's bound {cached:.0f} s "
            f"({time.perf_counter() - started:.0f} s to compute or read)",
            flush=True,
        )
        if args.json:
            with args.json.open("a") as stream:
                stream.write(json.dumps({"shape": shape, "bound_one_vehicle": cached,
                                         "bound_grid": BOUND_GRID}) + "\n")  # fmt: skip
        for n in args.fleets:
            limit = cached / n
            for seed in args.seeds:
                initial = deployment(n, SIZE, seed)
                for strategy in args.strategies.split(","):
                    result = run_one(surface, sensor, config, initial, strategy, seed)
                    result.update(shape=shape, n=n, seed=seed, strategy=strategy, bound=limit)
                    t = result["time_to_cover"]
                    print(
                        f"{shape:8s} N={n:2d} seed {seed} {strategy:9s}: "
                        + (
                            f"{t:.1f} s = {t / limit:.2f}x the bound {limit:.1f} s"
                            if t is not None
                            else "not covered"
                        )
                        + f", true min {result['true_min_coverage']:.4f} C*, least distance "
                        f"{result['min_separation']:.2f} m, {result['steps']} steps in "
                        f"{result['wall_s']:.0f} s wall",
                        flush=True,
                    )
                    if args.json:
                        with args.json.open("a") as stream:
                            stream.write(json.dumps(result) + "\n")


if __name__ == "__main__":
    main()
