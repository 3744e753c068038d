"""The split-aperture ("phase") detector's depth bias by beam angle on a flat seabed.

A flat seabed DEPTH m below the array (scatterers over |x| <= 40 m, a fresh draw per seed),
one ping from x = 0 with beams every 1 deg over +-44 deg; each sounding's error is its z*
minus the seabed's z, written here, so negative is too deep. Printed per |angle| band: the
median, the mean of the errors under 20 mm with its standard error, and the soundings found.

    python -m benchmarks.phase_bias [--mode iq|signal|beam|baseband] [--seeds 0:40]
        [--noise 0] [--depth 25]
"""

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

VEHICLE_Z = 30.0
BANDS = ((0, 1), (1, 3), (3, 5), (5, 10), (10, 15), (15, 20), (20, 25), (25, 30), (30, 35),
         (35, 40), (40, 45))  # fmt: skip


def flat_errors(*, mode, seeds, noise, depth):
    """(angles deg, errors m of shape (seeds, angles)) of the phase detector's soundings."""
    import sonarsim
    from sonarsim.ping.chain import PingConfig, ping
    from sonarsim.seabed.scatterers import seabed_scatterers

    array = sonarsim.acoustics.LineArray()
    config = PingConfig(mode=mode, detector="phase", angles_deg=(-44.0, 44.0, 1.0),
                        noise_level=noise)  # fmt: skip
    seabed_z = VEHICLE_Z - depth
    errors = []
    for seed in seeds:
        rng = np.random.default_rng(seed)
        scatterers = seabed_scatterers(
            (-40.0, 40.0), lambda x: np.full_like(x, seabed_z), spacing=array.wavelength / 2,
            rng=rng,
        )  # fmt: skip
        _, z = ping(scatterers, 0.0, VEHICLE_Z, config=config, array=array, rng=rng).soundings()
        errors.append(z - seabed_z)
    return np.arange(-44.0, 45.0, 1.0), np.array(errors)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mode", choices=("signal", "iq", "beam", "baseband"), default="iq")
    parser.add_argument("--seeds", default="0:40", help="first:stop (default 0:40)")
    parser.add_argument("--noise", type=float, default=0.0)
    parser.add_argument("--depth", type=float, default=25.0, help="m below the array")
    args = parser.parse_args(argv)
    first, stop = (int(v) for v in args.seeds.split(":"))
    angles, errors = flat_errors(
        mode=args.mode, seeds=range(first, stop), noise=args.noise, depth=args.depth
    )
    print(
        f"phase detector, {args.mode} mode, noise {args.noise}, flat seabed {args.depth} m "
        f"below, seeds {first}..{stop - 1}: z* - z, mm (negative: too deep)"
    )
    print("| abs(angle), deg | median | mean of abs < 20 mm | soundings (> 20 mm) |")
    print("| --- | --- | --- | --- |")
    for low, high in BANDS:
        band = (np.abs(angles) >= low) & (np.abs(angles) < high)
        found = errors[:, band][np.isfinite(errors[:, band])] * 1e3
        if found.size == 0:
            print(f"| {low}-{high} | - | - | 0 of {errors[:, band].size} |")
            continue
        close = found[np.abs(found) < 20.0]
        spread = close.std() / np.sqrt(close.size) if close.size > 1 else float("nan")
        print(
            f"| {low}-{high} | {np.median(found):+.2f} | {close.mean():+.2f} ± {spread:.2f} | "
            f"{found.size} of {errors[:, band].size} ({found.size - close.size}) |"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
