"""Seabed profiles from one vehicle's pass: vertical RMSE by detector, on four seabeds.

The vehicle pings every STEP m from x = -10 to 10 m on z = 30 m; each ping's beams (+-45 deg
in 1 deg) are detected by the paper's envelope peak, the envelope centroid and the split-
aperture phase detector; soundings are gridded in 0.25 m cells. Two profiles are scored
against the true seabed: the plain cell medians (at their median x) and the profile line
(``Profile.nodes``: the medians, with kinks kept sharp), at every cell centre it spans.

Seabeds (scatterers over x in [-E, E]: E = 10.5 m for the V, 15 m for the others, or --extent):
  v      the paper's V, z = 2.5 |x|
  flat   z = 5 m
  slope  z = 5 + 0.5 x
  sine   z = 5 + 1 m sin(2 pi x / 10 m)

    python -m benchmarks.imaging_profile [--mode signal|iq|beam|baseband] [--noise 0.5]
        [--step 0.5] [--angle-step 1] [--seabeds v,flat,slope,sine] [--extent E]
        [--seed 0] [--json FILE]
"""

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

EXTENT = {"v": 10.5}
"""m: the scatterers' half-width where it is not 15 m: the V's walls reach the vehicles'
line at |x| = 12 m. Elsewhere the seabed runs 5 m past the scored span, so that no beam aimed
inside the span looks past the seabed's end (its sidelobes then place echoes from inside)."""

SEABEDS = {
    "v": lambda x: 2.5 * np.abs(x),
    "flat": lambda x: np.full_like(np.asarray(x, dtype=float), 5.0),
    "slope": lambda x: 5.0 + 0.5 * np.asarray(x),
    "sine": lambda x: 5.0 + 1.0 * np.sin(2 * np.pi * np.asarray(x) / 10.0),
}
VEHICLE_Z = 30.0


def soundings_of_one_pass(seabed, *, mode, noise, step, angles_deg, rng, extent):
    """{detector: (x*, z*)} from pings every ``step`` m over x in [-10, 10] m."""
    import sonarsim
    from sonarsim.acoustics.detection import DETECTORS, detect
    from sonarsim.ping.chain import PingConfig, analytic_halves
    from sonarsim.seabed.scatterers import seabed_scatterers

    array = sonarsim.acoustics.LineArray()
    scatterers = seabed_scatterers((-extent, extent), seabed, spacing=array.wavelength / 2, rng=rng)
    config = PingConfig(mode=mode, noise_level=noise, angles_deg=angles_deg, detector="phase")
    soundings = {d: ([], []) for d in DETECTORS}
    for q in np.arange(-10.0, 10.0 + 1e-9, step):
        halves, start, rate = analytic_halves(
            scatterers, q, VEHICLE_Z, config=config, array=array, rng=rng
        )
        envelopes = np.abs(halves[0] + halves[1])
        for detector, (xs, zs) in soundings.items():
            triplets = detect(
                None,
                envelopes=envelopes,
                angles=config.angles,
                sample_rate=rate,
                medium=array,
                start_time=start,
                detector=detector,
                halves=halves,
                phase_smoothing=config.smoothing_samples(rate),
                noisy=noise > 0,
            )
            x, z = triplets.project(q, VEHICLE_Z)
            xs.append(x)
            zs.append(z)
    return {d: (np.concatenate(xs), np.concatenate(zs)) for d, (xs, zs) in soundings.items()}


def score(x, z, seabed):
    from sonarsim.products.profile import grid_profile

    profile = grid_profile(x, z, edges=np.linspace(-10, 10, 81))
    valid = np.isfinite(x)
    inside = valid & (np.abs(x) <= 10.0)  # beyond, beams past the seabed's end see no seabed
    return {
        "profile_line_rmse_m": profile.rmse(seabed),
        "cell_medians_rmse_m": profile.cell_medians_rmse(seabed),
        "median_abs_sounding_error_m": float(np.median(np.abs(z[valid] - seabed(x[valid])))),
        "soundings_off_by_over_1m": int(np.sum(np.abs(z[inside] - seabed(x[inside])) > 1.0)),
        "valid_soundings": int(valid.sum()),
        "soundings": int(x.size),
        "kinks": [round(float(v), 3) for v in profile.kinks[0]],
    }


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mode", choices=("signal", "iq", "beam", "baseband"), default="beam")
    parser.add_argument("--noise", type=float, default=0.5)
    parser.add_argument("--step", type=float, default=0.5)
    parser.add_argument("--angle-step", type=float, default=1.0, help="deg (default 1)")
    parser.add_argument("--seabeds", default=",".join(SEABEDS))
    parser.add_argument(
        "--extent", type=float, help="m: scatterers over x in [-E, E] (V 10.5, others 15)"
    )
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", type=Path)
    args = parser.parse_args(argv)
    names = args.seabeds.split(",")
    unknown = sorted(set(names) - set(SEABEDS))
    if unknown:
        parser.error(f"unknown seabed(s) {', '.join(unknown)}: choose from {', '.join(SEABEDS)}")
    results = {}
    print(
        f"{args.mode} level, noise {args.noise}, pings every {args.step} m, beams every "
        f"{args.angle_step} deg, scatterers over |x| <= {args.extent or 'E'} m; RMSE of the "
        "profile line (cell medians), m; '>1 m': soundings with |x*| <= 10 m off by > 1 m"
    )
    print(
        f"{'seabed':>6} {'detector':>9} {'line':>7} {'medians':>8} {'|err| med':>9} "
        f"{'>1 m':>5} {'valid':>11}  kinks at x (m)"
    )
    for name in names:
        rng = np.random.default_rng(args.seed)
        started = time.perf_counter()
        soundings = soundings_of_one_pass(
            SEABEDS[name],
            mode=args.mode,
            noise=args.noise,
            step=args.step,
            angles_deg=(-45.0, 45.0, args.angle_step),
            rng=rng,
            extent=args.extent or EXTENT.get(name, 15.0),
        )
        elapsed = time.perf_counter() - started
        results[name] = {"seconds": elapsed}
        for detector, (x, z) in soundings.items():
            r = score(x, z, SEABEDS[name])
            results[name][detector] = r
            print(
                f"{name:>6} {detector:>9} {r['profile_line_rmse_m']:7.3f} "
                f"{r['cell_medians_rmse_m']:8.3f} {r['median_abs_sounding_error_m']:9.4f} "
                f"{r['soundings_off_by_over_1m']:5d} {r['valid_soundings']:5d}/{r['soundings']:5d}"
                f"  {r['kinks']}"
            )
    if args.json:
        args.json.write_text(
            json.dumps({"args": vars(args) | {"json": None}, "results": results}, indent=2)
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
