"""Imaging in the loop with and without conservative crediting (front law): time to cover on
the estimate, and the least coverage on the true seabed, for the table of docs/imaging.md.

    python -m benchmarks.conservative_credit [ridge|v|v8 ...]
"""

import dataclasses
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))


def cases():
    """name -> (scenario, seeds), imaging enabled, law = "front"."""
    import sonarsim

    ridge = sonarsim.load_scenario(ROOT / "data" / "scenarios" / "ridge_profile.toml")
    efficient = sonarsim.load_scenario(ROOT / "data" / "scenarios" / "paper_efficient.toml")
    v = efficient.replace(imaging=dataclasses.replace(efficient.imaging, enabled=True))
    v8 = v.replace(
        seabed=dataclasses.replace(v.seabed, length=8.0, n_points=801),
        imaging=dataclasses.replace(v.imaging, ping_interval=2.0),
    )
    return {"ridge": (ridge, [0]), "v": (v, [0, 1]), "v8": (v8, [0, 1, 2, 3, 4])}


def main(argv=None):
    import sonarsim

    chosen = (argv if argv is not None else sys.argv[1:]) or ["ridge", "v", "v8"]
    table = cases()
    for name in chosen:
        scenario, seeds = table[name]
        for conservative in (True, False):
            variant = scenario.replace(
                imaging=dataclasses.replace(scenario.imaging, conservative_credit=conservative)
            )
            for seed in seeds:
                started = time.perf_counter()
                result = sonarsim.run_mission(variant, seed=seed)
                t = result.time_to_cover
                print(
                    f"{name} conservative={conservative} seed {seed}: "
                    f"{'not covered' if t is None else f'{t:.2f} s'} "
                    f"(LP {result.time_lower_bound:.2f} s), true min "
                    f"{result.true_min_coverage:.4f} C*, "
                    f"{'covered' if result.covered_on_true_seabed else 'NOT covered'} on the "
                    f"true seabed [{time.perf_counter() - started:.0f} s wall]",
                    flush=True,
                )


if __name__ == "__main__":
    main()
