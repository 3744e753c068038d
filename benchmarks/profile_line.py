"""The profile line against the plain cell medians on eight seabeds with kinks, steps and
curves, several scatterer draws each: vertical RMSE and the kinks found.

One vehicle at z = 30 m pings every 0.5 m from x = -10 to 10 m (the closed loop's mode:
complex-baseband eq. 2, phase detector, +-45 deg in 1 deg, noise 0.5); the soundings are
gridded in 0.25 m cells over [-10, 10] m. Scored against the seabed written here, at every
cell centre the profile spans (``Profile.rmse``) and at the medians (``cell_medians_rmse``).

Seabeds (z, m; the true kinks in brackets):
  flat      5                                    (none)
  slope     5 + 0.5 x                            (none)
  sine      5 + sin(2 pi x / 10)                 (none)
  step      5, and 7 from x = 1.2, rising over 5 cm (1.15, 1.2): off the cell centres 1.125
            and 1.375 (scored at a point of the 5 cm rise, the RMSE measures where the
            step stands to the centimetre, not the profile)
  v         2.5 |x|, the paper's                 (0)
  w         2.5 ||x| - 0.5|: two apexes 1 m apart (-0.5, 0, 0.5)
  trench    5, a trench 1 m deep, walls 1 m wide, bottom 1 m wide (-1.5, -0.5, 0.5, 1.5)
  offset_v  2.5 |x - 0.37|                       (0.37)

    python -m benchmarks.profile_line [--seabeds ...] [--seeds 0:5] [--mode baseband]
        [--noise 0.5] [--cache DIR]
"""

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

VEHICLE_Z = 30.0
EDGES = np.linspace(-10.0, 10.0, 81)


def _step(x):
    x = np.asarray(x, dtype=float)
    return 5.0 + 2.0 * np.clip((x - 1.15) / 0.05, 0.0, 1.0)


def _trench(x):
    x = np.asarray(x, dtype=float)
    return 5.0 - np.clip(1.5 - np.abs(x), 0.0, 1.0)


SEABEDS = {
    "flat": (lambda x: np.full_like(np.asarray(x, dtype=float), 5.0), ()),
    "slope": (lambda x: 5.0 + 0.5 * np.asarray(x, dtype=float), ()),
    "sine": (lambda x: 5.0 + np.sin(2 * np.pi * np.asarray(x, dtype=float) / 10.0), ()),
    "step": (_step, (1.15, 1.2)),
    "v": (lambda x: 2.5 * np.abs(x), (0.0,)),
    "w": (lambda x: 2.5 * np.abs(np.abs(x) - 0.5), (-0.5, 0.0, 0.5)),
    "trench": (_trench, (-1.5, -0.5, 0.5, 1.5)),
    "offset_v": (lambda x: 2.5 * np.abs(np.asarray(x, dtype=float) - 0.37), (0.37,)),
}
EXTENT = {"v": 10.5, "w": 10.5, "offset_v": 10.5}
"""m: the scatterers' half-width where it is not 15 m (the walls reach the vehicle's line)."""


def one_pass(seabed, *, mode, noise, seed, extent):
    """(x*, z*) of every sounding of one pass over ``seabed``."""
    import sonarsim
    from sonarsim.ping.chain import PingConfig, ping
    from sonarsim.seabed.scatterers import seabed_scatterers

    rng = np.random.default_rng(seed)
    array = sonarsim.acoustics.LineArray()
    scatterers = seabed_scatterers((-extent, extent), seabed, spacing=array.wavelength / 2, rng=rng)
    config = PingConfig(mode=mode, noise_level=noise, detector="phase")
    xs, zs = [], []
    for q in np.arange(-10.0, 10.0 + 1e-9, 0.5):
        x, z = ping(scatterers, q, VEHICLE_Z, config=config, array=array, rng=rng).soundings()
        xs.append(x)
        zs.append(z)
    return np.concatenate(xs), np.concatenate(zs)


def soundings(name, *, mode, noise, seed, cache):
    """One pass's soundings, from ``cache`` (a folder) when it holds them."""
    path = cache / f"{name}_{mode}_{noise}_{seed}.npz" if cache else None
    if path is not None and path.exists():
        with np.load(path) as stored:
            return stored["x"], stored["z"]
    x, z = one_pass(SEABEDS[name][0], mode=mode, noise=noise, seed=seed,
                    extent=EXTENT.get(name, 15.0))  # fmt: skip
    if path is not None:
        path.parent.mkdir(parents=True, exist_ok=True)
        np.savez(path, x=x, z=z)
    return x, z


def polyline_rmse(profile, truth):
    """RMSE of the plain polyline through the filled cells' medians, scored where
    ``Profile.rmse`` scores the profile line (every cell centre between its ends)."""
    filled = profile.count > 0
    x, z = profile.x[filled], profile.z[filled]
    centres = 0.5 * (profile.edges[1:] + profile.edges[:-1])
    xs = profile.nodes[0]
    scored = centres[(centres >= xs[0]) & (centres <= xs[-1])]
    return float(np.sqrt(np.mean((np.interp(scored, x, z) - truth(scored)) ** 2)))


def main(argv=None):
    from sonarsim.products.profile import grid_profile

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seabeds", default=",".join(SEABEDS))
    parser.add_argument("--seeds", default="0:5", help="first:stop (default 0:5)")
    parser.add_argument("--mode", choices=("signal", "iq", "beam", "baseband"), default="baseband")
    parser.add_argument("--noise", type=float, default=0.5)
    parser.add_argument("--cache", type=Path, help="keep the soundings here (npz) and reuse them")
    args = parser.parse_args(argv)
    names = args.seabeds.split(",")
    unknown = sorted(set(names) - set(SEABEDS))
    if unknown:
        parser.error(f"unknown seabed(s) {', '.join(unknown)}: choose from {', '.join(SEABEDS)}")
    first, stop = (int(v) for v in args.seeds.split(":"))
    print(
        f"{args.mode}, noise {args.noise}, seeds {first}..{stop - 1}: RMSE, m, median over the "
        "seeds (worst): the profile line and the plain polyline through the medians at every "
        "cell centre, the medians at their own x; the kinks found at x, m"
    )
    print(
        "| seabed | true kinks | profile line | median polyline | line worse | cell medians | "
        "kinks found |"
    )
    print("| --- | --- | --- | --- | --- | --- | --- |")
    started = time.perf_counter()
    for name in names:
        truth, true_kinks = SEABEDS[name]
        line, polyline, medians, kinks = [], [], [], []
        for seed in range(first, stop):
            x, z = soundings(name, mode=args.mode, noise=args.noise, seed=seed, cache=args.cache)
            profile = grid_profile(x, z, edges=EDGES)
            line.append(profile.rmse(truth))
            polyline.append(polyline_rmse(profile, truth))
            medians.append(profile.cell_medians_rmse(truth))
            kinks.append(", ".join(f"{v:+.2f}" for v in profile.kinks[0]) or "-")
        line, polyline, medians = np.array(line), np.array(polyline), np.array(medians)
        print(
            f"| {name} | {', '.join(f'{v:+.2f}' for v in true_kinks) or '-'} | "
            f"{np.median(line):.3f} ({line.max():.3f}) | {np.median(polyline):.3f} "
            f"({polyline.max():.3f}) | {int(np.sum(line > polyline + 1e-6))} of {line.size} | "
            f"{np.median(medians):.3f} ({medians.max():.3f}) | {' / '.join(kinks)} |"
        )
    print(f"({time.perf_counter() - started:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
