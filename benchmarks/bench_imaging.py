"""Imaging throughput: pings per second of the paper's array, and echo synthesis and
delay-and-sum against their NumPy twins, measured side by side in one process.

The paper's ping: 40 elements at 1.5 mm, steering -45..45 deg in 1 deg (91 beams), range gate
2-35 m at 5 MHz (220,000 samples per element: 10 samples per carrier period, which 6-point
Lagrange delays need to keep eq. 3 within 0.02 dB), one vehicle at x = 0, z = 30 m over the
V (scatterers every lambda/2 = 1.5 mm, 37,697 of them).

    python -m benchmarks.bench_imaging [--quick]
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
from tests import reference  # noqa: E402


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="one repeat of the whole pings")
    parser.add_argument("--json", type=Path)
    args = parser.parse_args(argv)
    import numba

    import sonarsim
    from sonarsim.beamforming import delay_and_sum, plane_wave_delays
    from sonarsim.echoes import synthesize_echoes
    from sonarsim.imaging import PingConfig, ping
    from sonarsim.pulse import ToneBurst
    from sonarsim.seabed import seabed_scatterers

    print(f"numba {numba.__version__}, {numba.get_num_threads()} threads")
    array = sonarsim.LineArray()
    rng = np.random.default_rng(0)
    scatterers = seabed_scatterers(
        (-10.5, 10.5), lambda x: 2.5 * np.abs(x), spacing=array.wavelength / 2, rng=rng
    )
    results = {}

    # 1. whole pings, three fidelity levels
    repeats = 1 if args.quick else 3
    for mode in ("signal", "iq", "beam", "baseband"):
        config = PingConfig(mode=mode, detector="phase")
        ping(scatterers, 0.0, 30.0, config=config, array=array, rng=rng)  # compile, warm
        samples = []
        for _ in range(repeats):
            start = time.perf_counter()
            ping(scatterers, 0.0, 30.0, config=config, array=array, rng=rng)
            samples.append(time.perf_counter() - start)
        seconds = float(np.median(samples))
        results[f"ping_{mode}_s"] = seconds
        print(
            f"ping, {mode:>8} level: {seconds:7.3f} s  = {1 / seconds:6.2f} pings/s "
            f"({config.angles.size} beams, {config.window(1500.0)[1]} samples per beam)"
        )

    # 2. echo synthesis against the windowed NumPy twin (reduced size for the twin's sake)
    pulse = ToneBurst()
    n_scat = 2000
    pick = rng.choice(scatterers[0].size, n_scat, replace=False)
    sx, sz, sc = (s[pick] for s in scatterers)
    start_time, n_samples = 2 * 4.0 / 1500, 150_000
    alpha = 0.12

    def numba_synthesis():
        synthesize_echoes(
            sx,
            sz,
            sc,
            vehicle_x=0.0,
            vehicle_z=30.0,
            array=array,
            pulse=pulse,
            start_time=start_time,
            n_samples=n_samples,
            absorption_db_per_m=alpha,
            tvg=False,
            noise_level=0.0,
        )

    def numpy_synthesis():
        reference.synthesize_windowed(
            array.element_x,
            30.0,
            0.0,
            30.0,
            sx,
            sz,
            sc,
            1500.0,
            alpha,
            pulse.frequency,
            pulse.sigma,
            pulse.half_span,
            start_time,
            5e6,
            n_samples,
        )

    t_numba = median_time(numba_synthesis, repeats=5)
    t_numpy = median_time(numpy_synthesis, repeats=3, min_time=0.0)
    pairs = n_scat * array.n_elements
    results.update(
        synthesis_numba_s=t_numba, synthesis_numpy_s=t_numpy, synthesis_pairs_per_s=pairs / t_numba
    )
    print(
        f"echo synthesis, {n_scat} scatterers x {array.n_elements} elements: numba "
        f"{t_numba * 1e3:.1f} ms ({pairs / t_numba:.3g} scatterer-elements/s), NumPy twin "
        f"{t_numpy * 1e3:.1f} ms, ratio {t_numpy / t_numba:.1f}"
    )

    # 3. delay-and-sum against its NumPy twin (20,000 samples, 91 beams)
    signals = rng.normal(size=(array.n_elements, 20_000))
    angles = np.radians(np.arange(-45, 46, 1.0))
    delays = plane_wave_delays(array.element_x, angles, 1500.0) * 5e6
    for dtype in (np.float64, np.float32):
        data = signals.astype(dtype)
        t = median_time(
            lambda data=data: delay_and_sum(
                data, sample_rate=5e6, element_x=array.element_x, angles=angles, sound_speed=1500.0
            ),
            repeats=5,
        )
        results[f"das_{np.dtype(dtype).name}_s"] = t
        print(
            f"delay-and-sum {np.dtype(dtype).name}, 91 beams x 40 elements x 20,000 samples, "
            f"6 taps: {t * 1e3:.1f} ms"
        )
    t_twin = median_time(
        lambda: reference.delay_and_sum(signals, delays, np.ones(array.n_elements), 6),
        repeats=3,
        min_time=0.0,
    )
    results["das_numpy_s"] = t_twin
    print(
        f"delay-and-sum NumPy twin (float64): {t_twin * 1e3:.1f} ms, ratio "
        f"{t_twin / results['das_float64_s']:.1f}"
    )
    print("ratios = NumPy twin time / Numba time, medians, same process")
    if args.json:
        args.json.write_text(json.dumps(results, indent=2))
    return 0 if all(math.isfinite(v) for v in results.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
