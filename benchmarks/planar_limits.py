"""The plane's dwell-time limits on a square survey, each with what makes it a bound.

For each seabed (the scenes of benchmarks.planar_strategies: flat, the V, a seamount; side L,
0.25 m cells, vehicles 30 m up, a 3 m margin) it prints

- the fixed-grid programme (positions 0.5 m apart, 8 headings): its optimum (a plan on that
  grid, not a lower bound) and its dual certified (dyncov.dose.plane_dual.certify_dual);
- the column-generation limit (dyncov.dose.plane_columns): its certified bound, the covering
  plan it found (restricted optimum), the gap, the rounds and the certificate's levels;
- the fast dose bound as a mission computes it (sonarsim.missions.plane.BOUND_SETTINGS), and
  as the previous release computed it (3 re-weighting rounds checked at its 2 m positions
  only), with its largest load found between them.

Times are per vehicle: T = optimum / N (N = 2 here; every limit scales as 1 / N).

    python -m benchmarks.planar_limits [--size 12] [--shapes flat,v,seamount] [--pricing 0.125,64]
"""

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from benchmarks.planar_strategies import CELL, HEIGHT, MARGIN, survey  # noqa: E402

N_VEHICLES = 2
C_STAR = 6000.0


def levels_text(certificate):
    return ", ".join(f"{s:g} m/{k}: {load:.4f}" for s, k, load in certificate.levels)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=float, default=12.0, help="side of the square, m")
    parser.add_argument("--shapes", default="flat,v,seamount")
    parser.add_argument(
        "--pricing", default="0.125,64",
        help="the column generation's pricing grid: position step (m), headings (the default's "
        "work per round is 4 x that of 0.25,32)",
    )  # fmt: skip
    args = parser.parse_args(argv)
    pricing_spacing, pricing_headings = args.pricing.split(",")
    from dyncov.dose.plane import planar_dose_bound, planar_dwell_time_limit
    from dyncov.dose.plane_columns import planar_column_limit
    from dyncov.dose.plane_dual import certify_dual
    from sonarsim.coverage.mills_cross import MillsCrossSensor
    from sonarsim.missions.plane import BOUND_POINT_SPACING, BOUND_SETTINGS

    sensor = MillsCrossSensor(line_height=HEIGHT)
    half = args.size / 2 + MARGIN
    bounds = (-half, half, -half, half)
    print(f"{args.size:g} m square, {CELL} m cells, N = {N_VEHICLES}, C* = {C_STAR:g}")
    for shape in args.shapes.split(","):
        surface = survey(shape, args.size)
        started = time.perf_counter()
        grid = planar_dwell_time_limit(
            surface, sensor, N_VEHICLES, C_STAR, bounds, position_spacing=0.5, point_stride=2
        )
        grid_s = time.perf_counter() - started
        started = time.perf_counter()
        columns = planar_column_limit(
            surface, sensor, N_VEHICLES, C_STAR, bounds, pricing_spacing=float(pricing_spacing),
            pricing_headings=int(pricing_headings),
        )  # fmt: skip
        columns_s = time.perf_counter() - started
        started = time.perf_counter()
        stride = max(1, int(round(BOUND_POINT_SPACING / CELL)))
        fast = planar_dose_bound(
            surface, sensor, N_VEHICLES, C_STAR, bounds, point_stride=stride, **BOUND_SETTINGS
        )
        fast_s = time.perf_counter() - started
        old = planar_dose_bound(
            surface, sensor, N_VEHICLES, C_STAR, bounds, point_stride=2, position_spacing=2.0,
            headings=8, rounds=3, certify_levels=0,
        )  # fmt: skip
        recheck = certify_dual(
            sensor, surface.points[old.points], old.dual, bounds, position_spacing=0.5,
            headings=16, levels=1,
        )  # fmt: skip
        reference = columns.time
        print(f"\n{shape}:")
        print(
            f"  grid programme: optimum {grid.primal_time:.1f} s "
            f"({grid.primal_time / reference:.3f}x the certified bound), its dual certified "
            f"{grid.time:.1f} s [{levels_text(grid.certificate)}] ({grid_s:.0f} s)"
        )
        print(
            f"  column generation: certified bound {columns.time:.1f} s, covering plan "
            f"{columns.primal_time:.1f} s, gap {100 * columns.gap:.2f} %, "
            f"{len(columns.rounds)} rounds to {columns.rounds[-1][0]} columns (largest priced "
            f"load {columns.rounds[-1][2]:.4f}), certificate [{levels_text(columns.certificate)}]"
            f"{'' if columns.certificate.converged else ' NOT converged'} ({columns_s:.0f} s)"
        )
        print(
            f"  mission's dose bound: {fast.time:.1f} s ({fast.time / reference:.3f}x) "
            f"[{levels_text(fast.certificate)}] ({fast_s:.0f} s)"
        )
        print(
            f"  previous dose bound (2 m positions only): {old.time:.1f} s "
            f"({old.time / reference:.3f}x); its largest load at 0.5 m / 16 headings: "
            f"{recheck.levels[0][2]:.3f}, at 0.25 m / 32: {recheck.levels[-1][2]:.3f}"
        )


if __name__ == "__main__":
    main()
