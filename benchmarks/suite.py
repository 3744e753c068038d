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


def once(function):
    """Seconds of one call after a warm-up call (for the slow twins)."""
    function()
    start = time.perf_counter()
    function()
    return time.perf_counter() - start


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
    from sonarsim.beamforming import delay_and_sum, plane_wave_delays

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
        das_floor = problems.das_floor(floor, itemsize=np.dtype(dtype).itemsize)
        stream = problems.das_floor(
            floor, itemsize=np.dtype(dtype).itemsize, flops_key="stream_flops"
        )
        table.add(
            name,
            f"ours polyphase {label}",
            times[label],
            floor=das_floor,
            note=f"{times[label] / stream:.1f}x the streaming floor",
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
    from sonarsim.beamforming import delay_and_sum
    from sonarsim.detection import envelope, envelope_peaks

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
    from sonarsim.pulse import ToneBurst

    pulse = ToneBurst()
    for count in (1_000, 100_000):
        x, z, c = problems.random_scatterers(count, rng)
        twin = not (quick and count > 1_000)
        synthesis_case(table, floor, array, pulse, (x, z, c), repeats, twin, results)


def synthesis_case(table, floor, array, pulse, scatterers, repeats, twin, results):
    from sonarsim import testing as reference
    from sonarsim.echoes import synthesize_echoes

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


def ping_section(table, array, rng, quick, results):
    from sonarsim.imaging import PingConfig, ping
    from sonarsim.seabed import seabed_scatterers

    scatterers = seabed_scatterers(
        (-10.5, 10.5), lambda x: 2.5 * np.abs(x), spacing=array.wavelength / 2, rng=rng
    )
    repeats = 1 if quick else 3
    for mode, label in (
        ("signal", "RF: synthesis, DAS, envelope"),
        ("iq", "element IQ: demod, IQ DAS"),
        ("baseband", "eq. 2 in baseband"),
    ):
        config = PingConfig(mode=mode, detector="peak")
        run = lambda config=config: ping(scatterers, 0.0, 30.0, config=config, array=array, rng=rng)  # noqa: E731
        run()
        samples = []
        for _ in range(repeats):
            start = time.perf_counter()
            run()
            samples.append(time.perf_counter() - start)
        seconds = float(np.median(samples))
        table.add(
            f"ping, paper V at 30 m ({mode})",
            label,
            seconds,
            note=f"{1 / seconds:.2f} pings/s; {config.angles.size} beams, 2-35 m gate",
        )
        results[f"ping_{mode}_s"] = seconds


def processing_section(table, floor, array, rng, repeats, results):
    """After echo synthesis: RF (DAS + fused envelope/peak) against complex baseband
    (demodulation + phase-corrected DAS + |b| and its maximum), on the same element signals
    of one gated paper ping."""
    from sonarsim.acquisition import Acquisition
    from sonarsim.baseband import delay_and_sum_iq, demodulate, lowpass_taps
    from sonarsim.beamforming import delay_and_sum
    from sonarsim.detection import envelope_peaks
    from sonarsim.imaging import PingConfig
    from sonarsim.ping_elements import echo_gate, element_signals
    from sonarsim.seabed import seabed_scatterers

    scatterers = seabed_scatterers(
        (-10.5, 10.5), lambda x: 2.5 * np.abs(x), spacing=array.wavelength / 2, rng=rng
    )
    config = PingConfig(mode="iq", detector="peak")
    acquisition = Acquisition.for_ping(config, array)
    gate = echo_gate(
        scatterers, 0.0, 30.0, config=config, acquisition=acquisition, align=config.decimation
    )
    signals = element_signals(
        scatterers, 0.0, 30.0, config=config, acquisition=acquisition, rng=rng, gate=gate
    )
    start = config.window(acquisition)[0] + gate[0] / config.sample_rate
    angles = config.angles

    def rf():
        beams = delay_and_sum(
            signals,
            sample_rate=config.sample_rate,
            array=array,
            angles=angles,
        )
        return envelope_peaks(
            beams, sample_rate=config.sample_rate, carrier=array.frequency, start_time=start
        )

    def demodulated():
        return demodulate(
            signals,
            sample_rate=config.sample_rate,
            carrier=array.frequency,
            decimation=config.decimation,
            start_time=start,
        )

    def iq_beams(baseband, interpolation="polyphase"):
        return delay_and_sum_iq(
            baseband,
            sample_rate=config.rate,
            array=array,
            angles=angles,
            interpolation=interpolation,
        )

    def iq():
        envelope = np.abs(iq_beams(demodulated()))
        return envelope, np.argmax(envelope, axis=1)

    name = f"ping processing {angles.size} x 40 x {signals.shape[1]:,}"
    t_rf = median_time(rf, repeats=repeats)
    t_iq = median_time(iq, repeats=repeats)
    table.add(name, "RF: DAS + fused envelope", t_rf)
    table.add(name, "IQ: demod + IQ DAS + |b|", t_iq, ours=t_rf, note="(ratio to RF)")
    # the IQ kernels one by one, against their floors
    baseband = demodulated()
    n_taps = lowpass_taps(config.sample_rate, config.decimation).size
    t_demod = median_time(demodulated, repeats=repeats)
    table.add(
        name,
        "IQ: demodulation",
        t_demod,
        floor=problems.demodulation_floor(
            floor,
            n_elements=signals.shape[0],
            n_samples=signals.shape[1],
            n_taps=n_taps,
            decimation=config.decimation,
        ),
        note=f"{n_taps}-tap FIR, D = {config.decimation}, polyphase",
    )
    iq_times = {
        interpolation: median_time(lambda i=interpolation: iq_beams(baseband, i), repeats=repeats)
        for interpolation in ("polyphase", "lagrange")
    }
    shape = dict(n_beams=angles.size, n_elements=40, n_samples=baseband.shape[1])
    iq_floor = problems.iq_das_floor(floor, **shape)
    iq_stream = problems.iq_das_floor(floor, **shape, flops_key="stream_flops")
    table.add(
        name,
        "IQ: DAS polyphase",
        iq_times["polyphase"],
        floor=iq_floor,
        note=f"{iq_times['polyphase'] / iq_stream:.1f}x the streaming floor",
    )
    table.add(
        name,
        "IQ: DAS 4-tap Lagrange",
        iq_times["lagrange"],
        ours=iq_times["polyphase"],
        floor=iq_floor,
    )
    # the same triplets: ranges within the range resolution where both see an echo
    _, index_rf, _ = rf()
    _, index_iq = iq()
    range_rf = 0.5 * array.sound_speed * index_rf / config.sample_rate
    range_iq = 0.5 * array.sound_speed * index_iq / config.rate
    resolution = 0.5 * array.sound_speed / config.bandwidth
    within = float(np.mean(np.abs(range_rf - range_iq) <= resolution))
    print(
        f"  RF and IQ ranges within the {resolution * 1e3:.1f} mm resolution on "
        f"{within * 100:.0f} % of the beams"
    )
    results.update(
        processing_rf_s=t_rf,
        processing_iq_s=t_iq,
        demodulation_s=t_demod,
        iq_das_polyphase_s=iq_times["polyphase"],
        iq_das_lagrange_s=iq_times["lagrange"],
        rf_iq_range_agreement=within,
    )


def coverage_section(table, array, rng, repeats, results):
    from benchmarks.bench_coverage_step import measure_case
    from sonarsim import BeamPatternSensor

    sensor = BeamPatternSensor(array, line_height=30.0)
    for n_vehicles, n_points in ((2, 2_001), (64, 200_000)):
        t = measure_case(sensor, array, rng, n_vehicles, n_points, repeats)
        name = f"coverage step N={n_vehicles} M={n_points:,}"
        ours = t["sensor_numba"] + t["step_numba"]
        table.add(name, "ours (sensor + step)", ours)
        table.add(name, "NumPy twin", t["sensor_numpy"] + t["step_numpy"], ours=ours)
        results[f"coverage_{n_vehicles}x{n_points}"] = t


def peer_section(table, array, signals, beams, peer_root, repeats, results):
    from benchmarks import peer_checks
    from sonarsim.beamforming import delay_and_sum
    from sonarsim.detection import envelope_peaks
    from sonarsim.echoes import synthesize_echoes

    _, index, value = envelope_peaks(
        beams,
        sample_rate=problems.SAMPLE_RATE,
        carrier=array.frequency,
        start_time=problems.record_start(),
    )
    ours = {"index": index, "value": value}
    geometry = peer_checks.geometry_check(
        index, peer_checks.scatterer_beams(value), problems.das_angles()
    )
    results["ours_geometry"] = geometry
    print(
        f"ours on the four-scatterer record: beams at the nearest angles: "
        f"{geometry['beams_match']}, peaks within {geometry['max_arrival_error_samples']:.2f} "
        "samples of the echo arrival"
    )
    das = peer_checks.das_peers(signals, array, ours, peer_root, repeats, print)
    name = "DAS 181 x 40 x 20,000"
    for peer, label in (("acoular", "acoular BeamformerTime"), ("arlpy", "arlpy delay_and_sum")):
        if "seconds" in das[peer]:
            out = das[peer]
            table.add(
                name,
                f"{label} {out['version']}",
                out["seconds"],
                ours=results["das_float64_s"],
                floor=results["das_floor_s"],
                note=f"agrees: {out['agrees']} (peaks within "
                f"{out['max_peak_difference_samples']:.2f} samples)",
            )
    results["peers_das"] = das

    def ours_das(rf):
        return delay_and_sum(
            rf,
            sample_rate=problems.SAMPLE_RATE,
            array=array,
            angles=problems.das_angles(),
        )

    def ours_synthesis(x, z, n_samples):
        return median_time(
            lambda: synthesize_echoes(
                x,
                z,
                np.ones(x.size, dtype=complex),
                vehicle_x=0.0,
                vehicle_z=0.0,
                array=array,
                sample_rate=problems.SAMPLE_RATE,
                n_samples=n_samples,
                tvg=False,
                noise_level=0.0,
            ),
            repeats=3,
        )

    pymust = peer_checks.pymust_peer(array, ours_das, ours_synthesis, peer_root, 1, print)
    results["peer_pymust"] = pymust
    if "dasmtx_build_s" in pymust:
        pixels = pymust["dasmtx_pixels"]
        per_output = results["das_float64_s"] / (problems.N_BEAMS * problems.N_SAMPLES)
        table.add(
            f"DAS (PyMUST: {pixels:,} pixels)",
            f"PyMUST dasmtx build+apply {pymust['version']}",
            pymust["dasmtx_build_s"] + pymust["dasmtx_apply_s"],
            ours=per_output * pixels,
            note=f"agrees: {pymust['agrees']} (ranges within "
            f"{pymust['max_range_difference_m'] * 1e3:.2f} mm); vs ours per output",
        )
        table.add(
            f"DAS (PyMUST: {pixels:,} pixels)",
            "PyMUST sparse M @ rf only",
            pymust["dasmtx_apply_s"],
            ours=per_output * pixels,
            note=f"M has {pymust['dasmtx_nonzeros']:,} nonzeros",
        )
    if "simus_s" in pymust:
        name = f"echo synthesis 100 x 40 x {pymust['simus_samples']:,}"
        table.add(name, "ours", pymust["ours_synthesis_same_size_s"])
        table.add(
            name,
            f"PyMUST simus {pymust['version']}",
            pymust["simus_s"],
            ours=pymust["ours_synthesis_same_size_s"],
        )


def main(argv=None, prog="python -m benchmarks"):
    parser = argparse.ArgumentParser(prog=prog, description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer repeats, no slow twins")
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
    array = sonarsim.LineArray()
    floor = {
        "matmul_flops": matmul_flops(),
        "copy_bytes_per_s": copy_bandwidth(),
        "stream_flops": stream_flops(),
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
        f"floor: float64 matrix product {floor['matmul_flops'] / 1e9:.1f} GFLOP/s, copy "
        f"{floor['copy_bytes_per_s'] / 1e9:.1f} GB/s, 16-stream multiply-add "
        f"{floor['stream_flops'] / 1e9:.1f} GFLOP/s; numba {numba.__version__}, "
        f"{numba.get_num_threads()} threads"
    )
    table = Table()
    signals = das_section(table, floor, array, rng, repeats, args.quick, results)
    beams = envelope_section(table, floor, array, signals, repeats, results)
    synthesis_section(table, floor, array, rng, repeats, args.quick, results)
    ping_section(table, array, rng, args.quick, results)
    processing_section(table, floor, array, rng, repeats, results)
    coverage_section(table, array, rng, repeats, results)
    if args.peers:
        peer_section(table, array, signals, beams, args.peer_envs, 3, results)
    gpu = sonarsim.gpu_status()
    results["gpu"] = gpu
    print(f"GPU delay-and-sum: {gpu}")
    if not args.no_start:
        starts = start_times()
        results["start"] = starts
        print_start_times(starts)
    results["rows"] = table.rows
    results["wall_s"] = time.perf_counter() - started
    print(
        "medians of repeated calls in this process; 'vs ours' = time / our float64 time; "
        "'x floor' = time / the kernel's floor (benchmarks/problems.py)"
    )
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(results, indent=2, default=float))
    print(f"wrote {args.json} ({results['wall_s']:.0f} s)")
    finite = all(math.isfinite(row["seconds"]) for row in table.rows)
    return 0 if finite else 1


if __name__ == "__main__":
    sys.exit(main())
