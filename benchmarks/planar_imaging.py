"""Planar surveys imaged end to end (sonarsim.run on planar scenarios): the lane law
covers a 20 m x 20 m surface (0.25 m cells; vehicles at z = 30 m; C* = 1500; two vehicles),
then every vehicle pings every 2 s along its recorded track; the soundings are gridded on
0.5 m cells and mosaicked at 0.25 m. Per scenario: time to cover, the full model's least
coverage from the tracks, the gridded depth's RMSE against the true surface, the share of
cells with soundings, pings and wall time. Files go to --output/<scenario>/.

    python -m benchmarks.planar_imaging [--shapes flat,v,seamount] [--modes baseband]
                                        [--output docs/planar]
"""

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

HEIGHT = 30.0
SIZE = 20.0
INITIAL = [[-7.0, -6.0], [6.0, 7.0]]


SHAPES = {"flat": "", "v": "slope = 0.3\n", "seamount": "height = 4.0\nwidth = 3.0\n"}


def scenario_text(shape, mode):
    """The survey as a planar scenario: two vehicles 30 m up over a 20 m square, C* = 1500."""
    return (
        f'name = "{shape}_{mode}"\n[seabed]\nkind = "surface"\nshape = "{shape}"\n'
        f"size = [{SIZE}, {SIZE}]\ncell = 0.25\nelevation = 5.0\n{SHAPES[shape]}"
        f"[fleet]\nline_height = {HEIGHT}\ninitial_positions = {INITIAL}\n"
        "[control]\nc_star = 1500.0\n[simulation]\nlower_bound = false\n"
        f'[imaging]\nmode = "{mode}"\n'
    )


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--shapes", default="flat,v,seamount")
    parser.add_argument("--modes", default="baseband")
    parser.add_argument("--output", type=Path, default=ROOT / "docs" / "planar")
    args = parser.parse_args(argv)
    import sonarsim

    for shape in args.shapes.split(","):
        for mode in args.modes.split(","):
            scenario = sonarsim.parse_scenario(scenario_text(shape, mode))
            report = sonarsim.run(
                scenario, args.output / f"{shape}_{mode}", overwrite=True, progress=False
            )
            result = report.result
            print(
                f"{shape:8s} {mode:8s}: covered at {result.time_to_cover:.1f} s, true "
                f"min {result.true_min_coverage:.4f} C*, depth RMSE {result.depth_rmse:.3f} m "
                f"({100 * result.cells_filled:.1f} % of 0.5 m cells), {result.n_pings} pings, "
                f"{result.wall_time:.0f} s wall",
                flush=True,
            )


if __name__ == "__main__":
    main()
