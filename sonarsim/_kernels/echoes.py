"""Time-domain echo synthesis: point scatterers, an ideal point source, a line of receivers.

For element l and scatterer m: tau = (|r_m - source| + |r_m - x_l|) / c, amplitude
a = 10^(-alpha (r_tx + r_rx) / 20) / (r_tx r_rx) (spherical spreading each way and
absorption), and the element's signal gets Re{a C_m g(t_n - tau) e^{i omega (t_n - tau)}},
g the Gaussian envelope, at every sample t_n within +-half_span of tau. The delay is exact:
the analytic pulse is evaluated at t_n - tau, not rounded to a sample.

Within a window that starts at lag u0 = t_first - tau the pulse factors exactly,
g(u0 + j dt) e^{i omega (u0 + j dt)} = [g(u0) e^{i omega u0}] rho^j [K_j e^{i omega j dt}],
rho = exp(-u0 dt / sigma^2), K_j = exp(-(j dt)^2 / 2 sigma^2): one complex weight and one
ratio per (element, scatterer) pair (pulse_start), a table shared by every pulse of the
record (pulse_table), and per sample one power of rho and one multiply-add (add_pulse),
in loops that vectorise.
"""

import math
from typing import NamedTuple

import numpy as np
from numba import njit, prange

from sonarsim._kernels._jit import JIT_OPTIONS
from sonarsim._kernels.beam_pattern import array_factor
from sonarsim._kernels.vector_math import bounded_exp, carrier_phasor, near_exp

SCATTERER_CHUNK = 256
"""Scatterers per vectorised pass of the element-signal kernels (their per-chunk arrays stay
in L1)."""


class Scatterers(NamedTuple):
    """Point scatterers: positions (m) and complex reflectivities, each shape (M,) float64."""

    x: np.ndarray
    z: np.ndarray
    reflectivity_re: np.ndarray
    reflectivity_im: np.ndarray


class Recording(NamedTuple):
    """The medium, the pulse and the record's time base of one synthesis."""

    sound_speed: float  # m/s
    absorption_db_per_m: float
    omega: float  # rad/s, the carrier
    sigma: float  # s, the Gaussian envelope's
    half_span: float  # s, the pulse is evaluated within +-half_span of its delay
    start_time: float  # s, sample 0 after emission
    sample_rate: float  # Hz


class Receivers(NamedTuple):
    """Element positions x (m, shape (Ns,)) at height z (m), and the point source (m)."""

    element_x: np.ndarray
    element_z: float
    source_x: float
    source_z: float


class Beams(NamedTuple):
    """Eq. 2 beams of an array centred at the source: the source (m), sin of the steering
    angles (shape (A,)), the phase psi per unit sine (rad) and the sub-array's element count."""

    source_x: float
    source_z: float
    sin_angles: np.ndarray
    half_phase: float
    n_elements: int


@njit(**JIT_OPTIONS)
def eq2_weight(
    dx,
    dz,
    sin_angle,
    half_phase,
    n_elements,
    centre_offset,
    absorption_neper,
    reflectivity_re,
    reflectivity_im,
):
    """(weight re, weight im, range) of one scatterer in one beam of paper eq. 2: C_m BP
    e^{i 2 psi centre_offset} over two-way spreading and absorption; (dx, dz) from the array
    centre to the scatterer."""
    r = math.sqrt(dx * dx + dz * dz)
    psi = half_phase * (dx / r - sin_angle)
    amplitude = array_factor(psi, n_elements)[0] * math.exp(-absorption_neper * 2.0 * r) / (r * r)
    phasc_re = math.cos(2.0 * psi * centre_offset)
    phasc_im = math.sin(2.0 * psi * centre_offset)
    return (
        amplitude * (reflectivity_re * phasc_re - reflectivity_im * phasc_im),
        amplitude * (reflectivity_re * phasc_im + reflectivity_im * phasc_re),
        r,
    )


@njit(**JIT_OPTIONS)
def pulse_table(omega, sigma, sample_rate, width):
    """The pulse's samples at lag j from a window's first sample, without its shift:
    K_j e^{i omega j dt}, K_j = exp(-(j dt)^2 / 2 sigma^2), j < width; (re, im) arrays."""
    dt = 1.0 / sample_rate
    table_re = np.empty(width)
    table_im = np.empty(width)
    for j in range(width):
        lag = j * dt
        k = math.exp(-0.5 * (lag / sigma) ** 2)
        table_re[j] = k * math.cos(omega * lag)
        table_im[j] = k * math.sin(omega * lag)
    return table_re, table_im


def window_width(half_span, sample_rate):
    """Samples in the longest pulse window (the kernels' table and scratch length)."""
    return int(math.floor(2.0 * half_span * sample_rate)) + 2


window_width = njit(**JIT_OPTIONS)(window_width)


@njit(inline="always", **JIT_OPTIONS)
def pulse_start(tau, log_gain, half_span, start_time, sample_rate, n_samples, inv_two_sigma2):
    """(first, last, u0, envelope, ratio) of the pulse delayed by ``tau``: the window's first
    and last sample (clipped to the record; first > last when it misses), the lag of its
    first sample u0 = t_first - tau, the envelope e^{log_gain} g(u0) there, and the
    envelope's ratio per sample exp(-u0 dt / sigma^2).

    Then the pulse at the window's j-th sample is the product envelope e^{i omega u0}
    ratio^j K_j e^{i omega j dt} (K_j e^{i omega j dt} from pulse_table): exact, as
    g(u0 + j dt) = g(u0) exp(-u0 j dt / sigma^2) K_j. No branch and no libm call (a loop of
    these over scatterers vectorises): log_gain - u0^2 / 2 sigma^2 >= -40 (bounded_exp's
    range) and |u0| dt / sigma^2 <= 8 (near_exp's) are the caller's to keep. Both hold for
    |log_gain| <= 1 on any record the callers accept, as |u0| <= half_span + dt = 4 sigma + dt
    and sigma B = sqrt(2 ln 2) / pi: at RF above 2 (f0 + B), dt < 0.89 sigma and
    |u0| dt / sigma^2 < 4.4; in baseband at >= 2 B, dt <= 1.34 sigma and |u0| dt / sigma^2
    <= 7.2, u0^2 / 2 sigma^2 <= 14.3."""
    dt = 1.0 / sample_rate
    first = max(math.ceil((tau - half_span - start_time) * sample_rate), 0.0)
    last = min(math.floor((tau + half_span - start_time) * sample_rate), n_samples - 1.0)
    u = start_time + first * dt - tau
    return (
        first,
        last,
        u,
        bounded_exp(log_gain - u * u * inv_two_sigma2),
        near_exp(-2.0 * u * dt * inv_two_sigma2),
    )


@njit(inline="always", **JIT_OPTIONS)
def add_pulse(row, first, last, weight_re, weight_im, ratio, table_re, table_im, powers):
    """row[first + j] += ratio^j Re{weight K_j e^{i omega j dt}} for first + j <= last (the
    pulse of pulse_start, weight = its amplitude x envelope x phasor). ratio^j is built
    four chains at a time in ``powers`` (scratch, at least the window's length), so that
    both loops vectorise."""
    count = int(last) - int(first) + 1
    if count <= 0:
        return
    ratio2 = ratio * ratio
    powers[0] = 1.0
    powers[1] = ratio
    powers[2] = ratio2
    powers[3] = ratio2 * ratio
    ratio4 = ratio2 * ratio2
    for j in range(4, count):
        powers[j] = powers[j - 4] * ratio4
    window = row[int(first) : int(first) + count]
    for j in range(count):
        window[j] += powers[j] * (weight_re * table_re[j] - weight_im * table_im[j])


@njit(parallel=True, **JIT_OPTIONS)
def transmit_legs(scatterer_x, scatterer_z, source_x, source_z, absorption_neper):
    """(r_tx, exp(-2 alpha r_tx) / r_tx) of every scatterer: the transmit leg, shared by the
    elements (the 2 alpha: the amplitude's absorption is referred to the round trip, the
    receive leg's difference is pulse_start's log_gain)."""
    n_scatterers = scatterer_x.shape[0]
    transmit = np.empty(n_scatterers)
    transmit_loss = np.empty(n_scatterers)
    for m in prange(n_scatterers):
        dx = scatterer_x[m] - source_x
        dz = scatterer_z[m] - source_z
        transmit[m] = math.sqrt(dx * dx + dz * dz)
        transmit_loss[m] = math.exp(-2.0 * absorption_neper * transmit[m]) / transmit[m]
    return transmit, transmit_loss


@njit(inline="always", **JIT_OPTIONS)
def element_pulses(x, z, scatterers, legs, chunk, size, medium, demodulated, pulses):
    """The pulses of scatterers chunk .. chunk + size - 1 on the element at (x, z), into
    ``pulses`` = (first, last, weight_re, weight_im, ratio) arrays: pulse_start's window and
    ratio, and the weight a C_m e^{i omega u0} (RF: the carrier at the window's first
    sample) or, ``demodulated``, a C_m e^{-i omega tau} (the complex envelope's phase). A
    loop with no branch (a select of the phase) and no libm call (vectorised);
    medium = (sound_speed, absorption_neper, half_span, start_time, sample_rate, n_samples,
    inv_two_sigma2, f0)."""
    scatterer_x, scatterer_z, reflectivity_re, reflectivity_im = scatterers
    transmit, transmit_loss = legs
    sound_speed, absorption_neper, half_span, start_time, sample_rate, n_samples, inv2s2, f0 = (
        medium
    )
    first, last, weight_re, weight_im, ratio = pulses
    for k in range(size):
        m = chunk + k
        dx = scatterer_x[m] - x
        dz = scatterer_z[m] - z
        r_rx = math.sqrt(dx * dx + dz * dz)
        tau = (transmit[m] + r_rx) / sound_speed
        first[k], last[k], u, envelope, ratio[k] = pulse_start(
            tau, -absorption_neper * (r_rx - transmit[m]), half_span, start_time, sample_rate,
            n_samples, inv2s2,
        )  # fmt: skip
        c, s = carrier_phasor(f0 * (-tau if demodulated else u))
        amplitude = envelope * transmit_loss[m] / r_rx
        weight_re[k] = amplitude * (reflectivity_re[m] * c - reflectivity_im[m] * s)
        weight_im[k] = amplitude * (reflectivity_re[m] * s + reflectivity_im[m] * c)


def chunk_buffers():
    """(first, last, weight_re, weight_im, ratio): scratch of element_pulses."""
    return (
        np.empty(SCATTERER_CHUNK),
        np.empty(SCATTERER_CHUNK),
        np.empty(SCATTERER_CHUNK),
        np.empty(SCATTERER_CHUNK),
        np.empty(SCATTERER_CHUNK),
    )


chunk_buffers = njit(inline="always", **JIT_OPTIONS)(chunk_buffers)


@njit(parallel=True, **JIT_OPTIONS)
def synthesize(receivers, scatterers, recording, out):
    """Element signals (n_elements, n_samples) written into ``out`` (added to it).

    The transmit leg (range, its absorption) is computed once per scatterer (transmit_legs).
    Per element the scatterers go in chunks of SCATTERER_CHUNK: first, for the whole chunk,
    the receive range, the delay, the window and the weight (element_pulses, a vectorised
    loop shared with echoes_baseband.synthesize_baseband), then each window by add_pulse. The
    receive leg's absorption is the transmit leg's times exp(-alpha (r_rx - r_tx)), in
    pulse_start's bounded_exp: the caller keeps alpha |r_rx - r_tx| <= 1 (alpha times the
    element's distance from the source)."""
    element_x, element_z, source_x, source_z = receivers
    scatterer_x, scatterer_z, reflectivity_re, reflectivity_im = scatterers
    sound_speed, absorption_db_per_m, omega, sigma, half_span, start_time, sample_rate = recording
    n_elements, n_samples = out.shape
    n_scatterers = scatterer_x.shape[0]
    absorption_neper = absorption_db_per_m * math.log(10.0) / 20.0
    inv_two_sigma2 = 0.5 / (sigma * sigma)
    f0 = omega / (2.0 * math.pi)
    width = window_width(half_span, sample_rate)
    table_re, table_im = pulse_table(omega, sigma, sample_rate, width)
    legs = transmit_legs(scatterer_x, scatterer_z, source_x, source_z, absorption_neper)
    medium = (sound_speed, absorption_neper, half_span, start_time, sample_rate, n_samples,
              inv_two_sigma2, f0)  # fmt: skip
    for l in prange(n_elements):
        row = out[l]
        powers = np.empty(width)
        pulses = chunk_buffers()
        first, last, weight_re, weight_im, ratio = pulses
        for chunk in range(0, n_scatterers, SCATTERER_CHUNK):
            size = min(SCATTERER_CHUNK, n_scatterers - chunk)
            element_pulses(element_x[l], element_z, scatterers, legs, chunk, size, medium, False,
                           pulses)  # fmt: skip
            for k in range(size):
                add_pulse(row, first[k], last[k], weight_re[k], weight_im[k], ratio[k],
                          table_re, table_im, powers)  # fmt: skip


@njit(parallel=True, **JIT_OPTIONS)
def synthesize_beams(beams, centre_offset, scatterers, recording, out):
    """Beam signals of paper eq. 2, b(t, theta) = sum_m q(t - 2 r_m / c) C_m BP(beta_m, theta),
    with q the pulse after two-way spreading and absorption; rows of ``out`` are beams.

    For a sub-array of ``n_elements`` whose centre sits ``centre_offset`` element pitches
    from the array centre (steering delays still referred to the array centre), the pattern
    gains the phase e^{i 2 psi centre_offset}: used for split-aperture detection."""
    source_x, source_z, sin_angles, half_phase, n_elements = beams
    scatterer_x, scatterer_z, reflectivity_re, reflectivity_im = scatterers
    sound_speed, absorption_db_per_m, omega, sigma, half_span, start_time, sample_rate = recording
    n_beams, n_samples = out.shape
    absorption_neper = absorption_db_per_m * math.log(10.0) / 20.0
    inv_two_sigma2 = 0.5 / (sigma * sigma)
    f0 = omega / (2.0 * math.pi)
    width = window_width(half_span, sample_rate)
    table_re, table_im = pulse_table(omega, sigma, sample_rate, width)
    for a in prange(n_beams):
        powers = np.empty(width)
        for m in range(scatterer_x.shape[0]):
            weight_re, weight_im, r = eq2_weight(
                scatterer_x[m] - source_x,
                scatterer_z[m] - source_z,
                sin_angles[a],
                half_phase,
                n_elements,
                centre_offset,
                absorption_neper,
                reflectivity_re[m],
                reflectivity_im[m],
            )
            first, last, u, envelope, ratio = pulse_start(
                2.0 * r / sound_speed, 0.0, half_span, start_time, sample_rate, n_samples,
                inv_two_sigma2,
            )  # fmt: skip
            c, s = carrier_phasor(u * f0)
            add_pulse(out[a], first, last, envelope * (weight_re * c - weight_im * s),
                      envelope * (weight_re * s + weight_im * c), ratio, table_re, table_im,
                      powers)  # fmt: skip
