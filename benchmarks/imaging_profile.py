"""Seabed profile from one vehicle passing over the paper's V: vertical RMSE by detector.

The vehicle pings every STEP m from x = -10 to 10 m on z = 30 m; each ping's beams (+-45 deg
in 1 deg) are detected by the paper's envelope peak, the envelope centroid and the split-
aperture phase detector; soundings are gridded in 0.25 m cells (median per cell) and the
profile is compared with the true z = 2.5 |x|.

    python -m benchmarks.imaging_profile [--mode signal|beam] [--noise 0.5] [--step 0.5]
"""

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mode", choices=("signal", "beam"), default="signal")
    parser.add_argument("--noise", type=float, default=0.5)
    parser.add_argument("--step", type=float, default=0.5)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", type=Path)
    args = parser.parse_args(argv)
    from scipy.signal import hilbert

    import sonarsim
    from sonarsim.detection import DETECTORS, detect
    from sonarsim.imaging import PingConfig, half_beams
    from sonarsim.profile import grid_profile
    from sonarsim.seabed import seabed_scatterers

    rng = np.random.default_rng(args.seed)
    array = sonarsim.LineArray()

    def seabed(x):
        return 2.5 * np.abs(x)

    scatterers = seabed_scatterers((-10.5, 10.5), seabed, spacing=array.wavelength / 2, rng=rng)
    config = PingConfig(mode=args.mode, noise_level=args.noise)
    positions = np.arange(-10.0, 10.0 + 1e-9, args.step)
    soundings = {d: ([], []) for d in DETECTORS}
    started = time.perf_counter()
    for q in positions:
        left, right, start = half_beams(scatterers, q, 30.0, config=config, array=array, rng=rng)
        halves = (hilbert(left, axis=-1), hilbert(right, axis=-1))
        envelopes = np.abs(halves[0] + halves[1])
        for detector, (xs, zs) in soundings.items():
            triplets = detect(
                None,
                envelopes=envelopes,
                angles=config.angles,
                sample_rate=config.sample_rate,
                sound_speed=array.sound_speed,
                start_time=start,
                detector=detector,
                halves=halves,
                phase_smoothing=config.phase_smoothing(array),
            )
            x, z = triplets.project(q, 30.0)
            xs.append(x)
            zs.append(z)
    per_ping = (time.perf_counter() - started) / positions.size
    print(
        f"{args.mode} level, noise {args.noise}, {positions.size} pings, "
        f"{scatterers[0].size} scatterers, {per_ping:.2f} s per ping (all detectors)"
    )
    edges = np.linspace(-10, 10, 81)
    results = {}
    for detector, (xs, zs) in soundings.items():
        x, z = np.concatenate(xs), np.concatenate(zs)
        profile = grid_profile(x, z, edges=edges)
        filled = profile.count > 0
        off_apex = filled & (np.abs(profile.x) > 0.5)
        error = profile.z - seabed(profile.x)
        results[detector] = {
            "profile_rmse_m": profile.rmse(seabed),
            "profile_rmse_off_apex_m": float(np.sqrt(np.mean(error[off_apex] ** 2))),
            "median_abs_sounding_error_m": float(np.nanmedian(np.abs(z - seabed(x)))),
            "valid_soundings": int(np.isfinite(x).sum()),
            "soundings": int(x.size),
        }
        r = results[detector]
        print(
            f"{detector:>9}: profile RMSE {r['profile_rmse_m']:.3f} m "
            f"({r['profile_rmse_off_apex_m']:.3f} m with |x| > 0.5 m), median |sounding "
            f"error| {r['median_abs_sounding_error_m']:.3f} m, valid "
            f"{r['valid_soundings']}/{r['soundings']}"
        )
    if args.json:
        args.json.write_text(
            json.dumps(
                {"args": vars(args) | {"json": None}, "results": results}, indent=2, default=str
            )
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
