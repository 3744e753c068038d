"""Naive NumPy twins of sonarsim's kernels, written from the equations, not from the kernels.

Importable from ``sonarsim.testing`` (as ``numpy.testing``): the tests compare every kernel with
its twin on fresh random inputs, and the benchmarks time the twins beside the kernels. They are
slow on purpose (loops and whole-array NumPy, no tricks). dyncov's twins are in dyncov.testing.
"""

from typing import Any

import numpy as np
from numpy.typing import ArrayLike
from scipy.ndimage import uniform_filter1d

from sonarsim.acoustics.detection_timing import (
    ECHO_FLOOR,
    PHASE_LIMIT,
    QUADRATIC_MIN_SAMPLES,
    REFINEMENTS,
)


def array_factor(psi: ArrayLike, n_elements: int) -> tuple[np.ndarray, np.ndarray]:
    """sin(n psi)/sin(psi) as the element sum: sum_l cos((n - 1 - 2l) psi), and d/dpsi.

    No 0/0 anywhere: this is the form the closed expression of eq. 3 comes from.

    Parameters
    ----------
    psi : array_like
        Half the phase difference between adjacent elements, rad.
    n_elements : int
        n, the number of elements.

    Returns
    -------
    value : ndarray
        The array factor, the shape of ``psi``, dimensionless.
    derivative : ndarray
        Its derivative d/dpsi, the shape of ``psi``, 1/rad.
    """
    psi = np.asarray(psi, dtype=np.float64)
    orders = (n_elements - 1 - 2 * np.arange(n_elements)).astype(np.float64)
    phase = psi[..., None] * orders
    return np.cos(phase).sum(axis=-1), -(orders * np.sin(phase)).sum(axis=-1)


def beam_pattern(
    beta: ArrayLike,
    theta: float,
    *,
    n_elements: int,
    spacing: float,
    frequency: float,
    sound_speed: float,
) -> tuple[np.ndarray, np.ndarray]:
    """BP(beta) and dBP/dbeta of eq. 3 from the element sum.

    Parameters
    ----------
    beta : array_like
        Arrival angles, rad.
    theta : float
        The steering angle, rad.
    n_elements : int
        Elements of the array.
    spacing : float
        Element pitch d, m.
    frequency : float
        f, Hz.
    sound_speed : float
        c, m/s.

    Returns
    -------
    value : ndarray
        BP(beta), the shape of ``beta``, dimensionless.
    derivative : ndarray
        dBP/dbeta, the shape of ``beta``, 1/rad.
    """
    half_phase = np.pi * frequency * spacing / sound_speed
    psi = half_phase * (np.sin(beta) - np.sin(theta))
    value, dpsi = array_factor(psi, n_elements)
    return value, dpsi * half_phase * np.cos(beta)


def beam_coverage_rate(
    vehicle_x: np.ndarray,
    vehicle_z: np.ndarray,
    point_x: np.ndarray,
    point_z: np.ndarray,
    sin_theta: float,
    half_phase: float,
    n_elements: int,
) -> tuple[np.ndarray, np.ndarray]:
    """S_ij = BP^2(beta_ij), beta_ij = arctan((x_j - x_i)/(z_i - z_j)), and dS_ij/dx_i.

    Parameters
    ----------
    vehicle_x : ndarray, shape (n_vehicles,)
        x of the vehicles, m.
    vehicle_z : ndarray, shape (n_vehicles,)
        z of the vehicles, m.
    point_x : ndarray, shape (n_points,)
        x of the points, m.
    point_z : ndarray, shape (n_points,)
        z of the points, m, below the vehicles.
    sin_theta : float
        sin of the steering angle theta.
    half_phase : float
        pi f d / c, rad.
    n_elements : int
        Elements of the array.

    Returns
    -------
    rate : ndarray, shape (n_vehicles, n_points)
        S_ij, 1/s.
    gradient : ndarray, shape (n_vehicles, n_points)
        dS_ij/dx_i, 1/s/m.
    """
    dx = point_x[None, :] - vehicle_x[:, None]
    dz = vehicle_z[:, None] - point_z[None, :]
    beta = np.arctan2(dx, dz)
    psi = half_phase * (np.sin(beta) - sin_theta)
    value, dvalue_dpsi = array_factor(psi, n_elements)
    dbeta_dx = -dz / (dx**2 + dz**2)
    return value**2, 2 * value * dvalue_dpsi * half_phase * np.cos(beta) * dbeta_dx


def beam_coverage_rate_closed_form(
    vehicle_x: np.ndarray,
    vehicle_z: np.ndarray,
    point_x: np.ndarray,
    point_z: np.ndarray,
    sin_theta: float,
    half_phase: float,
    n_elements: int,
) -> tuple[np.ndarray, np.ndarray]:
    """The same S_ij and dS_ij/dx_i from eq. 3's closed form, vectorised NumPy.

    The fair baseline for speed: the element sum (``beam_coverage_rate``) does Ns times more
    work.

    Parameters
    ----------
    vehicle_x : ndarray, shape (n_vehicles,)
        x of the vehicles, m.
    vehicle_z : ndarray, shape (n_vehicles,)
        z of the vehicles, m.
    point_x : ndarray, shape (n_points,)
        x of the points, m.
    point_z : ndarray, shape (n_points,)
        z of the points, m, below the vehicles.
    sin_theta : float
        sin of the steering angle theta.
    half_phase : float
        pi f d / c, rad.
    n_elements : int
        Elements of the array.

    Returns
    -------
    rate : ndarray, shape (n_vehicles, n_points)
        S_ij, 1/s.
    gradient : ndarray, shape (n_vehicles, n_points)
        dS_ij/dx_i, 1/s/m.
    """
    dx = point_x[None, :] - vehicle_x[:, None]
    dz = vehicle_z[:, None] - point_z[None, :]
    r2 = dx * dx + dz * dz
    r = np.sqrt(r2)
    psi = half_phase * (dx / r - sin_theta)
    s, c = np.sin(psi), np.cos(psi)
    sn, cn = np.sin(n_elements * psi), np.cos(n_elements * psi)
    axis = np.abs(s) < 1e-12
    s = np.where(axis, 1.0, s)
    value = np.where(axis, n_elements, sn / s)
    dvalue = np.where(axis, 0.0, (n_elements * cn * s - sn * c) / (s * s))
    dpsi_dx = -half_phase * (dz / r) * dz / r2
    return value * value, 2.0 * value * dvalue * dpsi_dx


def analytic_echoes(
    element_x: np.ndarray,
    element_z: float,
    source_x: float,
    source_z: float,
    scatterer_x: np.ndarray,
    scatterer_z: np.ndarray,
    reflectivity: np.ndarray,
    sound_speed: float,
    absorption_db_per_m: float,
    frequency: float,
    sigma: float,
    half_span: float,
    start_time: float,
    sample_rate: float,
    n_samples: int,
) -> np.ndarray:
    """sum_m a_m C_m s~(t - tau_m) on every element, by direct evaluation of the analytic pulse.

    s~(u) = exp(-u^2 / 2 sigma^2 + i 2 pi f0 u) (zero beyond +-half_span) at every sample.

    Parameters
    ----------
    element_x : ndarray, shape (n_elements,)
        x of the receiving elements, m.
    element_z : float
        z of the receiving elements, m.
    source_x : float
        x of the transmitter, m.
    source_z : float
        z of the transmitter, m.
    scatterer_x : ndarray, shape (M,)
        x of the scatterers, m.
    scatterer_z : ndarray, shape (M,)
        z of the scatterers, m.
    reflectivity : ndarray, shape (M,)
        Complex reflectivities C_m.
    sound_speed : float
        c, m/s.
    absorption_db_per_m : float
        Absorption, dB/m.
    frequency : float
        The carrier f0, Hz.
    sigma : float
        The pulse envelope's sigma, s.
    half_span : float
        The pulse is zero beyond +-half_span, s.
    start_time : float
        Time of sample 0, s.
    sample_rate : float
        Hz.
    n_samples : int
        Samples per element.

    Returns
    -------
    ndarray, shape (n_elements, n_samples)
        The analytic element signals, complex.
    """
    t = start_time + np.arange(n_samples) / sample_rate
    out = np.zeros((element_x.shape[0], n_samples), dtype=complex)
    r_tx = np.hypot(scatterer_x - source_x, scatterer_z - source_z)
    for l, ex in enumerate(element_x):
        r_rx = np.hypot(scatterer_x - ex, scatterer_z - element_z)
        tau = (r_tx + r_rx) / sound_speed
        amplitude = 10 ** (-absorption_db_per_m * (r_tx + r_rx) / 20) / (r_tx * r_rx)
        u = t[None, :] - tau[:, None]
        pulse = np.exp(-0.5 * (u / sigma) ** 2 + 2j * np.pi * frequency * u)
        pulse = np.where(np.abs(u) <= half_span, pulse, 0.0)
        out[l] = ((amplitude * reflectivity)[:, None] * pulse).sum(axis=0)
    return out


def synthesize(*args: Any, **kwargs: Any) -> np.ndarray:
    """Element signals at RF: the real part of ``analytic_echoes`` (same arguments).

    ``*args`` and ``**kwargs`` are passed to ``analytic_echoes`` as they are.

    Returns
    -------
    ndarray, shape (n_elements, n_samples)
        The element signals at RF, real.
    """
    return analytic_echoes(*args, **kwargs).real


def synthesize_baseband(
    element_x: np.ndarray,
    element_z: float,
    source_x: float,
    source_z: float,
    scatterer_x: np.ndarray,
    scatterer_z: np.ndarray,
    reflectivity: np.ndarray,
    sound_speed: float,
    absorption_db_per_m: float,
    frequency: float,
    sigma: float,
    half_span: float,
    start_time: float,
    sample_rate: float,
    n_samples: int,
) -> np.ndarray:
    """Complex-baseband element signals: ``analytic_echoes`` demodulated at the carrier.

    Times e^{-i omega t}: a C e^{-i omega tau} g(t - tau).

    Parameters
    ----------
    element_x : ndarray, shape (n_elements,)
        x of the receiving elements, m.
    element_z : float
        z of the receiving elements, m.
    source_x : float
        x of the transmitter, m.
    source_z : float
        z of the transmitter, m.
    scatterer_x : ndarray, shape (M,)
        x of the scatterers, m.
    scatterer_z : ndarray, shape (M,)
        z of the scatterers, m.
    reflectivity : ndarray, shape (M,)
        Complex reflectivities C_m.
    sound_speed : float
        c, m/s.
    absorption_db_per_m : float
        Absorption, dB/m.
    frequency : float
        The carrier f0, Hz.
    sigma : float
        The pulse envelope's sigma, s.
    half_span : float
        The pulse is zero beyond +-half_span, s.
    start_time : float
        Time of sample 0, s.
    sample_rate : float
        Hz.
    n_samples : int
        Samples per element.

    Returns
    -------
    ndarray, shape (n_elements, n_samples)
        The complex-baseband element signals.
    """
    echoes = analytic_echoes(
        element_x, element_z, source_x, source_z, scatterer_x, scatterer_z, reflectivity,
        sound_speed, absorption_db_per_m, frequency, sigma, half_span, start_time,
        sample_rate, n_samples,
    )  # fmt: skip
    t = start_time + np.arange(n_samples) / sample_rate
    return echoes * np.exp(-2j * np.pi * frequency * t)[None, :]


def synthesize_windowed(
    element_x: np.ndarray,
    element_z: float,
    source_x: float,
    source_z: float,
    scatterer_x: np.ndarray,
    scatterer_z: np.ndarray,
    reflectivity: np.ndarray,
    sound_speed: float,
    absorption_db_per_m: float,
    frequency: float,
    sigma: float,
    half_span: float,
    start_time: float,
    sample_rate: float,
    n_samples: int,
) -> np.ndarray:
    """The same element signals, NumPy-vectorised over each scatterer's pulse window only.

    By np.add.at: the fair NumPy baseline for speed.

    Parameters
    ----------
    element_x : ndarray, shape (n_elements,)
        x of the receiving elements, m.
    element_z : float
        z of the receiving elements, m.
    source_x : float
        x of the transmitter, m.
    source_z : float
        z of the transmitter, m.
    scatterer_x : ndarray, shape (M,)
        x of the scatterers, m.
    scatterer_z : ndarray, shape (M,)
        z of the scatterers, m.
    reflectivity : ndarray, shape (M,)
        Complex reflectivities C_m.
    sound_speed : float
        c, m/s.
    absorption_db_per_m : float
        Absorption, dB/m.
    frequency : float
        The carrier f0, Hz.
    sigma : float
        The pulse envelope's sigma, s.
    half_span : float
        The pulse is zero beyond +-half_span, s.
    start_time : float
        Time of sample 0, s.
    sample_rate : float
        Hz.
    n_samples : int
        Samples per element.

    Returns
    -------
    ndarray, shape (n_elements, n_samples)
        The element signals at RF, real.
    """
    out = np.zeros((element_x.shape[0], n_samples))
    width = int(np.ceil(2 * half_span * sample_rate)) + 2
    offsets = np.arange(width)
    r_tx = np.hypot(scatterer_x - source_x, scatterer_z - source_z)
    for l, ex in enumerate(element_x):
        r_rx = np.hypot(scatterer_x - ex, scatterer_z - element_z)
        tau = (r_tx + r_rx) / sound_speed
        amplitude = 10 ** (-absorption_db_per_m * (r_tx + r_rx) / 20) / (r_tx * r_rx)
        first = np.ceil((tau - half_span - start_time) * sample_rate).astype(np.int64)
        index = first[:, None] + offsets[None, :]
        u = start_time + index / sample_rate - tau[:, None]
        pulse = np.exp(-0.5 * (u / sigma) ** 2 + 2j * np.pi * frequency * u)
        keep = (np.abs(u) <= half_span) & (index >= 0) & (index < n_samples)
        values = np.real((amplitude * reflectivity)[:, None] * pulse)
        np.add.at(out[l], index[keep], values[keep])
    return out


def eq2_beams(
    source_x: float,
    source_z: float,
    scatterer_x: np.ndarray,
    scatterer_z: np.ndarray,
    reflectivity: np.ndarray,
    angles: ArrayLike,
    *,
    n_elements: int,
    spacing: float,
    frequency: float,
    sound_speed: float,
    centre_offset: float,
    absorption_db_per_m: float,
    sigma: float,
    half_span: float,
    start_time: float,
    sample_rate: float,
    n_samples: int,
    baseband: bool = False,
) -> np.ndarray:
    """Paper eq. 2 by direct evaluation.

    RF beams Re{sum_m A_m C_m AF e^{i 2 psi off} s~(t - tau_m)}, or their complex baseband
    (the analytic pulse times e^{-i omega t}).

    Parameters
    ----------
    source_x : float
        x of the array centre, m.
    source_z : float
        z of the array centre, m.
    scatterer_x : ndarray, shape (M,)
        x of the scatterers, m.
    scatterer_z : ndarray, shape (M,)
        z of the scatterers, m.
    reflectivity : ndarray, shape (M,)
        Complex reflectivities C_m.
    angles : array_like, shape (A,)
        Steering angles, rad.
    n_elements : int
        Elements of the (sub-)array.
    spacing : float
        Element pitch d, m.
    frequency : float
        The carrier f0, Hz.
    sound_speed : float
        c, m/s.
    centre_offset : float
        off, the (sub-)array's centre from the array centre, in element pitches.
    absorption_db_per_m : float
        Absorption, dB/m.
    sigma : float
        The pulse envelope's sigma, s.
    half_span : float
        The pulse is zero beyond +-half_span, s.
    start_time : float
        Time of sample 0, s.
    sample_rate : float
        Hz.
    n_samples : int
        Samples per beam.
    baseband : bool
        True: complex baseband; False (the default): real RF.

    Returns
    -------
    ndarray, shape (A, n_samples)
        The beams, real RF or complex baseband.
    """
    t = start_time + np.arange(n_samples) / sample_rate
    dx, dz = scatterer_x - source_x, scatterer_z - source_z
    r = np.hypot(dx, dz)
    tau = 2 * r / sound_speed
    omega = 2 * np.pi * frequency
    out = np.zeros((len(angles), n_samples), dtype=complex if baseband else float)
    for a, angle in enumerate(angles):
        psi = np.pi * frequency * spacing / sound_speed * (dx / r - np.sin(angle))
        pattern = array_factor(psi, n_elements)[0]
        weight = (
            reflectivity
            * pattern
            * np.exp(2j * psi * centre_offset)
            * 10 ** (-absorption_db_per_m * 2 * r / 20)
            / r**2
        )
        u = t[None, :] - tau[:, None]
        envelope = np.where(np.abs(u) <= half_span, np.exp(-0.5 * (u / sigma) ** 2), 0.0)
        if baseband:
            out[a] = (weight[:, None] * envelope * np.exp(-1j * omega * tau)[:, None]).sum(0)
        else:
            out[a] = np.real(weight[:, None] * envelope * np.exp(1j * omega * u)).sum(0)
    return out


def zero_crossing_indices(
    halves: tuple[np.ndarray, np.ndarray],
    envelopes: np.ndarray,
    peaks: np.ndarray,
    smoothing: int,
    max_gap: int,
) -> tuple[np.ndarray, np.ndarray]:
    """Twin of sonarsim.acoustics.detection_timing.zero_crossing_indices.

    The smoothed phase over every sample (scipy's moving mean), then the span, fit and
    refusals of ``zero_crossing_index``.

    Parameters
    ----------
    halves : tuple of ndarray
        (left, right) complex half beams, shape (A, N) each.
    envelopes : ndarray, shape (A, N)
        The beams' envelopes.
    peaks : ndarray of int, shape (A,)
        Sample of each beam's envelope peak.
    smoothing : int
        Samples of the moving mean of the cross product (1: none).
    max_gap : int
        Samples below ECHO_FLOOR bridged inside an echo (see ``zero_crossing_index``).

    Returns
    -------
    index : ndarray, shape (A,)
        Where each beam's phase crosses zero, samples (NaN: no valid crossing).
    residual : ndarray, shape (A,)
        RMS residual of each beam's fit, rad (NaN where no line was fitted).
    """

    cross = halves[1] * np.conj(halves[0])
    if smoothing > 1:
        cross = uniform_filter1d(cross.real, smoothing, axis=-1) + 1j * uniform_filter1d(
            cross.imag, smoothing, axis=-1
        )
    phase = np.angle(cross)
    index = np.full(envelopes.shape[0], np.nan)
    residual = np.full(envelopes.shape[0], np.nan)
    for a, peak in enumerate(peaks):
        if envelopes[a, peak] > 0:
            index[a], residual[a] = zero_crossing_index(
                phase[a], envelopes[a], peak, max_gap, smoothing
            )
    return index, residual


def zero_crossing_index(
    phase: np.ndarray, row: np.ndarray, peak: int, max_gap: int = 1, smoothing: int = 1
) -> tuple[float, float]:
    """(index where the split-aperture phase crosses zero, RMS residual of the fit, rad).

    Over the whole record ``phase``, ``row`` (envelope) of one beam.

    The span is the echo's main lobe: the samples around the envelope peak up to the first
    sample whose phase is outside the beam's main lobe (``abs(phase) >= PHASE_LIMIT``) while the
    envelope is at least ECHO_FLOOR of the peak, or up to the first run of more than
    ``max_gap`` samples (about one pulse) below ECHO_FLOOR: a speckle fade inside an oblique
    echo is bridged, silence is not, so isolated samples away from the echo never join the fit.
    Over the span the phase of the samples above ECHO_FLOOR, each placed at its moving
    mean's centre, is fitted by a parabola (a line below QUADRATIC_MIN_SAMPLES samples)
    weighted by envelope^2; its zero nearest the line's is refined REFINEMENTS times by a
    parabola weighted by the envelope over the window centred on it that the span allows, and
    t* is the last zero. The index is NaN (the triplet is invalid) where the peak itself is
    outside the main lobe, fewer than 3 samples are fitted, the zero falls outside the span;
    the residual (of the first fit) is NaN where nothing was fitted. (The residual is reported, not
    used to refuse: on flat, sloping and sine seabeds soundings with residuals of 0.3-0.8 rad
    are as good as the rest, 3-20 mm; only at the V's apex do they go with biased ones, and
    the gridding (``Profile.nodes``) handles that.)

    Parameters
    ----------
    phase : ndarray, shape (N,)
        The split-aperture phase of the beam, rad.
    row : ndarray, shape (N,)
        The beam's envelope.
    peak : int
        Sample of the envelope peak.
    max_gap : int
        Samples below ECHO_FLOOR bridged inside an echo (about one pulse). Default 1.
    smoothing : int
        Samples of the moving mean ``phase`` was taken over (it places each). Default 1.

    Returns
    -------
    index : float
        Where the phase crosses zero, samples (NaN: the triplet is invalid).
    residual : float
        RMS residual of the fit, rad (NaN where no line was fitted).
    """
    faint = row < ECHO_FLOOR * row[peak]
    wild = ~faint & (np.abs(phase) >= PHASE_LIMIT)
    if wild[peak] or faint[peak]:
        return np.nan, np.nan
    ends = wild.copy()
    edges = np.flatnonzero(np.diff(np.concatenate(([0], faint.astype(np.int8), [0]))))
    for start, stop in zip(edges[0::2], edges[1::2], strict=True):  # runs of faint samples
        if stop - start > max_gap:
            ends[start:stop] = True
    breaks = np.flatnonzero(ends)
    position = np.searchsorted(breaks, peak)
    low = breaks[position - 1] + 1 if position > 0 else 0
    high = breaks[position] if position < breaks.size else row.shape[0]
    use = ~faint[low:high]
    if np.count_nonzero(use) < 3:
        return np.nan, np.nan
    offset = smoothing // 2 - 0.5 * (smoothing - 1)  # an even window is centred half early
    times = np.arange(low, high, dtype=np.float64)[use] - offset
    fitted = phase[low:high][use]
    amplitude = row[low:high][use]
    zero, residual_rms = _parabola_zero(times, fitted, amplitude**2, None)
    for _ in range(REFINEMENTS):
        if not np.isfinite(zero):
            break
        inside = np.abs(times - zero) <= min(zero - times[0], times[-1] - zero)
        if np.count_nonzero(inside) < QUADRATIC_MIN_SAMPLES:
            break
        refined, _ = _parabola_zero(times[inside], fitted[inside], amplitude[inside], zero)
        if not np.isfinite(refined):
            break
        zero = refined
    if not (low - offset <= zero <= high - 1 - offset):
        return np.nan, residual_rms
    return float(zero), residual_rms


def _parabola_zero(times, phases, weights, guess):
    """(zero nearest ``guess``, or the line's zero where None; weighted RMS residual) of the
    weighted least-squares parabola (a line below QUADRATIC_MIN_SAMPLES points)."""
    root_weight = np.sqrt(weights)
    mean = np.sum(weights * times) / np.sum(weights)
    u = times - mean
    if np.sum(weights * u**2) <= 0:
        return np.nan, np.nan
    line = np.polynomial.polynomial.polyfit(u, phases, 1, w=root_weight)
    degree = 2 if times.size >= QUADRATIC_MIN_SAMPLES else 1
    coefficients = np.polynomial.polynomial.polyfit(u, phases, degree, w=root_weight)
    residual = phases - np.polynomial.polynomial.polyval(u, coefficients)
    residual_rms = float(np.sqrt(np.sum(weights * residual**2) / np.sum(weights)))
    if guess is None:
        if line[1] == 0:
            return np.nan, residual_rms
        guess = mean - line[0] / line[1]
    roots = np.polynomial.polynomial.polyroots(coefficients)
    roots = roots[np.isreal(roots)].real + mean
    if roots.size == 0:
        return np.nan, residual_rms
    return float(roots[np.argmin(np.abs(roots - guess))]), residual_rms
