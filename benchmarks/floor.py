"""The machine's floor, and the delay-and-sum kernel as a multiple of it.

Floor: the FLOP/s of a float64 matrix product (numpy's BLAS, all cores) and the GB/s of a
large copy, each the best of its repeats (a floor is the best the machine does). The DAS
reference problem of the performance issue (40 elements, 20,000 samples at 5 MHz, 181
plane-wave beams over +-45 deg) has beams x elements x samples = 144.8 M terms; counting 4
flops per term (an interpolated sample: two multiply-adds) at the matrix-product rate gives
its compute floor; its memory floor is reading the 40 x 20,000 inputs once and writing the
181 x 20,000 outputs once. Also measured: cold start (import plus first calls with an empty
Numba cache) and warm start (a filled cache), each in a fresh interpreter.

    python -m benchmarks.floor
"""

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from benchmarks._stream_kernel import stream_fma  # noqa: E402
from benchmarks._timing import best_time, median_time  # noqa: E402

START_SCRIPT = """
import json, time
t0 = time.perf_counter()
import numpy as np
import sonarsim
from sonarsim.acoustics import (
    LineArray, beam_pattern, delay_and_sum, delay_and_sum_iq, demodulate, envelope_peaks,
    synthesize_echoes,
)
imported = time.perf_counter() - t0
rng = np.random.default_rng(0)
array = LineArray()
signals = rng.normal(size=(40, 2000))
das = dict(sample_rate=5e6, array=array, angles=[0.0, 0.1])
calls = {
    "beam pattern": lambda: beam_pattern(np.linspace(-1, 1, 11)),
    "DAS polyphase": lambda: delay_and_sum(signals, **das),
    "DAS Lagrange": lambda: delay_and_sum(signals, interpolation="lagrange", **das),
    "echo synthesis": lambda: synthesize_echoes(
        np.array([0.1]), np.array([-2.0]), np.array([1.0 + 0j]), vehicle_x=0.0,
        vehicle_z=0.0, n_samples=2000, start_time=2 * 1.5 / 1500, noise_level=0.0),
    "envelope/peak": lambda: envelope_peaks(signals, sample_rate=5e6, carrier=5e5),
    "baseband": lambda: delay_and_sum_iq(
        demodulate(signals, sample_rate=5e6, carrier=5e5), sample_rate=5e5,
        array=array, angles=[0.0]),
    "mission step loop": lambda: sonarsim.run_mission(sonarsim.parse_scenario(
        "[seabed]\\nn_points = 101\\n[simulation]\\nduration = 0.1\\n")),
}
first = {}
for name, call in calls.items():
    start = time.perf_counter()
    call()
    first[name] = time.perf_counter() - start
print(json.dumps({"import": imported, "first_calls": first}))
"""


def stream_flops(n=1024, repeats=2000, dtype=np.float64):
    """FLOP/s of the DAS's inner loop shape: 16 streams of ``dtype`` from L2 multiply-added
    into one in L1 (2 flops per stream element), on every thread: the rate a streaming kernel
    can reach here, as opposed to the matrix product's register-blocked rate (float32 has
    twice the vector lanes, so it has its own floor)."""
    import numba

    threads = numba.get_num_threads()
    rng = np.random.default_rng(3)
    target = np.zeros((threads, n), dtype=dtype)
    # rows n + 24 long: a power-of-two stride would put all 16 streams in the same cache sets
    source = rng.random((threads, 16, n + 24)).astype(dtype)
    coefficients = rng.random(16).astype(dtype)
    seconds = best_time(lambda: stream_fma(target, source, coefficients, repeats), repeats=5)
    return threads * repeats * n * 32 / seconds


def matmul_flops(n=2048, dtype=np.float64):
    a = np.random.default_rng(0).normal(size=(n, n)).astype(dtype)
    b = np.random.default_rng(1).normal(size=(n, n)).astype(dtype)
    seconds = best_time(lambda: a @ b, repeats=5)
    return 2 * n**3 / seconds


def copy_bandwidth(n_bytes=512 * 2**20):
    source = np.ones(n_bytes // 8)
    target = np.empty_like(source)
    seconds = best_time(lambda: np.copyto(target, source), repeats=5)
    return 2 * n_bytes / seconds  # read + write


def start_times():
    """{"cold": ..., "warm": ...}: import sonarsim and the first call of each kernel (s), in
    a fresh interpreter with an empty Numba cache, then again with the cache it filled."""
    results = {}
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        for label in ("cold", "warm"):
            done = subprocess.run(
                [sys.executable, "-c", START_SCRIPT],
                env=env,
                cwd=ROOT,
                capture_output=True,
                text=True,
                check=True,
            )
            results[label] = json.loads(done.stdout.strip().splitlines()[-1])
    return results


def print_start_times(starts):
    for label, times in starts.items():
        calls = ", ".join(f"{name} {t:.2f}" for name, t in times["first_calls"].items())
        total = sum(times["first_calls"].values())
        print(
            f"{label} start: import sonarsim {times['import']:.2f} s; first calls "
            f"{total:.2f} s ({calls})"
        )


def main(argv=None):
    from sonarsim.acoustics import LineArray, delay_and_sum

    flops = matmul_flops()
    bandwidth = copy_bandwidth()
    array = LineArray()
    angles = np.radians(np.linspace(-45, 45, 181))
    signals = np.random.default_rng(2).normal(size=(40, 20_000))
    terms = angles.size * 40 * 20_000
    compute_floor = 4 * terms / flops
    memory_floor = (signals.nbytes + angles.size * 20_000 * 8) / bandwidth
    floor = max(compute_floor, memory_floor)
    print(f"float64 matrix product: {flops / 1e9:.1f} GFLOP/s; copy: {bandwidth / 1e9:.1f} GB/s")
    print(
        f"DAS reference problem: {terms / 1e6:.1f} M terms; floor {floor * 1e3:.2f} ms "
        f"(compute {compute_floor * 1e3:.2f} ms, memory {memory_floor * 1e3:.2f} ms)"
    )
    results = {"matmul_flops": flops, "copy_bytes_per_s": bandwidth, "das_floor_s": floor}
    for dtype in (np.float64, np.float32):
        data = signals.astype(dtype)
        seconds = median_time(
            lambda data=data: delay_and_sum(
                data,
                sample_rate=5e6,
                array=array,
                angles=angles,
            ),
            repeats=5,
        )
        results[f"das_{np.dtype(dtype).name}_s"] = seconds
        print(f"DAS {np.dtype(dtype).name}: {seconds * 1e3:.1f} ms = {seconds / floor:.1f} x floor")
    started = time.perf_counter()
    starts = start_times()
    print_start_times(starts)
    results["start"] = starts
    print(f"(start measurements took {time.perf_counter() - started:.0f} s)")
    if argv and "--json" in argv:
        Path(argv[argv.index("--json") + 1]).write_text(json.dumps(results, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
