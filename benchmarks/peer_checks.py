"""The peers on the same inputs as ours: timings, and whether the outputs agree.

Agreement (equal work): on the four-scatterer record, the beams where the envelope peak has a
local maximum over angle are the scatterers' beams; a peer agrees when its four strongest
such beams are ours and, on each, its peak lies within AGREE_SAMPLES of ours. Ours are also
checked against the geometry: the nearest steering angle, and the arrival time of the echo at
the array centre.
"""

import numpy as np

from benchmarks import problems
from benchmarks.peers.runner import PeerError, run_peer

AGREE_SAMPLES = 5  # 0.75 mm at 5 MHz: a tenth of the 7.5 mm range resolution


def scatterer_beams(value, count=4):
    """Indices of the ``count`` strongest local maxima over angle of the per-beam peaks (a
    plateau counts once, at its first beam: arlpy's whole-sample delays make neighbouring
    beams identical at large angles)."""
    padded = np.concatenate(([-np.inf], value, [-np.inf]))
    rising = padded[1:-1] > padded[:-2]
    not_falling_after = padded[1:-1] >= padded[2:]
    maxima = np.flatnonzero(rising & not_falling_after)
    return np.sort(maxima[np.argsort(value[maxima])[::-1][:count]])


def agreement(ours_index, ours_value, peer_index, peer_value):
    """(agrees, max |peak index difference| on our scatterer beams, our beams, peer beams):
    the peer's scatterer beams within one beam (0.5 deg, a fifth of the -3 dB width) of ours,
    and its peaks on our beams within AGREE_SAMPLES of ours."""
    beams = scatterer_beams(ours_value)
    peer_beams = scatterer_beams(peer_value)
    difference = float(np.max(np.abs(np.asarray(peer_index)[beams] - ours_index[beams])))
    close = bool(np.all(np.abs(peer_beams - beams) <= 1))
    return bool(close and difference <= AGREE_SAMPLES), difference, beams, peer_beams


def geometry_check(ours_index, beams, angles):
    """Our scatterer beams against the scene: nearest steering angle and arrival sample."""
    expected_beams = np.sort(
        [int(np.argmin(np.abs(angles - np.radians(a)))) for a in problems.AGREEMENT_ANGLES_DEG]
    )
    order = np.argsort(problems.AGREEMENT_ANGLES_DEG)
    arrival = (
        2 * problems.AGREEMENT_RANGES[order] / problems.SOUND_SPEED - problems.record_start()
    ) * problems.SAMPLE_RATE
    return {
        "beams_match": bool(np.array_equal(beams, expected_beams)),
        "max_arrival_error_samples": float(np.max(np.abs(ours_index[beams] - arrival))),
    }


def das_peers(signals, array, ours, peer_root, repeats, log):
    """acoular's BeamformerTime and arlpy's delay_and_sum on the agreement record."""
    inputs = dict(
        signals=signals,
        sample_rate=problems.SAMPLE_RATE,
        sound_speed=problems.SOUND_SPEED,
        element_x=array.element_x,
        angles=problems.das_angles(),
        focus_range=float(np.mean(problems.AGREEMENT_RANGES)),
        repeats=repeats,
    )
    results = {}
    for name, script in (("acoular", "acoular_das.py"), ("arlpy", "arlpy_das.py")):
        try:
            out = run_peer(name, script, inputs, peer_root, log=log)
        except PeerError as error:
            log(f"peer {name} skipped: {error}")
            results[name] = {"error": str(error)}
            continue
        agrees, difference, beams, peer_beams = agreement(
            ours["index"], ours["value"], out["index"], out["value"]
        )
        results[name] = {
            "version": str(out["version"]),
            "seconds": float(out["seconds"]),
            "agrees": agrees,
            "max_peak_difference_samples": difference,
            "beams": beams.tolist(),
            "peer_beams": peer_beams.tolist(),
        }
    return results


def pymust_peer(array, ours_das, ours_synthesis, peer_root, repeats, log):
    """PyMUST's simus (echoes of the four scatterers, then of 100 random ones) and dasmtx (a
    reduced pixel grid: 181 rays x 2,000 ranges), with ours on the same inputs.

    ours_das(signals) -> beams (A, N); ours_synthesis(x, z, n_samples) -> seconds."""
    angle = np.radians(problems.AGREEMENT_ANGLES_DEG)
    x = problems.AGREEMENT_RANGES * np.sin(angle)
    depth = problems.AGREEMENT_RANGES * np.cos(angle)
    # the two central elements transmit (pymust_param.py): the echo returns at 2 r / c, as
    # from our point source at the centre. The beamformed window is our record's (18.5-21.5 m).
    first = round(problems.record_start() * problems.SAMPLE_RATE)
    pixel_ranges = problems.RANGE_START + np.arange(2000) * 1.5e-3
    inputs = dict(
        scatter_x=x,
        scatter_z=depth,
        sample_rate=problems.SAMPLE_RATE,
        sound_speed=problems.SOUND_SPEED,
        carrier=array.frequency,
        element_x=array.element_x,
        angles=problems.das_angles(),
        pixel_ranges=pixel_ranges,
        first_sample=first,
        n_samples=problems.N_SAMPLES,
        repeats=repeats,
    )
    try:
        out = run_peer("pymust", "pymust_bench.py", inputs, peer_root, log=log)
    except PeerError as error:
        log(f"peer pymust skipped: {error}")
        return {"error": str(error)}
    from sonarsim.acoustics.detection import envelope_peaks

    beams = ours_das(np.ascontiguousarray(out["rf"].T))
    _, index, value = envelope_peaks(
        beams,
        sample_rate=problems.SAMPLE_RATE,
        carrier=array.frequency,
        start_time=first / problems.SAMPLE_RATE,
    )
    angles = problems.das_angles()
    t = (first + index) / problems.SAMPLE_RATE
    ours_range = 0.5 * problems.SOUND_SPEED * t
    beams_ours = scatterer_beams(value)
    peer_range = pixel_ranges[out["index"]]
    difference = float(np.max(np.abs(peer_range[beams_ours] - ours_range[beams_ours])))
    truth = np.sort(problems.AGREEMENT_RANGES[np.argsort(problems.AGREEMENT_ANGLES_DEG)])
    result = {
        "version": str(out["version"]),
        "simus_4_scatterers_s": float(out["simus_seconds"]),
        "dasmtx_build_s": float(out["dasmtx_seconds"]),
        "dasmtx_apply_s": float(out["apply_seconds"]),
        "dasmtx_pixels": int(angles.size * pixel_ranges.size),
        "dasmtx_nonzeros": int(out["nnz"]),
        "max_range_difference_m": difference,
        "ours_range_error_m": float(np.max(np.abs(np.sort(ours_range[beams_ours]) - truth))),
        "agrees": bool(difference <= 1.5e-3),
    }
    # echo synthesis at equal size: 100 random scatterers, 40 elements, simus' record length
    rng = np.random.default_rng(5)
    count = 100
    sx, sz, _ = problems.random_scatterers(count, rng)
    try:
        timing = run_peer(
            "pymust",
            "pymust_simus.py",
            dict(
                scatter_x=sx,
                scatter_z=-sz,
                sample_rate=problems.SAMPLE_RATE,
                sound_speed=problems.SOUND_SPEED,
                carrier=array.frequency,
                element_x=array.element_x,
                repeats=1,
            ),
            peer_root,
            log=log,
        )
    except PeerError as error:
        log(f"peer pymust simus timing skipped: {error}")
        return result
    n_samples = int(timing["n_samples"])
    result.update(
        simus_scatterers=count,
        simus_samples=n_samples,
        simus_s=float(timing["seconds"]),
        ours_synthesis_same_size_s=ours_synthesis(sx, sz, n_samples),
    )
    return result
