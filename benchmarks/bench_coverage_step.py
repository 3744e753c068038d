"""Per-step coverage work, Numba kernels against their NumPy twins, in one process.

One step = the beam-pattern sensor (S_ij = BP^2 and dS_ij/dq_i for N vehicles on M points)
plus dyncov's coverage step (error, gradient integrals, footprint counts, Euler update of P).
Prints medians and the NumPy / Numba ratio for N = 2, 64 and M = 2,000, 200,000.

    python -m benchmarks.bench_coverage_step [--quick]
"""

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from benchmarks._timing import median_time  # noqa: E402
from dyncov import testing as coverage_reference  # noqa: E402
from sonarsim import testing as reference  # noqa: E402


def measure_case(sensor, array, rng, n_vehicles, n_points, repeats):
    """Median seconds of the four step parts for N vehicles on M V-shaped seabed points."""
    from dyncov import CoverageAccumulator

    x = np.linspace(-10, 10, n_points)
    z = 2.5 * np.abs(x)
    weights = np.full(n_points, 20.0 / (n_points - 1))
    q = rng.uniform(-10, 10, n_vehicles)
    vz = np.full(n_vehicles, 30.0)
    rate = np.empty((n_vehicles, n_points))
    gradient = np.empty_like(rate)
    accumulator = CoverageAccumulator(
        weights, n_vehicles, c_star=6000.0, exponent=2.0, footprint_rate=800.0
    )
    accumulator.coverage[:] = rng.uniform(0, 12000, n_points)
    coverage0 = accumulator.coverage.copy()
    parts = {
        "sensor_numba": lambda: sensor.evaluate(q, x, z, out_rate=rate, out_rate_gradient=gradient),
        "sensor_numpy": lambda: reference.beam_coverage_rate_closed_form(
            q, vz, x, z, 0.0, array.half_phase, array.n_elements
        ),
        "step_numba": lambda: accumulator.step(rate, gradient, 0.01),
        "step_numpy": lambda: coverage_reference.coverage_step(
            rate, gradient, weights, coverage0, 6000.0, 2.0, 800.0, 0.01
        ),
    }
    heavy = n_vehicles * n_points > 1e6
    options = dict(repeats=3 if heavy else repeats, min_time=0.1 if heavy else 0.2)
    return {name: median_time(part, **options) for name, part in parts.items()}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer repeats")
    parser.add_argument("--json", type=Path, help="also write the results here")
    args = parser.parse_args(argv)
    start = time.perf_counter()
    import numba

    from sonarsim.acoustics import LineArray
    from sonarsim.coverage import BeamPatternSensor

    import_time = time.perf_counter() - start
    repeats = 3 if args.quick else 7
    array = LineArray()
    sensor = BeamPatternSensor(array, line_height=30.0)
    rng = np.random.default_rng(2026)
    rows = []
    print(
        f"numba {numba.__version__}, {numba.get_num_threads()} threads, "
        f"threading layer {numba.config.THREADING_LAYER}; import {import_time:.2f} s"
    )
    header = (
        f"{'N':>4} {'M':>8} | {'sensor numba':>12} {'numpy':>10} {'ratio':>6} | "
        f"{'step numba':>10} {'numpy':>10} {'ratio':>6} | {'ns/(N*M) numba':>14}"
    )
    print(header)
    print("-" * len(header))
    for n_vehicles in (2, 64):
        for n_points in (2_000, 200_000):
            t = measure_case(sensor, array, rng, n_vehicles, n_points, repeats)
            rows.append(dict(n_vehicles=n_vehicles, n_points=n_points, **t))
            per = (t["sensor_numba"] + t["step_numba"]) / (n_vehicles * n_points) * 1e9
            print(
                f"{n_vehicles:>4} {n_points:>8} | {t['sensor_numba'] * 1e3:>10.3f}ms "
                f"{t['sensor_numpy'] * 1e3:>8.2f}ms {t['sensor_numpy'] / t['sensor_numba']:>6.1f}"
                f" | {t['step_numba'] * 1e3:>8.3f}ms {t['step_numpy'] * 1e3:>8.2f}ms "
                f"{t['step_numpy'] / t['step_numba']:>6.1f} | {per:>14.2f}"
            )
    print("ratio = NumPy twin time / Numba kernel time, medians, same process")
    if args.json:
        args.json.write_text(
            json.dumps(
                {"rows": rows, "threads": numba.get_num_threads(), "import_s": import_time},
                indent=2,
            )
        )
    return 0 if all(math.isfinite(r["step_numba"]) for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
