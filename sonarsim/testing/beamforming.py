"""Naive NumPy twins of the beamforming kernels: Lagrange, polyphase and focused
delay-and-sum, demodulation, IQ delay-and-sum, and the fused envelope/peak kernel;
importable from ``sonarsim.testing`` with the others."""

import numpy as np


def lagrange_weights(fraction, n_taps):
    """Lagrange weights on nodes -n/2+1 .. n/2 at ``fraction``, by the textbook product."""
    nodes = np.arange(n_taps) - (n_taps // 2 - 1)
    weights = np.ones(n_taps)
    for k in range(n_taps):
        for j in range(n_taps):
            if j != k:
                weights[k] *= (fraction - nodes[j]) / (nodes[k] - nodes[j])
    return nodes, weights


def delay_and_sum(signals, delays, weights, n_taps):
    """b[a, n] = sum_l w_l p_l(n + delays[a, l]) with Lagrange interpolation, zero outside."""
    n_elements, n_samples = signals.shape
    out = np.zeros((delays.shape[0], n_samples))
    padded_width = n_samples + 2 * (n_taps + int(np.ceil(np.abs(delays).max())) + 1)
    pad = (padded_width - n_samples) // 2
    for a in range(delays.shape[0]):
        for l in range(n_elements):
            shift = np.floor(delays[a, l])
            nodes, lw = lagrange_weights(delays[a, l] - shift, n_taps)
            padded = np.zeros(padded_width)
            padded[pad : pad + n_samples] = signals[l]
            for node, weight in zip(nodes, lw, strict=True):
                start = pad + int(shift) + node
                out[a] += weights[l] * weight * padded[start : start + n_samples]
    return out


def delay_and_sum_polyphase(signals, delays, weights, n_taps, upsampling):
    """The polyphase DAS: each element's record (zero-padded) interpolated at p / U with
    Lagrange (reference.delay_and_sum of one element), then linear between adjacent phases."""
    n_elements, n_samples = signals.shape
    pad = int(np.ceil(np.abs(delays).max())) + n_taps + 2
    out = np.zeros((delays.shape[0], n_samples))
    for l in range(n_elements):
        padded = np.pad(signals[l], pad)[None, :]
        bank = np.array(
            [
                delay_and_sum(padded, np.array([[p / upsampling]]), np.ones(1), n_taps)[0]
                for p in range(upsampling + 1)
            ]
        )
        n = np.arange(n_samples)
        for a in range(delays.shape[0]):
            whole = np.floor(delays[a, l])
            fine = (delays[a, l] - whole) * upsampling
            phase = min(int(np.floor(fine)), upsampling - 1)
            beta = fine - phase
            index = n + int(whole) + pad
            out[a] += weights[l] * ((1 - beta) * bank[phase, index] + beta * bank[phase + 1, index])
    return out


def delay_and_sum_focused(
    signals, element_x, angles, weights, n_taps, sample_rate, sound_speed, start_time
):
    """Dynamic-focus DAS: sample n of beam a reads element l at n + (|P - x_l| - R) fs / c,
    P at range R = c t_n / 2 along angle a, by Lagrange interpolation (zero outside)."""
    n_elements, n_samples = signals.shape
    n = np.arange(n_samples)
    r = 0.5 * sound_speed * (start_time + n / sample_rate)
    out = np.zeros((len(angles), n_samples))
    nodes = np.arange(n_taps) - (n_taps // 2 - 1)
    for a, angle in enumerate(angles):
        px, pz = r * np.sin(angle), -r * np.cos(angle)
        for l in range(n_elements):
            position = n + (np.hypot(px - element_x[l], pz) - r) / sound_speed * sample_rate
            shift = np.floor(position)
            fraction = position - shift
            for k in range(n_taps):
                weight = np.ones(n_samples)
                for j in range(n_taps):
                    if j != k:
                        weight *= (fraction - nodes[j]) / (nodes[k] - nodes[j])
                index = (shift + nodes[k]).astype(np.int64)
                inside = (index >= 0) & (index < n_samples)
                out[a, inside] += weights[l] * weight[inside] * signals[l, index[inside]]
    return out


def demodulate(signals, taps, decimation, carrier, start_time, sample_rate):
    """Mix with e^{-i omega t}, filter with ``taps`` (centred, zero outside), keep every D-th."""
    t = start_time + np.arange(signals.shape[1]) / sample_rate
    mixed = signals * np.exp(-2j * np.pi * carrier * t)[None, :]
    centre = (len(taps) - 1) // 2
    n_out = -(-mixed.shape[1] // decimation)
    return np.array(
        [
            [np.sum(taps * _window(row, m * decimation - centre, len(taps))) for m in range(n_out)]
            for row in mixed
        ]
    )


def _window(row, first, width):
    out = np.zeros(width, dtype=row.dtype)
    lo, hi = max(first, 0), min(first + width, row.shape[0])
    if hi > lo:
        out[lo - first : hi - first] = row[lo:hi]
    return out


def delay_and_sum_iq(iq, delays, phases, weights, n_taps):
    """b[a, n] = sum_l w_l phases[a, l] q_l(n + delays[a, l]), Lagrange, zero outside."""

    n_elements, n_samples = iq.shape
    out = np.zeros((delays.shape[0], n_samples), dtype=complex)
    for a in range(delays.shape[0]):
        for l in range(n_elements):
            shift = np.floor(delays[a, l])
            nodes, lw = lagrange_weights(delays[a, l] - shift, n_taps)
            for node, weight in zip(nodes, lw, strict=True):
                index = np.arange(n_samples) + int(shift) + node
                inside = (index >= 0) & (index < n_samples)
                out[a, inside] += weights[l] * phases[a, l] * weight * iq[l, index[inside]]
    return out


def delay_and_sum_iq_polyphase(iq, delays, phases, weights, n_taps, upsampling):
    """The polyphase baseband DAS: each element's real and imaginary parts interpolated by the
    RF polyphase twin, times w_l phases[a, l], summed over the elements."""

    out = np.zeros((delays.shape[0], iq.shape[1]), dtype=complex)
    for l in range(iq.shape[0]):
        one = delays[:, l : l + 1]
        real = delay_and_sum_polyphase(iq[l : l + 1].real, one, np.ones(1), n_taps, upsampling)
        imag = delay_and_sum_polyphase(iq[l : l + 1].imag, one, np.ones(1), n_taps, upsampling)
        out += weights[l] * phases[:, l : l + 1] * (real + 1j * imag)
    return out


def envelope_peaks(beams, taps, decimation, carrier, sample_rate, start_time):
    """Full-rate 2 |h * (b e^{-i omega t})| by np.convolve; coarse samples every D-th; the peak
    as the full-rate maximum within D samples of the coarse maximum."""
    n_samples = beams.shape[1]
    t = start_time + np.arange(n_samples) / sample_rate
    mixed = beams * np.exp(-2j * np.pi * carrier * t)[None, :]
    full = np.array([2 * np.abs(np.convolve(row, taps, mode="same")) for row in mixed])
    coarse = full[:, ::decimation]
    best = np.argmax(coarse, axis=1) * decimation
    index = np.empty(beams.shape[0], dtype=np.int64)
    for a, centre in enumerate(best):
        first, last = max(0, centre - decimation), min(n_samples, centre + decimation + 1)
        index[a] = first + np.argmax(full[a, first:last])
    return coarse, index, full[np.arange(beams.shape[0]), index]
