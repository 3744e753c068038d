"""The benchmark suite's peer section: acoular, arlpy and PyMUST, each in its own venv and
process, on the suite's problems; see benchmarks/suite.py."""

import numpy as np

from benchmarks import problems
from benchmarks._timing import median_time


def peer_section(table, array, signals, beams, peer_root, repeats, results):
    from benchmarks import peer_checks
    from sonarsim.acoustics.beamforming import delay_and_sum
    from sonarsim.acoustics.detection import envelope_peaks
    from sonarsim.acoustics.echoes import synthesize_echoes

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
