"""Per-step cost of the planar fleet loop against vehicles x grid cells.

One step of dyncov.run_fleet on the plane is the Mills cross's rate and gradient for every
vehicle and grid point (sonarsim._kernels.mills_cross) and the coverage step
(dyncov._kernels.coverage_step), both parallel over pairs or points. This times the two for
N = 1 .. 16 vehicles on square grids of 0.25 m cells (41^2 .. 321^2 points), prints the time
per step, the time per vehicle-cell pair and its ratio to the largest case's (1 where the cost
is linear), fits t = a + b N M, and draws docs/planar_step_cost.png.

    python -m benchmarks.planar_step_cost [--repeats 20] [--figure PATH]
"""

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

FLEETS = (1, 2, 4, 8, 16)
SIDES = (41, 81, 161, 321)


def step_time(n, side, repeats, rng):
    from dyncov import CoverageAccumulator
    from sonarsim.coverage.mills_cross import MillsCrossSensor
    from sonarsim.seabed.surfaces import analytic_surface

    axis = (np.arange(side) - side // 2) * 0.25
    surface = analytic_surface("seamount", axis, axis, elevation=5.0, height=8.0, width=5.0)
    sensor = MillsCrossSensor(line_height=30.0)
    positions = rng.uniform(axis[0], axis[-1], (n, 2))
    heading = rng.uniform(-np.pi, np.pi, n)
    rate = np.empty((n, surface.size))
    gradient = np.empty((n, 2, surface.size))
    accumulator = CoverageAccumulator(
        surface.weights, n, c_star=6000.0, exponent=2.0, footprint_rate=800.0, n_coordinates=2
    )
    best = np.inf
    for _ in range(repeats):
        started = time.perf_counter()
        sensor.evaluate(positions, heading, surface.points, out_rate=rate, out_gradient=gradient)
        accumulator.step(rate, gradient, 0.02)
        accumulator.commit()
        best = min(best, time.perf_counter() - started)
    return best


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=20)
    parser.add_argument("--figure", type=Path, default=ROOT / "docs" / "planar_step_cost.png")
    args = parser.parse_args(argv)
    rng = np.random.default_rng(0)
    step_time(1, 41, 2, rng)  # compile
    rows = []
    for side in SIDES:
        for n in FLEETS:
            rows.append((n, side * side, step_time(n, side, args.repeats, rng)))
    pairs = np.array([n * m for n, m, _ in rows], dtype=float)
    times = np.array([t for _, _, t in rows])
    per_pair_largest = times[-1] / pairs[-1]
    print(f"{'N':>3} {'cells':>7} {'step ms':>9} {'ns/pair':>8} {'vs largest':>10}")
    for (n, m, t), p in zip(rows, pairs, strict=True):
        print(f"{n:3d} {m:7d} {1e3 * t:9.3f} {1e9 * t / p:8.2f} {t / p / per_pair_largest:10.2f}")
    slope, intercept = np.polyfit(pairs, times, 1, w=1.0 / times)  # relative errors
    print(f"fit: t = {1e3 * intercept:.3f} ms + {1e9 * slope:.2f} ns x N M")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(figsize=(6.4, 4.4))
    for side in SIDES:
        mine = [i for i, (_, m, _) in enumerate(rows) if m == side * side]
        axes.loglog(pairs[mine], 1e3 * times[mine], "o-", label=f"{side}x{side} cells")
    line = np.geomspace(pairs.min(), pairs.max(), 50)
    axes.loglog(line, 1e3 * (intercept + slope * line), "k--", lw=1, label="a + b N M fit")
    axes.set_xlabel("vehicles x grid cells, N M")
    axes.set_ylabel("one step: rate + coverage, ms")
    axes.set_title("Planar fleet loop: cost per step (2 cores)")
    axes.grid(True, which="both", alpha=0.3)
    axes.legend()
    figure.tight_layout()
    args.figure.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(args.figure, dpi=120)
    print(f"wrote {args.figure}")


if __name__ == "__main__":
    main()
