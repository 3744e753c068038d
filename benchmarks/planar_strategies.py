"""time_to_cover on the plane: the lane law (dyncov.laws.lanes) and the planned lawnmower
against the
planar dwell-time limit T_LP (dyncov.dose.plane) computed in the same run.

A square survey of side L (0.25 m cells) on the vehicles' plane z = 30 m over a seabed 25 m
below (flat), the paper's V extruded along y (slope 0.3, 25 m deep at its axis, 25 - 0.3 L/2
at the sides) or a seamount (8 m high, width L/6); C* = 6000, u_max = 2 m/s, dt = 0.02 s,
d_min = 2 m, random deployments inside the square (seeded), a 3 m margin around it. Each cell:
time_to_cover (s) and its ratio to T_LP; the true coverage is recomputed from the recorded
tracks (MillsCrossSensor.track_coverage), and the least pairwise distance over the run.

    python -m benchmarks.planar_strategies [--size 12] [--fleets 2,4] [--seeds 0-2]
                                           [--shapes flat,v,seamount] [--json FILE]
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

HEIGHT = 30.0
MARGIN = 3.0
CELL = 0.25


def survey(shape, size):
    from sonarsim.seabed.surfaces import analytic_surface

    axis = np.arange(-size / 2, size / 2 + 1e-9, CELL)
    parameters = {
        "flat": {},
        "v": {"slope": 0.3},
        "seamount": {"height": 8.0, "width": size / 6},
    }[shape]
    return analytic_surface(shape, axis, axis, elevation=5.0, **parameters)


def deployment(n, size, seed, distance=2.0):
    rng = np.random.default_rng(seed)
    positions = []
    while len(positions) < n:
        candidate = rng.uniform(-size / 2, size / 2, 2)
        if all(np.hypot(*(candidate - p)) >= distance for p in positions):
            positions.append(candidate)
    return np.array(positions)


def run_one(surface, sensor, config, initial, strategy):
    import dyncov
    from dyncov.motion import PlaneWorkspace

    simulate = dyncov.simulate_coverage if strategy == "lane law" else dyncov.simulate_lawnmower
    started = time.perf_counter()
    history = simulate(surface, sensor, config, initial, workspace=PlaneWorkspace(margin=MARGIN))
    wall = time.perf_counter() - started
    dose = sensor.track_coverage(
        history.positions[:-1], history.headings[:-1], config.time_step, surface.points
    )
    return {
        "time_to_cover": history.time_to_cover,
        "true_min_coverage": float(dose.min() / config.c_star),
        "min_separation": float(history.separation.min()),
        "wall_s": wall,
    }


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=float, default=12.0, help="side of the square, m")
    parser.add_argument("--fleets", type=fleets, default=fleets("2,4"))
    parser.add_argument("--seeds", type=seeds, default=seeds("0-2"))
    parser.add_argument("--shapes", default="flat,v,seamount")
    parser.add_argument("--json", type=Path)
    args = parser.parse_args(argv)
    import dyncov
    from dyncov.dose.plane import planar_dwell_time_limit
    from sonarsim.coverage.mills_cross import MillsCrossSensor

    sensor = MillsCrossSensor(line_height=HEIGHT)
    config = dyncov.ControllerConfig(duration=20000.0, time_step=0.02, law="lanes")
    half = args.size / 2 + MARGIN
    report = []
    for shape in args.shapes.split(","):
        surface = survey(shape, args.size)
        for n in args.fleets:
            limit = planar_dwell_time_limit(
                surface, sensor, n, config.c_star, (-half, half, -half, half),
                position_spacing=0.5, point_stride=2,
            )  # fmt: skip
            for seed in args.seeds:
                initial = deployment(n, args.size, seed)
                row = {"shape": shape, "n": n, "seed": seed, "lp": limit.time}
                for strategy in ("lane law", "lawnmower"):
                    row[strategy] = run_one(surface, sensor, config, initial, strategy)
                report.append(row)
                cells = []
                for strategy in ("lane law", "lawnmower"):
                    result = row[strategy]
                    t = result["time_to_cover"]
                    cells.append(
                        f"{strategy} {t:.1f} s ({t / limit.time:.2f}x, true min "
                        f"{result['true_min_coverage']:.4f} C*, min sep "
                        f"{result['min_separation']:.2f} m, {result['wall_s']:.0f} s wall)"
                        if t is not None
                        else f"{strategy} not covered"
                    )
                print(
                    f"{shape:8s} N={n:2d} seed {seed}: T_LP {limit.time:.1f} s | "
                    + " | ".join(cells),
                    flush=True,
                )
    if args.json:
        args.json.write_text(json.dumps(report, indent=1))


if __name__ == "__main__":
    main()
