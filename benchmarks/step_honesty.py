"""Honest coverage at steps: imaging in the loop over stepped seabeds a user might bring, and
whether every run that ends "covered" on its estimate has C* on the true seabed.

    python -m benchmarks.step_honesty [--heights 0.5,1,2,3] [--seeds 0:10] [--jobs 2]

The seabed (issue 29's user profile, the step's height varied): 16 m, a slope of 0.12, a 1 m
bump 2 m wide at x = -3 m, and a step of ``height`` over 5 cm at x = 2.5 m, 20 m below the
line at its middle; three vehicles, the front law, ``paper_imaging``'s imaging (baseband, the
phase detector, noise 0.5, a ping a second) with conservative crediting. The true coverage is
recomputed by the mission itself from the recorded positions on the true seabed
(``true_min_coverage``, eq. 3 on the true profile).
"""

import argparse
import dataclasses
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from benchmarks.controller_generalisation import seed_range  # noqa: E402

HEIGHTS = (0.5, 1.0, 2.0, 3.0)


def stepped_points(height):
    """Vertices (x, z) of the stepped profile, m (z up, the line at z = 30 m)."""
    slope, z_mid, step_x = 0.12, 10.0, 2.5
    x = [-8.0, -4.0, -3.0, -2.0, step_x, step_x + 0.05, 8.0]
    bump = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0]
    rise = [0.0, 0.0, 0.0, 0.0, 0.0, height, height]
    return tuple((xi, z_mid + slope * xi + b + r) for xi, b, r in zip(x, bump, rise, strict=True))


def scenario_for(height):
    import sonarsim
    from sonarsim.scenario.line_tables import SeabedConfig

    imaging = sonarsim.load_scenario(ROOT / "data" / "scenarios" / "paper_imaging.toml")
    seabed = SeabedConfig(
        shape="profile", points=stepped_points(height), length=16.0, n_points=1601
    )
    return imaging.replace(
        seabed=seabed,
        fleet=dataclasses.replace(imaging.fleet, n_vehicles=3),
        simulation=dataclasses.replace(imaging.simulation, duration=200.0),
    )


def run_one(height, seed):
    import sonarsim

    started = time.perf_counter()
    result = sonarsim.run_mission(scenario_for(height), seed=seed)
    return {
        "height": height,
        "seed": seed,
        "time": result.time_to_cover,
        "limit": result.time_lower_bound,
        "true_min": result.true_min_coverage,
        "honest": result.covered_on_true_seabed,
        "wall": time.perf_counter() - started,
    }


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--heights", default=",".join(str(h) for h in HEIGHTS))
    parser.add_argument("--seeds", type=seed_range, default=seed_range("0:10"))
    parser.add_argument("--jobs", type=int, default=1)
    args = parser.parse_args(argv)
    heights = [float(h) for h in args.heights.split(",")]
    work = [(h, s) for h in heights for s in args.seeds]
    rows = []
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        for row in pool.map(run_one, *zip(*work, strict=True)):
            rows.append(row)
            said = "not covered" if row["time"] is None else f"covered at {row['time']:.2f} s"
            truth = "holds" if row["honest"] else "DOES NOT HOLD"
            print(
                f"step {row['height']:.1f} m seed {row['seed']:>2}: {said} on the estimate "
                f"(limit {row['limit']:.2f} s), true min {row['true_min']:.4f} C*: {truth} "
                f"[{row['wall']:.0f} s wall]",
                flush=True,
            )
    print(
        "\n| step | seeds | covered on the estimate | of them >= C* on the true seabed "
        "| least true coverage (C*) |"
    )
    print("| --- | --- | --- | --- | --- |")
    for h in heights:
        own = [r for r in rows if r["height"] == h]
        said = [r for r in own if r["time"] is not None]
        honest = sum(bool(r["honest"]) for r in said)
        least = np.min([r["true_min"] for r in own])
        seeds = f"{own[0]['seed']}-{own[-1]['seed']}"
        print(
            f"| {h:.1f} m | {seeds} | {len(said)} of {len(own)} | {honest} of {len(said)} "
            f"| {least:.4f} |"
        )


if __name__ == "__main__":
    main()
