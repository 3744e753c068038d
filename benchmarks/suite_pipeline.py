"""The benchmark suite's ping-level sections (whole pings per mode and detector, the split of
ping processing, the coverage step); see benchmarks/suite.py."""

import time

import numpy as np

from benchmarks import problems
from benchmarks._timing import median_time


def linear_das_seconds(array, rng, repeats):
    """Seconds of the yardstick: a plain Numba linear-interpolation delay-and-sum of the
    reference problem (181 beams x 40 elements x 20,000 samples at 5 MHz, float64)."""
    from benchmarks._linear_das import linear_das
    from sonarsim.acoustics.beamforming import plane_wave_delays

    signals = rng.standard_normal((array.n_elements, problems.N_SAMPLES))
    angles = problems.das_angles()
    delays = plane_wave_delays(array.element_x, angles, array.sound_speed) * problems.SAMPLE_RATE
    out = np.zeros((angles.size, signals.shape[1]))
    return median_time(lambda: linear_das(signals, delays, out), repeats=repeats)


def _iq_stages(scatterers, array, rng, config):
    """Seconds of each stage of one mode-"iq" ping: baseband synthesis, the two half-array
    IQ delay-and-sums (the iq pipeline less its synthesis), and detection (the rest of
    ``ping``)."""
    from sonarsim.ping.chain import ping
    from sonarsim.ping.elements import echo_gate, element_baseband_signals, element_half_beams
    from sonarsim.ping.scene import ping_acquisition

    acquisition = ping_acquisition(config, array)
    common = dict(config=config, acquisition=acquisition, rng=rng)

    def seconds(run):
        started = time.perf_counter()
        run()
        return time.perf_counter() - started

    gate = echo_gate(
        scatterers, 0.0, 30.0, config=config, acquisition=acquisition, align=config.decimation
    )
    synthesis = seconds(
        lambda: element_baseband_signals(scatterers, 0.0, 30.0, gate=gate, **common)
    )
    halves = seconds(lambda: element_half_beams(scatterers, 0.0, 30.0, baseband=True, **common))
    whole = seconds(lambda: ping(scatterers, 0.0, 30.0, config=config, array=array, rng=rng))
    return {"synthesis": synthesis, "IQ DAS": halves - synthesis, "detection": whole - halves}


def ping_section(table, array, rng, quick, results):
    """Whole paper pings (the V at 30 m, 37,697 scatterers, 91 beams, 2-35 m gate) per mode
    and detector, against the real-time yardstick (``linear_das_seconds``, same process)."""
    from sonarsim.ping.chain import PingConfig, ping
    from sonarsim.seabed.scatterers import seabed_scatterers

    yardstick = linear_das_seconds(array, rng, 3 if quick else 7)
    table.add(
        "yardstick: linear DAS 181x40x20k",
        "plain Numba, linear interp.",
        yardstick,
        ours=yardstick,
        note="the real-time yardstick of the ping rows' 'vs ours'",
    )
    results["linear_das_s"] = yardstick
    scatterers = seabed_scatterers(
        (-10.5, 10.5), lambda x: 2.5 * np.abs(x), spacing=array.wavelength / 2, rng=rng
    )
    repeats = 1 if quick else 3
    for mode, label in (
        ("signal", "RF: synthesis, DAS, envelope"),
        ("iq", "baseband synthesis, IQ DAS"),
        ("baseband", "eq. 2 in baseband"),
    ):
        for detector in ("peak", "phase"):
            config = PingConfig(mode=mode, detector=detector)
            run = lambda config=config: ping(  # noqa: E731
                scatterers, 0.0, 30.0, config=config, array=array, rng=rng
            )
            run()
            samples = []
            for _ in range(repeats):
                start = time.perf_counter()
                run()
                samples.append(time.perf_counter() - start)
            seconds = float(np.median(samples))
            table.add(
                f"ping, paper V ({mode}, {detector})",
                label,
                seconds,
                ours=yardstick,
                note=f"{1 / seconds:.2f} pings/s; {config.angles.size} beams, 2-35 m gate",
            )
            results[f"ping_{mode}_{detector}_s"] = seconds
    stages = _iq_stages(scatterers, array, rng, PingConfig(mode="iq", detector="phase"))
    results["ping_iq_phase_stages_s"] = stages
    print(
        "  iq/phase ping by stage: "
        + ", ".join(f"{name} {seconds * 1e3:.0f} ms" for name, seconds in stages.items())
    )


def processing_section(table, floor, array, rng, repeats, results):
    """After echo synthesis: RF (DAS + fused envelope/peak) against complex baseband
    (demodulation + phase-corrected DAS + |b| and its maximum), on the same element signals
    of one gated paper ping."""
    from sonarsim.acoustics.acquisition import Acquisition
    from sonarsim.acoustics.baseband import delay_and_sum_iq, demodulate, lowpass_taps
    from sonarsim.acoustics.beamforming import delay_and_sum
    from sonarsim.acoustics.detection import envelope_peaks
    from sonarsim.ping.chain import PingConfig
    from sonarsim.ping.elements import echo_gate, element_signals
    from sonarsim.seabed.scatterers import seabed_scatterers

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
    from sonarsim.coverage import BeamPatternSensor

    sensor = BeamPatternSensor(array, line_height=30.0)
    for n_vehicles, n_points in ((2, 2_001), (64, 200_000)):
        t = measure_case(sensor, array, rng, n_vehicles, n_points, repeats)
        name = f"coverage step N={n_vehicles} M={n_points:,}"
        ours = t["sensor_numba"] + t["step_numba"]
        table.add(name, "ours (sensor + step)", ours)
        table.add(name, "NumPy twin", t["sensor_numpy"] + t["step_numpy"], ours=ours)
        results[f"coverage_{n_vehicles}x{n_points}"] = t
