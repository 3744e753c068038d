"""The cost of the planar ping's projector models, timed in one process, interleaved: the
carrier pattern per scatterer (the default), the broadband projector (8 sub-arrays), and the
broadband projector with the first sidelobe (``nulls`` = 2); with the depth error of the
soundings against the slope written here.

    python -m benchmarks.planar_projector [--modes baseband,signal] [--repeats 5]
"""

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

HEIGHT = 30.0
VARIANTS = {"carrier": ("carrier", 1), "broadband": ("broadband", 1),
            "broadband, 2 nulls": ("broadband", 2)}  # fmt: skip


def main(argv=None):
    from sonarsim.ping.strip import gate_for, planar_ping
    from sonarsim.seabed.surfaces import analytic_surface

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--modes", default="baseband,signal")
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args(argv)
    axis = np.arange(-40.0, 40.001, 0.25)
    surface = analytic_surface("slope", axis, axis, elevation=5.0, gradient=(0.05, -0.08))

    def truth(x, y):
        return 5.0 + 0.05 * x - 0.08 * y

    print("| mode | projector | ms per ping (median) | x carrier | depth RMSE, m |")
    print("| --- | --- | --- | --- | --- |")
    for mode in args.modes.split(","):
        config = gate_for(surface, HEIGHT, mode=mode)
        seconds = {name: [] for name in VARIANTS}
        errors = {name: [] for name in VARIANTS}
        for projector, nulls in VARIANTS.values():  # compile and warm
            planar_ping(surface, (0.0, 0.0), 0.3, HEIGHT, config=config, projector=projector,
                        nulls=nulls, rng=np.random.default_rng(0))  # fmt: skip
        for repeat in range(args.repeats):
            for name, (projector, nulls) in VARIANTS.items():
                rng = np.random.default_rng(repeat)
                started = time.perf_counter()
                ping = planar_ping(surface, (1.0, -2.0), 0.3 + repeat, HEIGHT, config=config,
                                   projector=projector, nulls=nulls, rng=rng)  # fmt: skip
                seconds[name].append(time.perf_counter() - started)
                found = np.all(np.isfinite(ping.soundings), axis=1)
                x, y, z = ping.soundings[found].T
                errors[name].append(z - truth(x, y))
        base = np.median(seconds["carrier"])
        for name in VARIANTS:
            error = np.concatenate(errors[name])
            print(
                f"| {mode} | {name} | {1e3 * np.median(seconds[name]):.0f} | "
                f"{np.median(seconds[name]) / base:.2f} | {math.sqrt(np.mean(error**2)):.4f} |"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
