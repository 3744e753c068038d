"""The 1-D front law off the seeds it was tuned on: time to cover against the limit that holds
for each case, on the seeds given, beside the planned lawnmower.

Cases (the front law as paper_efficient.toml ships it; the paper's sensor, C* and line):

  N2, N4, N8, N16     the paper's V with 2, 4, 8, 16 vehicles        limit T_LP
  umax1               the V, N = 4, max_speed = 1 m/s                limit T_LP
  flat, ridge, sine,  N = 8 over a flat seabed 10 m below the line,  limit T_LP
  step                a ridge (top 15 m below, sides 1 m/m), a sine
                      (3 m, 8 m wavelength, 20 m below), a 4 m step
  lost4, lost8        N = 4 / 8, vehicle (seed mod N) lost at 5 s    the remaining-work limit
  stall2, stall4,     N = 2 / 4 / 8, vehicle (seed mod N) held still the remaining-work limit
  stall8              from 2 s for 10 / 5 / 3 s                      (dyncov.dose.faults)
  cluster4, cluster8  N = 4 / 8 deployed 0.5 m apart from the line's  T_LP, and the
                      left end (x = -9.5 m on)                        travel-aware limit

Each run's coverage is the fleet loop's own P on the true seabed (no imaging here); the row's
"true min" is the least P / C* at the end. The limits are lower bounds (transit free), so a
ratio near 1 is at the limit; the fault limits start from the dose the run had delivered
when the fault struck. For the clusters and the losses the travel-aware limit
(dyncov.dose.travel_aware_limit: the LP with each vehicle's reach at u_max; for a loss from
the survivors' positions and the dose at the failure) is printed beside it.

    python -m benchmarks.controller_generalisation [--cases N8,lost4] [--seeds 10:20]
                                                   [--jobs 2] [--json FILE]
"""

import argparse
import dataclasses
import json
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

SEABEDS = {
    "flat": {"shape": "flat", "elevation": 20.0},
    "ridge": {"shape": "v", "slope": -1.0, "elevation": 15.0},
    "sine": {"shape": "sine", "elevation": 10.0, "amplitude": 3.0, "wavelength": 8.0},
    "step": {"shape": "step", "elevation": 10.0, "step_height": 4.0, "origin": 1.5},
}
STALLS = {2: 10.0, 4: 5.0, 8: 3.0}
"""s a vehicle stalls for, by fleet size (the stall starts at 2 s)."""
CASES = (
    ["N2", "N4", "N8", "N16", "umax1", *SEABEDS]
    + ["lost4", "lost8"]
    + [f"stall{n}" for n in STALLS]
    + ["cluster4", "cluster8"]
)
CLUSTER_START, CLUSTER_GAP = -9.5, 0.5
"""m: where a clustered deployment starts on the line, and its vehicles' spacing."""


def seed_range(text):
    low, _, high = text.partition(":")
    return list(range(int(low), int(high) if high else int(low) + 1))


def scenario_for(case, seed):
    """The scenario of ``case`` for ``seed`` and whether it runs the lawnmower beside it."""
    import sonarsim
    from sonarsim.scenario import with_shipped_front_law
    from sonarsim.scenario.line_tables import SeabedConfig

    paper = sonarsim.load_scenario()
    n, control, seabed, lawnmower = 8, {}, None, True
    if case.startswith("N"):
        n = int(case[1:])
    elif case == "umax1":
        n, control = 4, {"max_speed": 1.0}
    elif case in SEABEDS:
        seabed = SEABEDS[case]
    elif case.startswith("lost"):
        n = int(case[4:])
        control, lawnmower = {"failures": ((seed % n, 5.0),)}, False
    elif case.startswith("cluster"):
        n = int(case[7:])
    elif case.startswith("stall"):
        n = int(case[5:])
        control = {"stalls": ((seed % n, 2.0, 2.0 + STALLS[n]),)}
        lawnmower = False
    else:
        raise SystemExit(f"unknown case {case!r}: one of {', '.join(CASES)}")
    initial = None
    if case.startswith("cluster"):
        initial = tuple(CLUSTER_START + CLUSTER_GAP * i for i in range(n))
    scenario = paper.replace(
        fleet=dataclasses.replace(paper.fleet, n_vehicles=n, initial_positions=initial),
        simulation=dataclasses.replace(paper.simulation, duration=400.0),
    )
    if seabed is not None:
        scenario = scenario.replace(seabed=dataclasses.replace(SeabedConfig(), **seabed))
    front = with_shipped_front_law(scenario)
    front = front.replace(control=dataclasses.replace(front.control, **control))
    if control.get("max_speed"):
        scenario = scenario.replace(control=dataclasses.replace(scenario.control, **control))
    return front, (scenario if lawnmower else None)


def run_case(case, seed):
    import sonarsim

    front, lawnmower = scenario_for(case, seed)
    started = time.perf_counter()
    result = sonarsim.run_mission(front, seed=seed)
    row = {
        "case": case,
        "seed": seed,
        "limit": result.time_lower_bound,
        "front": result.time_to_cover,
        "true_min": result.true_min_coverage,
        "min_separation": result.min_separation,
        "wall": time.perf_counter() - started,
        "lawnmower": None,
    }
    if case.startswith(("cluster", "lost")):
        row["travel_limit"] = travel_limit(front, result)
    if lawnmower is not None:
        row["lawnmower"] = sonarsim.run_mission(
            lawnmower, seed=seed, strategy="lawnmower"
        ).time_to_cover
    return row


def travel_limit(scenario, result):
    """The travel-aware limit of the run: from t = 0, or for a loss from the failure on (the
    survivors' positions and the fleet's dose then)."""
    from dyncov.dose import travel_aware_limit

    config = scenario.controller_config()
    history = result.history
    if not config.failures:
        start, at, delivered = history.positions[0], 0.0, None
    else:
        (lost, at), *_ = config.failures
        row = int(round(at / config.time_step))
        survivors = [i for i in range(history.positions.shape[1]) if i != lost]
        start = history.positions[row, survivors]
        delivered = history.snapshots[int(np.argmin(np.abs(history.snapshot_time - at)))]
    return travel_aware_limit(
        scenario.domain(), scenario.coverage_sensor(), config, start,
        start_time=at, delivered=delivered,
    ).time  # fmt: skip


def ratio(t, limit):
    return float("nan") if t is None else t / limit


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", default=",".join(CASES))
    parser.add_argument("--seeds", type=seed_range, default=seed_range("10:15"))
    parser.add_argument("--jobs", type=int, default=1)
    parser.add_argument("--json", type=Path)
    args = parser.parse_args(argv)
    cases = args.cases.split(",")
    for case in cases:
        if case not in CASES:
            raise SystemExit(f"unknown case {case!r}: one of {', '.join(CASES)}")
    work = [(case, seed) for case in cases for seed in args.seeds]
    rows = []
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        for row in pool.map(run_case, *zip(*work, strict=True)):
            rows.append(row)
            front = "not covered" if row["front"] is None else f"{row['front']:.2f} s"
            travel = (
                ""
                if row.get("travel_limit") is None
                else f", {ratio(row['front'], row['travel_limit']):.3f}x of the travel-aware "
                f"{row['travel_limit']:.2f} s"
            )
            mower = (
                ""
                if row["lawnmower"] is None
                else f", lawnmower {ratio(row['lawnmower'], row['limit']):.3f}x"
            )
            print(
                f"{row['case']:>7} seed {row['seed']:>3}: front {front} "
                f"({ratio(row['front'], row['limit']):.3f}x of {row['limit']:.2f} s{travel})"
                f"{mower}, "
                f"true min {row['true_min']:.4f} C*, [{row['wall']:.0f} s wall]",
                flush=True,
            )
    print(
        "\n| case | seeds | front law median (worst) x limit | x the travel-aware limit "
        "| lawnmower median (worst) |"
    )
    print("| --- | --- | --- | --- | --- |")
    for case in cases:
        own = [r for r in rows if r["case"] == case]
        front = np.array([ratio(r["front"], r["limit"]) for r in own])
        mower = np.array([ratio(r["lawnmower"], r["limit"]) for r in own])
        seeds = f"{own[0]['seed']}-{own[-1]['seed']}"
        mower_text = (
            "-"
            if all(r["lawnmower"] is None for r in own)
            else f"{np.median(mower):.3f} ({np.max(mower):.3f})"
        )
        travel = np.array([ratio(r["front"], r.get("travel_limit") or np.nan) for r in own])
        travel_text = (
            "-" if np.all(np.isnan(travel)) else f"{np.median(travel):.3f} ({np.max(travel):.3f})"
        )
        print(
            f"| {case} | {seeds} | {np.median(front):.3f} ({np.max(front):.3f}) | {travel_text} "
            f"| {mower_text} |"
        )
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
