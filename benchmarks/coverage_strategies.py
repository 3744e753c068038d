"""time_to_cover of every strategy on the paper's scenario for N = 1, 2, 4, 8 vehicles, against
the dwell-time limit T_LP (dyncov.dose.line) computed in the same run.

Strategies: the depth-matched lawnmower (planned), the paper's laws (7)+(8) with the nearest
target, the fleet-aware target selection, and the coverage-front law (dyncov.laws.front). Each cell
is time_to_cover and its ratio to T_LP; "min sep" is the least gap between vehicles after 10 s.

    python -m benchmarks.coverage_strategies [--fleets 1,2,4,8] [--seeds 0-4] [--skip-paper]
                                             [--json FILE]
"""

import argparse
import dataclasses
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))


def seeds(text):
    low, _, high = text.partition("-")
    return list(range(int(low), int(high or low) + 1))


def fleets(text):
    return [int(n) for n in text.split(",")]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fleets", type=fleets, default=fleets("1,2,4,8"))
    parser.add_argument("--seeds", type=seeds, default=seeds("0-4"))
    parser.add_argument(
        "--skip-paper", action="store_true", help="leave out the paper's laws (slow: ~500 s each)"
    )
    parser.add_argument("--json", type=Path)
    args = parser.parse_args(argv)
    import sonarsim
    from sonarsim.scenario import with_shipped_front_law

    paper = sonarsim.load_scenario()
    report = {"seeds": args.seeds, "fleets": {}}
    for n in args.fleets:
        base = paper.replace(
            fleet=dataclasses.replace(paper.fleet, n_vehicles=n),
            simulation=dataclasses.replace(paper.simulation, duration=1500.0),
        )

        def control(**changes):
            return base.replace(control=dataclasses.replace(base.control, **changes))  # noqa: B023

        variants = {"lawnmower": (base, "lawnmower")}
        if not args.skip_paper:
            variants["paper (7)+(8)"] = (base, "controller")
            variants["fleet-aware"] = (control(target_selection="fleet_aware"), "controller")
        variants["front law"] = (with_shipped_front_law(base), "controller")
        table = {name: [] for name in variants}
        separation = {name: [] for name in variants}
        limit = None
        print(f"\nN = {n}", flush=True)
        for seed in args.seeds:
            cells = []
            for name, (scenario, strategy) in variants.items():
                started = time.perf_counter()
                result = sonarsim.run_mission(scenario, seed=seed, strategy=strategy)
                limit = result.time_lower_bound
                t = result.time_to_cover
                table[name].append(t)
                separation[name].append(result.min_separation)
                cell = f"{t:8.2f} s ({t / limit:4.2f}x)" if t is not None else "not covered"
                cells.append(f"{name}: {cell} [{time.perf_counter() - started:.0f} s wall]")
            print(f"  seed {seed}: " + " | ".join(cells), flush=True)
        print(f"  dwell-time limit T_LP = {limit:.2f} s")
        for name, times in table.items():
            done = [t for t in times if t is not None]
            seps = [s for s in separation[name] if np.isfinite(s)]
            if done:
                print(
                    f"  {name:>14}: median {np.median(done):7.2f} s "
                    f"({np.median(done) / limit:.2f}x)"
                    f", max {max(done):7.2f} s ({max(done) / limit:.2f}x), covered "
                    f"{len(done)}/{len(times)}"
                    + (f", min sep after 10 s {min(seps):.3g} m" if seps else "")
                )
        report["fleets"][n] = {
            "dwell_time_limit_s": limit,
            "time_to_cover_s": table,
            "min_separation_m": separation,
        }
    if args.json:
        args.json.write_text(json.dumps(report, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
