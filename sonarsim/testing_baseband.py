"""Naive NumPy twins of the baseband kernels (demodulation, IQ delay-and-sum) and of the
fused envelope/peak kernel; importable from ``sonarsim.testing`` with the others."""

import numpy as np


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
    from .testing import lagrange_weights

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
    from .testing import delay_and_sum_polyphase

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
