"""Whole paper pings against two yardsticks, interleaved in one process: why the ratio of a
ping to "a plain Numba linear DAS" depends on which DAS.

Yardsticks (benchmarks/_linear_das.py, the same kernel):
  reference  the suite's fixed problem: 181 beams x 40 elements x 20,000 samples (5 MHz)
  ping-size  the paper ping's own: 91 beams x 40 elements x the RF samples of its gated
             echoes (sonarsim.ping.elements.echo_gate)
  91 beams   the ping's 91 beams over the reference's 20,000 samples
Each repeat times every yardstick and ping once, in turn, so that load on a noisy machine
falls on all of them alike; the medians and the ratios are printed.

    python -m benchmarks.ping_rate [--repeats 7] [--modes iq,signal] [--detectors peak,phase]
"""

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))


def main(argv=None):
    import sonarsim
    from benchmarks import problems
    from benchmarks._linear_das import linear_das
    from sonarsim.acoustics.beamforming import plane_wave_delays
    from sonarsim.ping.chain import PingConfig, ping
    from sonarsim.ping.elements import echo_gate
    from sonarsim.ping.scene import ping_acquisition
    from sonarsim.seabed.scatterers import seabed_scatterers

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--modes", default="iq,signal")
    parser.add_argument("--detectors", default="peak,phase")
    args = parser.parse_args(argv)
    rng = np.random.default_rng(0)
    array = sonarsim.acoustics.LineArray()
    scatterers = seabed_scatterers(
        (-10.5, 10.5), lambda x: 2.5 * np.abs(x), spacing=array.wavelength / 2, rng=rng
    )
    default = PingConfig()
    _, gated = echo_gate(scatterers, 0.0, 30.0, config=default,
                         acquisition=ping_acquisition(default, array))  # fmt: skip

    def yardstick(beams, samples):
        signals = rng.standard_normal((array.n_elements, samples))
        delays = (
            plane_wave_delays(
                array.element_x, np.radians(np.linspace(-45, 45, beams)), array.sound_speed
            )
            * problems.SAMPLE_RATE
        )
        out = np.zeros((beams, samples))
        return lambda: linear_das(signals, delays, out)

    jobs = {
        f"reference DAS {problems.N_BEAMS}x40x{problems.N_SAMPLES}": yardstick(
            problems.N_BEAMS, problems.N_SAMPLES
        ),
        f"ping-size DAS {default.angles.size}x40x{gated}": yardstick(default.angles.size, gated),
        f"the ping's beams DAS {default.angles.size}x40x{problems.N_SAMPLES}": yardstick(
            default.angles.size, problems.N_SAMPLES
        ),
    }
    for mode in args.modes.split(","):
        for detector in args.detectors.split(","):
            config = PingConfig(mode=mode, detector=detector)
            jobs[f"ping {mode} {detector}"] = lambda config=config: ping(
                scatterers, 0.0, 30.0, config=config, array=array, rng=rng
            )
    for job in jobs.values():  # compile and warm
        job()
    seconds = {name: [] for name in jobs}
    for _ in range(args.repeats):
        for name, job in jobs.items():
            started = time.perf_counter()
            job()
            seconds[name].append(time.perf_counter() - started)
    median = {name: float(np.median(v)) for name, v in seconds.items()}
    reference, own, beams = list(median.values())[:3]
    print(f"{args.repeats} interleaved repeats; medians (spread: min-max)")
    print("| job | ms | x reference DAS | x ping-size DAS | x the ping's beams DAS |")
    print("| --- | --- | --- | --- | --- |")
    for name, value in median.items():
        low, high = min(seconds[name]), max(seconds[name])
        print(
            f"| {name} | {1e3 * value:.0f} ({1e3 * low:.0f}-{1e3 * high:.0f}) | "
            f"{value / reference:.2f} | {value / own:.2f} | {value / beams:.2f} |"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
