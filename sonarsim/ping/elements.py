"""The element-level ping pipelines, modes "signal" and "iq" (see sonarsim.ping.modes).

Echo synthesis on every element -> time-varying gain and noise -> delay-and-sum of each half
array: at RF in mode "signal"; in mode "iq" the element signals are synthesised directly in
complex baseband at sample_rate / D (``synthesize_echoes_baseband``: no RF samples, no
demodulation) and beamformed by the IQ delay-and-sum. Both are range-gated by default: only
the samples where echoes can arrive are synthesised and processed (``echo_gate``); the beams
are zero elsewhere.
"""

import math

import numpy as np

from sonarsim.acoustics.baseband import delay_and_sum_iq
from sonarsim.acoustics.beamforming import delay_and_sum
from sonarsim.acoustics.detection import (
    Triplets,
    echo_above_noise,
    envelope_decimation,
    envelope_peaks,
)
from sonarsim.acoustics.echoes import synthesize_echoes, synthesize_echoes_baseband
from sonarsim.ping import buffers
from sonarsim.ping.scene import echo_arrivals

GATE_MARGIN = 256
"""RF samples kept beyond the span where echoes can arrive: more than the largest steering
delay across the array (69 samples at +-45 deg), the interpolation taps and the envelope
filter's half length, so the gated beams equal the ungated ones inside the gate."""


def echo_gate(scatterers, vehicle_x, vehicle_z, *, config, acquisition, align=1):
    """(first, count): the RF samples of the range gate where echoes can arrive.

    Conservative bounds from the geometry (``ping.scene.echo_arrivals``); GATE_MARGIN
    samples are added on both sides and ``first`` is rounded down to a multiple of ``align``
    (so decimated samples stay on the ungated grid). Without range gating, or when no echo
    can reach the gate, the whole gate."""
    start, n = config.window(acquisition)
    n_rf = n * config.rf_per_sample
    x, z, _ = scatterers
    if not config.range_gating or x.size == 0:
        return 0, n_rf
    earliest, latest = echo_arrivals(scatterers, vehicle_x, vehicle_z, acquisition)
    first = math.floor((earliest.min() - start) * config.sample_rate) - GATE_MARGIN
    last = math.ceil((latest.max() - start) * config.sample_rate) + GATE_MARGIN
    first = max(0, first // align * align)
    last = min(n_rf, last)
    if last <= first:
        return 0, n_rf
    return first, last - first


def element_signals(scatterers, vehicle_x, vehicle_z, *, config, acquisition, rng, gate=None):
    """Element signals (Ns, count) of one ping over ``gate`` = (first, count) RF samples of
    the range gate (None: all of it), after TVG and noise."""
    x, z, reflectivity = scatterers
    start, n = config.window(acquisition)
    if gate is None:
        gate = (0, n * config.rf_per_sample)
    return synthesize_echoes(
        x,
        z,
        reflectivity,
        vehicle_x=vehicle_x,
        vehicle_z=vehicle_z,
        acquisition=acquisition,
        sample_rate=config.sample_rate,
        start_time=start + gate[0] / config.sample_rate,
        n_samples=gate[1],
        tvg=True,
        noise_level=config.noise_level,
        rng=rng,
    )


def element_baseband_signals(scatterers, vehicle_x, vehicle_z, *, config, acquisition, rng, gate):
    """Complex baseband element signals (Ns, ceil(count / D)) of mode "iq" over the RF
    samples ``gate`` = (first, count) of the range gate (first a multiple of D), synthesised
    directly at ``config.rate`` = sample_rate / D, after TVG and noise (noise of the RF
    sensor at ``sample_rate``, in band)."""
    x, z, reflectivity = scatterers
    start, _ = config.window(acquisition)
    decimation = config.decimation
    first = gate[0] // decimation
    return synthesize_echoes_baseband(
        x,
        z,
        reflectivity,
        vehicle_x=vehicle_x,
        vehicle_z=vehicle_z,
        acquisition=acquisition,
        sample_rate=config.rate,
        start_time=start + first / config.rate,
        n_samples=-(-gate[1] // decimation),
        rf_sample_rate=config.sample_rate,
        tvg=True,
        noise_level=config.noise_level,
        rng=rng,
    )


def peak_ping(scatterers, vehicle_x, vehicle_z, *, config, acquisition, rng):
    """The paper's chain with the peak detector: one full-array delay-and-sum, then the fused
    envelope/peak kernel (no Hilbert transform, no half-array beams); range-gated.

    Returns (triplets, envelopes (A, n / D), start time s, envelope rate Hz)."""
    decimation = envelope_decimation(config.sample_rate, acquisition.frequency)
    gate = echo_gate(
        scatterers, vehicle_x, vehicle_z, config=config, acquisition=acquisition, align=decimation
    )
    signals = element_signals(
        scatterers, vehicle_x, vehicle_z, config=config, acquisition=acquisition, rng=rng,
        gate=gate,
    )  # fmt: skip
    start, n = config.window(acquisition)
    beams = delay_and_sum(
        signals, sample_rate=config.sample_rate, array=acquisition, angles=config.angles,
        n_taps=config.n_taps,
        out=buffers.zeroed("peak beams", (config.angles.size, signals.shape[1])),
    )  # fmt: skip
    gated, index, strength = envelope_peaks(
        beams,
        sample_rate=config.sample_rate,
        carrier=acquisition.frequency,
        start_time=start + gate[0] / config.sample_rate,
        decimation=decimation,
    )
    envelopes = np.zeros((beams.shape[0], -(-n // decimation)))
    offset = gate[0] // decimation
    envelopes[:, offset : offset + gated.shape[1]] = gated[:, : envelopes.shape[1] - offset]
    valid = strength > 0
    if config.noise_level > 0:
        valid &= echo_above_noise(strength, gated, samples=gated.shape[1] * decimation)
    t_star = start + (gate[0] + index) / config.sample_rate
    triplets = Triplets(
        angle=config.angles,
        range=0.5 * acquisition.sound_speed * t_star,
        strength=strength,
        valid=valid,
    )
    return triplets, envelopes, start, config.sample_rate / decimation


def element_half_beams(scatterers, vehicle_x, vehicle_z, *, config, acquisition, rng, baseband):
    """Left and right half-array beams over the samples the echoes reach, and where they begin
    in the window: (left, right, offset), each (A, m) from window sample ``offset`` on (zero
    elsewhere in the window): real RF beams, or (``baseband``, mode "iq") complex baseband
    beams at ``config.rate``. The RF beams are this thread's workspace buffers, valid until
    its next ping: the callers demodulate or copy them."""
    start, n = config.window(acquisition)
    # decimated samples stay on the window's grid: that of the baseband synthesis ("iq"), or
    # of the demodulation of the RF beams (imaging._complex_halves)
    if baseband:
        align = config.rf_per_sample
    else:
        align = envelope_decimation(config.sample_rate, acquisition.frequency)
    gate = echo_gate(
        scatterers, vehicle_x, vehicle_z, config=config, acquisition=acquisition, align=align
    )
    half = acquisition.n_elements // 2
    parts = (slice(0, half), slice(half, acquisition.n_elements))
    if baseband:
        iq = element_baseband_signals(
            scatterers, vehicle_x, vehicle_z, config=config, acquisition=acquisition, rng=rng,
            gate=gate,
        )  # fmt: skip
        beams = (
            delay_and_sum_iq(
                iq[part],
                sample_rate=config.rate,
                array=acquisition.subarray(part),
                angles=config.angles,
            )
            for part in parts
        )
        return _gated_pair(beams, gate[0] // config.decimation, n)
    signals = element_signals(
        scatterers, vehicle_x, vehicle_z, config=config, acquisition=acquisition, rng=rng,
        gate=gate,
    )  # fmt: skip
    beams = (
        delay_and_sum(
            signals[part],
            sample_rate=config.sample_rate,
            array=acquisition.subarray(part),
            angles=config.angles,
            n_taps=config.n_taps,
            out=buffers.zeroed(name, (config.angles.size, signals.shape[1])),
        )  # fmt: skip
        for part, name in zip(parts, ("left RF beams", "right RF beams"), strict=True)
    )
    return _gated_pair(beams, gate[0], n)


def _gated_pair(beams, offset, length):
    """(left, right, offset) of two gated beam arrays that begin at window sample ``offset``,
    cut at the window's end (``length`` samples)."""
    left, right = (b[:, : length - offset] for b in beams)
    return left, right, offset
