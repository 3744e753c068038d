"""Planar surveys imaged end to end (sonarsim.missions.plane.run_planar_survey): the lane law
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

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

HEIGHT = 30.0
SIZE = 20.0
INITIAL = [[-7.0, -6.0], [6.0, 7.0]]


def surface_of(shape):
    from sonarsim.seabed.surfaces import analytic_surface

    axis = np.arange(-SIZE / 2, SIZE / 2 + 1e-9, 0.25)
    parameters = {
        "flat": {},
        "v": {"slope": 0.3},
        "seamount": {"height": 4.0, "width": 3.0},
    }[shape]
    return analytic_surface(shape, axis, axis, elevation=5.0, **parameters)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--shapes", default="flat,v,seamount")
    parser.add_argument("--modes", default="baseband")
    parser.add_argument("--output", type=Path, default=ROOT / "docs" / "planar")
    args = parser.parse_args(argv)
    from sonarsim.missions.plane import run_planar_survey
    from sonarsim.ping.strip import gate_for

    for shape in args.shapes.split(","):
        surface = surface_of(shape)
        for mode in args.modes.split(","):
            result = run_planar_survey(
                surface,
                INITIAL,
                args.output / f"{shape}_{mode}",
                line_height=HEIGHT,
                c_star=1500.0,
                ping_config=gate_for(surface, HEIGHT, mode=mode),
                progress=False,
                overwrite=True,
            )
            print(
                f"{shape:8s} {mode:8s}: covered at {result.history.time_to_cover:.1f} s, true "
                f"min {result.true_min_coverage:.4f} C*, depth RMSE {result.depth_rmse:.3f} m "
                f"({100 * result.cells_filled:.1f} % of 0.5 m cells), {result.n_pings} pings, "
                f"{result.wall_time:.0f} s wall",
                flush=True,
            )


if __name__ == "__main__":
    main()
