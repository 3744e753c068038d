"""time_to_cover of the paper's controller, the fleet-aware variant and a lawnmower survey,
against the lower bound T_lb = C* l / (N max_q R(q)), on the paper's scenario.

    python -m benchmarks.coverage_strategies [--seeds 0-4] [--json FILE]
"""

import argparse
import dataclasses
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))


def seeds(text):
    low, _, high = text.partition("-")
    return list(range(int(low), int(high or low) + 1))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=seeds, default=seeds("0-4"))
    parser.add_argument("--json", type=Path)
    args = parser.parse_args(argv)
    import sonarsim

    paper = sonarsim.load_scenario()
    fleet_aware = paper.replace(
        control=dataclasses.replace(paper.control, target_selection="fleet_aware")
    )

    def fast(scenario):  # perturbation gain 0.5 1/s instead of the paper's 0.05
        return scenario.replace(
            control=dataclasses.replace(scenario.control, perturbation_gain=0.5)
        )

    variants = {
        "paper (nearest q*)": (paper, "controller"),
        "fleet-aware": (fleet_aware, "controller"),
        "lawnmower": (paper, "lawnmower"),
        "paper, kbar=0.5": (fast(paper), "controller"),
        "fleet-aware, kbar=0.5": (fast(fleet_aware), "controller"),
    }
    table = {name: [] for name in variants}
    bound = None
    print(
        f"{'seed':>4} {'initial positions (m)':>24} | " + " | ".join(f"{n:>21}" for n in variants)
    )
    for seed in args.seeds:
        cells = []
        for name, (scenario, strategy) in variants.items():
            result = sonarsim.run_mission(scenario, seed=seed, strategy=strategy)
            bound = result.time_lower_bound
            t = result.time_to_cover
            table[name].append(t)
            cells.append(f"{t:>10.2f} s ({t / bound:>4.1f}x)" if t is not None else "not covered")
        q0 = np.array2string(paper.initial_positions(seed), precision=2)
        print(f"{seed:>4} {q0:>24} | " + " | ".join(f"{c:>21}" for c in cells), flush=True)
    print(f"lower bound T_lb = {bound:.2f} s (same for every seed); (Nx) = time_to_cover / T_lb")
    for name, times in table.items():
        done = [t for t in times if t is not None]
        if done:
            print(
                f"{name:>22}: median {np.median(done):.1f} s, max {max(done):.1f} s, "
                f"covered {len(done)}/{len(times)}"
            )
    if args.json:
        args.json.write_text(
            json.dumps(
                {"lower_bound_s": bound, "seeds": args.seeds, "time_to_cover_s": table}, indent=2
            )
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
