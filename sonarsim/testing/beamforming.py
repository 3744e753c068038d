"""Naive NumPy twins of the beamforming kernels: Lagrange, polyphase and focused
delay-and-sum, demodulation, IQ delay-and-sum, and the fused envelope/peak kernel;
importable from ``sonarsim.testing`` with the others."""

import numpy as np
from numpy.typing import ArrayLike


def lagrange_weights(fraction: float, n_taps: int) -> tuple[np.ndarray, np.ndarray]:
    """Lagrange weights on nodes -n/2+1 .. n/2 at ``fraction``, by the textbook product.

    Parameters
    ----------
    fraction : float
        Where to interpolate, in samples from node 0.
    n_taps : int
        n, the number of nodes.

    Returns
    -------
    nodes : ndarray of int, shape (n_taps,)
        The nodes -n/2+1 .. n/2, samples.
    weights : ndarray, shape (n_taps,)
        The Lagrange weight of each node, dimensionless.
    """
    nodes = np.arange(n_taps) - (n_taps // 2 - 1)
    weights = np.ones(n_taps)
    for k in range(n_taps):
        for j in range(n_taps):
            if j != k:
                weights[k] *= (fraction - nodes[j]) / (nodes[k] - nodes[j])
    return nodes, weights


def delay_and_sum(
    signals: np.ndarray, delays: np.ndarray, weights: np.ndarray, n_taps: int
) -> np.ndarray:
    """b[a, n] = sum_l w_l p_l(n + delays[a, l]) with Lagrange interpolation, zero outside.

    Parameters
    ----------
    signals : ndarray, shape (n_elements, n_samples)
        Element signals p_l, real.
    delays : ndarray, shape (A, n_elements)
        Delay of each element for each beam, samples.
    weights : ndarray, shape (n_elements,)
        Element weights w_l, dimensionless.
    n_taps : int
        Lagrange points of the fractional delays.

    Returns
    -------
    ndarray, shape (A, n_samples)
        The beams b, in the units of the signals.
    """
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


def delay_and_sum_polyphase(
    signals: np.ndarray, delays: np.ndarray, weights: np.ndarray, n_taps: int, upsampling: int
) -> np.ndarray:
    """The polyphase DAS: Lagrange at the phases p / U, then linear between adjacent phases.

    Each element's record (zero-padded) is interpolated at p / U with Lagrange
    (reference.delay_and_sum of one element), then linearly between adjacent phases.

    Parameters
    ----------
    signals : ndarray, shape (n_elements, n_samples)
        Element signals p_l, real.
    delays : ndarray, shape (A, n_elements)
        Delay of each element for each beam, samples.
    weights : ndarray, shape (n_elements,)
        Element weights w_l, dimensionless.
    n_taps : int
        Lagrange points of the phases.
    upsampling : int
        U, phases per sample.

    Returns
    -------
    ndarray, shape (A, n_samples)
        The beams, in the units of the signals.
    """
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
    signals: np.ndarray,
    element_x: np.ndarray,
    angles: ArrayLike,
    weights: np.ndarray,
    n_taps: int,
    sample_rate: float,
    sound_speed: float,
    start_time: float,
) -> np.ndarray:
    """Dynamic-focus DAS: sample n of beam a reads element l at n + (``|P - x_l|`` - R) fs / c.

    P lies at range R = c t_n / 2 along angle a; Lagrange interpolation (zero outside).

    Parameters
    ----------
    signals : ndarray, shape (n_elements, n_samples)
        Element signals p_l, real.
    element_x : ndarray, shape (n_elements,)
        Element positions x_l along the array, m.
    angles : array_like, shape (A,)
        Steering angles, rad.
    weights : ndarray, shape (n_elements,)
        Element weights w_l, dimensionless.
    n_taps : int
        Lagrange points of the fractional delays.
    sample_rate : float
        fs, Hz.
    sound_speed : float
        c, m/s.
    start_time : float
        Time of sample 0, s.

    Returns
    -------
    ndarray, shape (A, n_samples)
        The beams, in the units of the signals.
    """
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


def demodulate(
    signals: np.ndarray,
    taps: np.ndarray,
    decimation: int,
    carrier: float,
    start_time: float,
    sample_rate: float,
) -> np.ndarray:
    """Mix with e^{-i omega t}, filter with ``taps`` (centred, zero outside), keep every D-th.

    Parameters
    ----------
    signals : ndarray, shape (n_signals, n_samples)
        Real RF signals.
    taps : ndarray, shape (n_taps,)
        The low-pass filter's taps.
    decimation : int
        D, samples per output sample.
    carrier : float
        The carrier frequency omega / 2 pi, Hz.
    start_time : float
        Time of sample 0, s.
    sample_rate : float
        Sample rate of the signals, Hz.

    Returns
    -------
    ndarray, shape (n_signals, ceil(n_samples / D))
        Complex baseband, in the units of the signals.
    """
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


def delay_and_sum_iq(
    iq: np.ndarray, delays: np.ndarray, phases: np.ndarray, weights: np.ndarray, n_taps: int
) -> np.ndarray:
    """b[a, n] = sum_l w_l phases[a, l] q_l(n + delays[a, l]), Lagrange, zero outside.

    Parameters
    ----------
    iq : ndarray, shape (n_elements, n_samples)
        Complex baseband element signals q_l.
    delays : ndarray, shape (A, n_elements)
        Delay of each element for each beam, samples.
    phases : ndarray, shape (A, n_elements)
        Complex phase correction of each element for each beam.
    weights : ndarray, shape (n_elements,)
        Element weights w_l, dimensionless.
    n_taps : int
        Lagrange points of the fractional delays.

    Returns
    -------
    ndarray, shape (A, n_samples)
        The complex beams b, in the units of the signals.
    """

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


def delay_and_sum_iq_polyphase(
    iq: np.ndarray,
    delays: np.ndarray,
    phases: np.ndarray,
    weights: np.ndarray,
    n_taps: int,
    upsampling: int,
) -> np.ndarray:
    """The polyphase baseband DAS.

    Each element's real and imaginary parts interpolated by the RF polyphase twin, times
    w_l phases[a, l], summed over the elements.

    Parameters
    ----------
    iq : ndarray, shape (n_elements, n_samples)
        Complex baseband element signals.
    delays : ndarray, shape (A, n_elements)
        Delay of each element for each beam, samples.
    phases : ndarray, shape (A, n_elements)
        Complex phase correction of each element for each beam.
    weights : ndarray, shape (n_elements,)
        Element weights w_l, dimensionless.
    n_taps : int
        Lagrange points of the phases.
    upsampling : int
        U, phases per sample.

    Returns
    -------
    ndarray, shape (A, n_samples)
        The complex beams, in the units of the signals.
    """

    out = np.zeros((delays.shape[0], iq.shape[1]), dtype=complex)
    for l in range(iq.shape[0]):
        one = delays[:, l : l + 1]
        real = delay_and_sum_polyphase(iq[l : l + 1].real, one, np.ones(1), n_taps, upsampling)
        imag = delay_and_sum_polyphase(iq[l : l + 1].imag, one, np.ones(1), n_taps, upsampling)
        out += weights[l] * phases[:, l : l + 1] * (real + 1j * imag)
    return out


def envelope_peaks(
    beams: np.ndarray,
    taps: np.ndarray,
    decimation: int,
    carrier: float,
    sample_rate: float,
    start_time: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Twin of the fused envelope/peak kernel: the envelope and each beam's peak.

    Full-rate ``2 |h * (b e^{-i omega t})|`` by np.convolve; coarse samples every D-th; the
    peak as the full-rate maximum within D samples of the coarse maximum.

    Parameters
    ----------
    beams : ndarray, shape (A, N)
        Real RF beams b.
    taps : ndarray, shape (n_taps,)
        The low-pass filter h.
    decimation : int
        D, full-rate samples per coarse sample.
    carrier : float
        The carrier frequency omega / 2 pi, Hz.
    sample_rate : float
        Sample rate of the beams, Hz.
    start_time : float
        Time of sample 0, s.

    Returns
    -------
    coarse : ndarray, shape (A, ceil(N / D))
        The envelope at every D-th sample, in the units of the beams.
    index : ndarray of int64, shape (A,)
        Full-rate sample of each beam's peak.
    peak : ndarray, shape (A,)
        The full-rate envelope at the peak, in the units of the beams.
    """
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
