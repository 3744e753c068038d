"""The benchmark suite: reference problems, our kernels against their NumPy twins, the peers
and the machine's floor, all in one run. Prints a table of medians, ratios and multiples of
each kernel's floor (see benchmarks/problems.py for how the floors are counted) and writes
JSON.

    python -m benchmarks [--quick] [--peers] [--peer-envs DIR] [--json PATH] [--no-start]

--peers installs acoular, arlpy and PyMUST (pins: pyproject's peer-* extras) each into its own
venv under --peer-envs (default .peers/) on first use, and runs each in its own process.
"""

import argparse
import json
import math
import platform
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from benchmarks import problems  # noqa: E402
from benchmarks._timing import median_time  # noqa: E402
from benchmarks.floor import (  # noqa: E402
    copy_bandwidth,
    matmul_flops,
    print_start_times,
    start_times,
    stream_flops,
)
from benchmarks.suite_peers import peer_section  # noqa: E402
from benchmarks.suite_pipeline import coverage_section, ping_section, processing_section  # noqa: E402


def once(function):
    """Seconds of one call after a warm-up call (for the slow twins)."""
    function()
    start = time.perf_counter()
    function()
    return time.perf_counter() - start


COLUMNS = (
    "columns: median = of repeated calls in this process; vs ours = time / our float64 kernel "
    "on the same problem\n(ping rows: time / the plain linear-interpolation DAS yardstick, "
    "1.0x = real time at its rate); x floor = time / the\nproblem's floor on this machine "
    "(benchmarks/problems.py: the larger of its flops at the measured rate and its\nbytes at "
    "the copy rate; never below 1, or the floor is counted wrong); note = rates and context"
)


class Table:
    """Rows of (problem, implementation, seconds, ratio, x floor, note), printed as they come."""

    def __init__(self):
        self.rows = []
        print(
            f"{'problem':<34} {'implementation':<28} {'median':>10} {'vs ours':>8} "
            f"{'x floor':>8}  note"
        )
        print("-" * 110)

    def add(self, problem, implementation, seconds, *, ours=None, floor=None, note=""):
        ratio = seconds / ours if ours else None
        multiple = seconds / floor if floor else None
        if multiple is not None and multiple < 1:
            note = f"{note} [BELOW THE FLOOR: the floor is counted wrong]".strip()
        self.rows.append(
            dict(
                problem=problem,
                implementation=implementation,
                seconds=seconds,
                ratio_to_ours=ratio,
                multiple_of_floor=multiple,
                note=note,
            )
        )
        shown = f"{seconds * 1e3:8.1f}ms" if seconds < 10 else f"{seconds:8.1f} s"
        print(
            f"{problem:<34} {implementation:<28} {shown:>10} "
            f"{'' if ratio is None else f'{ratio:7.1f}x':>8} "
            f"{'' if multiple is None else f'{multiple:7.1f}x':>8}  {note}",
            flush=True,
        )


def das_section(table, floor, array, rng, repeats, quick, results):
    from sonarsim import testing as reference
    from sonarsim.acoustics.beamforming import delay_and_sum, plane_wave_delays

    angles = problems.das_angles()
    # the four-scatterer record (noise-free: the peers' outputs are compared on it)
    signals = problems.agreement_signals(array)
    common = dict(
        sample_rate=problems.SAMPLE_RATE,
        array=array,
        angles=angles,
    )
    name = "DAS 181 x 40 x 20,000"
    times = {}
    for dtype, label in ((np.float64, "float64"), (np.float32, "float32")):
        data = signals.astype(dtype)
        times[label] = median_time(lambda data=data: delay_and_sum(data, **common), repeats=repeats)
        suffix = "" if dtype is np.float64 else "_float32"  # each precision has its floor
        das_floor = problems.das_floor(
            floor, itemsize=np.dtype(dtype).itemsize, flops_key="matmul_flops" + suffix
        )
        stream = problems.das_floor(
            floor, itemsize=np.dtype(dtype).itemsize, flops_key="stream_flops" + suffix
        )
        table.add(
            name,
            f"ours polyphase {label}",
            times[label],
            floor=das_floor,
            note=f"{times[label] / stream:.1f}x the streaming floor"
            + (" [BELOW: the floor is counted wrong]" if times[label] < stream else ""),
        )
    ours = times["float64"]
    das_floor = problems.das_floor(floor)
    lagrange = median_time(
        lambda: delay_and_sum(signals, interpolation="lagrange", **common), repeats=repeats
    )
    table.add(name, "ours 6-tap Lagrange float64", lagrange, ours=ours, floor=das_floor)
    if not quick:
        delays = plane_wave_delays(array.element_x, angles, problems.SOUND_SPEED)
        twin = once(
            lambda: reference.delay_and_sum(
                signals, delays * problems.SAMPLE_RATE, np.ones(array.n_elements), 6
            )
        )
        table.add(name, "NumPy twin (6-tap) float64", twin, ours=ours, floor=das_floor)
        results["das_numpy_s"] = twin
    results.update(
        das_float64_s=times["float64"],
        das_float32_s=times["float32"],
        das_lagrange_s=lagrange,
        das_floor_s=das_floor,
    )
    return signals


def envelope_section(table, floor, array, signals, repeats, results):
    from sonarsim.acoustics.beamforming import delay_and_sum
    from sonarsim.acoustics.detection import envelope, envelope_peaks

    beams = delay_and_sum(
        signals,
        sample_rate=problems.SAMPLE_RATE,
        array=array,
        angles=problems.das_angles(),
    )
    name = "envelope + peaks 181 x 20,000"
    fused = median_time(
        lambda: envelope_peaks(beams, sample_rate=problems.SAMPLE_RATE, carrier=array.frequency),
        repeats=repeats,
    )
    table.add(name, "ours fused kernel", fused, floor=problems.envelope_floor(floor))
    hilbert = median_time(lambda: np.argmax(envelope(beams), axis=1), repeats=max(3, repeats // 2))
    table.add(name, "SciPy FFT Hilbert + argmax", hilbert, ours=fused)
    results.update(envelope_fused_s=fused, envelope_hilbert_s=hilbert)
    return beams


def synthesis_section(table, floor, array, rng, repeats, quick, results):
    from sonarsim.acoustics.pulse import ToneBurst

    pulse = ToneBurst()
    for count in (1_000, 100_000):
        x, z, c = problems.random_scatterers(count, rng)
        twin = not (quick and count > 1_000)
        synthesis_case(table, floor, array, pulse, (x, z, c), repeats, twin, results)


def synthesis_case(table, floor, array, pulse, scatterers, repeats, twin, results):
    from sonarsim import testing as reference
    from sonarsim.acoustics.echoes import synthesize_echoes

    x, z, c = scatterers
    count = x.size
    args = dict(
        vehicle_x=0.0,
        vehicle_z=0.0,
        array=array,
        pulse=pulse,
        sample_rate=problems.SAMPLE_RATE,
        start_time=problems.record_start(),
        n_samples=problems.N_SAMPLES,
        absorption_db_per_m=0.12,
        tvg=False,
        noise_level=0.0,
    )
    name = f"echo synthesis {count:,} x 40 x 20,000"
    ours = median_time(lambda: synthesize_echoes(x, z, c, **args), repeats=repeats)
    pairs = count * array.n_elements
    pulse_samples = 2 * pulse.half_span * problems.SAMPLE_RATE
    table.add(
        name,
        "ours",
        ours,
        floor=problems.synthesis_floor(floor, pairs, pulse_samples),
        note=f"{pairs / ours:.3g} scatterer-elements/s",
    )
    results[f"synthesis_{count}_s"] = ours
    if not twin:
        return
    seconds = once(
        lambda: reference.synthesize_windowed(
            array.element_x,
            0.0,
            0.0,
            0.0,
            x,
            z,
            c,
            problems.SOUND_SPEED,
            0.12,
            pulse.frequency,
            pulse.sigma,
            pulse.half_span,
            problems.record_start(),
            problems.SAMPLE_RATE,
            problems.N_SAMPLES,
        )
    )
    table.add(name, "NumPy twin (windowed)", seconds, ours=ours)
    results[f"synthesis_{count}_numpy_s"] = seconds


def main(argv=None, prog="python -m benchmarks"):
    parser = argparse.ArgumentParser(prog=prog, description=__doc__.splitlines()[0])
    parser.add_argument(
        "--quick",
        action="store_true",
        help="fewer repeats, no slow twins, no cold/warm start (under a minute on 2 cores)",
    )
    parser.add_argument("--peers", action="store_true", help="also run acoular, arlpy, PyMUST")
    parser.add_argument("--peer-envs", type=Path, default=ROOT / ".peers")
    parser.add_argument("--json", type=Path, default=ROOT / "out" / "bench" / "bench.json")
    parser.add_argument("--no-start", action="store_true", help="skip cold/warm start")
    args = parser.parse_args(argv)
    started = time.perf_counter()
    import numba

    import sonarsim

    repeats = 3 if args.quick else 7
    rng = np.random.default_rng(2026)
    array = sonarsim.acoustics.LineArray()
    floor = {
        "matmul_flops": matmul_flops(),
        "copy_bytes_per_s": copy_bandwidth(),
        "stream_flops": stream_flops(),
        "matmul_flops_float32": matmul_flops(dtype=np.float32),
        "stream_flops_float32": stream_flops(dtype=np.float32),
    }
    results = {
        "machine": {
            "platform": platform.platform(),
            "processor": platform.processor(),
            "numba_threads": numba.get_num_threads(),
            "numba": numba.__version__,
            "numpy": np.__version__,
        },
        "floor": floor,
    }
    print(
        f"floor: matrix product {floor['matmul_flops'] / 1e9:.1f} GFLOP/s float64, "
        f"{floor['matmul_flops_float32'] / 1e9:.1f} float32; copy "
        f"{floor['copy_bytes_per_s'] / 1e9:.1f} GB/s; 16-stream multiply-add "
        f"{floor['stream_flops'] / 1e9:.1f} GFLOP/s float64, "
        f"{floor['stream_flops_float32'] / 1e9:.1f} float32; numba {numba.__version__}, "
        f"{numba.get_num_threads()} threads"
    )
    print(COLUMNS)
    table = Table()
    signals = das_section(table, floor, array, rng, repeats, args.quick, results)
    beams = envelope_section(table, floor, array, signals, repeats, results)
    synthesis_section(table, floor, array, rng, repeats, args.quick, results)
    ping_section(table, array, rng, args.quick, results)
    processing_section(table, floor, array, rng, repeats, results)
    coverage_section(table, array, rng, repeats, results)
    if args.peers:
        peer_section(table, array, signals, beams, args.peer_envs, 3, results)
    gpu = sonarsim.acoustics.gpu_status()
    results["gpu"] = gpu
    print(f"GPU delay-and-sum: {gpu}")
    if args.quick and not args.no_start:
        print(
            "cold/warm start: not measured with --quick (it compiles every kernel in a fresh "
            "interpreter, ~40 s); run without --quick, or python -m benchmarks.floor"
        )
    elif not args.no_start:
        starts = start_times()
        results["start"] = starts
        print_start_times(starts)
    results["rows"] = table.rows
    results["wall_s"] = time.perf_counter() - started
    print(COLUMNS)
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(results, indent=2, default=float))
    print(f"wrote {args.json} ({results['wall_s']:.0f} s)")
    finite = all(math.isfinite(row["seconds"]) for row in table.rows)
    return 0 if finite else 1


if __name__ == "__main__":
    sys.exit(main())
