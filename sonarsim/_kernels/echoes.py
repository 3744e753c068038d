"""Time-domain echo synthesis: point scatterers, an ideal point source, a line of receivers.

For element l and scatterer m: tau = (|r_m - source| + |r_m - x_l|) / c, amplitude
a = gain_m / (r_tx r_rx) * 10^(-alpha (r_tx + r_rx) / 20) (spherical spreading each way and
absorption), and the element's signal gets Re{a C_m g(t_n - tau) e^{i omega (t_n - tau)}},
g the Gaussian envelope, at every sample t_n within +-half_span of tau. The delay is exact:
the analytic pulse is evaluated at t_n - tau, not rounded to a sample.

Per sample the envelope-carrier product is advanced by a recurrence (exact up to rounding):
c_{n+1} = c_n rho_n e^{i omega dt}, rho_{n+1} = rho_n kappa, with
rho_n = g(u_n + dt)/g(u_n) and kappa = exp(-dt^2 / sigma^2).
"""

import math
from typing import NamedTuple

import numpy as np
from numba import njit, prange

from ._jit import JIT_OPTIONS
from .beam_pattern import array_factor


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
def pulse_window(tau, half_span, start_time, sample_rate, n_samples):
    """First and last sample index with |t_n - tau| <= half_span, clipped to the record
    (first > last when the pulse misses it)."""
    first = math.ceil((tau - half_span - start_time) * sample_rate)
    last = math.floor((tau + half_span - start_time) * sample_rate)
    return max(first, 0), min(last, n_samples - 1)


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


STREAMS = 4  # interleaved recurrences per pulse: independent chains the CPU overlaps


@njit(**JIT_OPTIONS)
def pulse_constants(omega, sigma, sample_rate):
    """What every pulse of a record shares: kappa = exp(-dt^2 / sigma^2) and the rotations
    e^{i omega dt} and e^{i omega 4 dt} (computed once per kernel call, not per pulse)."""
    dt = 1.0 / sample_rate
    step = STREAMS * dt
    kappa = math.exp(-dt * dt / (sigma * sigma))
    return (
        kappa,
        math.cos(omega * dt),
        math.sin(omega * dt),
        math.cos(omega * step),
        math.sin(omega * step),
    )


@njit(**JIT_OPTIONS)
def add_pulse(
    out_row, weight_re, weight_im, tau, omega, sigma, half_span, start_time, sample_rate, constants
):
    """out_row[n] += Re{weight g(t_n - tau) e^{i omega (t_n - tau)}} where |t_n - tau| <= span.

    The window's samples are split into STREAMS interleaved sequences (n = first + s + 4 j),
    each advanced by the recurrence with step 4 dt; their start values come from the 1-step
    recurrence. Four independent multiply chains instead of one: the loop is no longer bound
    by the latency of a complex multiply."""
    dt = 1.0 / sample_rate
    first, last = pulse_window(tau, half_span, start_time, sample_rate, out_row.shape[0])
    if first > last:
        return
    inv_two_sigma2 = 0.5 / (sigma * sigma)
    kappa, rot_re, rot_im, rot4_re, rot4_im = constants
    u = start_time + first * dt - tau
    envelope = math.exp(-u * u * inv_two_sigma2)
    a_re = envelope * math.cos(omega * u)
    a_im = envelope * math.sin(omega * u)
    rho1 = math.exp(-(2.0 * u * dt + dt * dt) * inv_two_sigma2)  # g(u + dt) / g(u)
    # a 4-sample step: ra = g(u + 4 dt) / g(u) = rho1^4 kappa^6; kappa^4 larger per stream
    # and kappa^16 larger per step
    kappa2 = kappa * kappa
    kappa_stream = kappa2 * kappa2
    kappa_step = kappa_stream * kappa_stream * kappa_stream * kappa_stream
    rho2 = rho1 * rho1
    ra = rho2 * rho2 * kappa_stream * kappa2
    rb = ra * kappa_stream
    rc = rb * kappa_stream
    rd = rc * kappa_stream
    # streams b, c, d start 1, 2, 3 samples later: one 1-step recurrence each
    b_re, b_im = (a_re * rot_re - a_im * rot_im) * rho1, (a_re * rot_im + a_im * rot_re) * rho1
    rho1 *= kappa
    c_re, c_im = (b_re * rot_re - b_im * rot_im) * rho1, (b_re * rot_im + b_im * rot_re) * rho1
    rho1 *= kappa
    d_re, d_im = (c_re * rot_re - c_im * rot_im) * rho1, (c_re * rot_im + c_im * rot_re) * rho1
    count = last - first + 1
    n = first
    for _ in range(count // STREAMS):
        out_row[n] += weight_re * a_re - weight_im * a_im
        out_row[n + 1] += weight_re * b_re - weight_im * b_im
        out_row[n + 2] += weight_re * c_re - weight_im * c_im
        out_row[n + 3] += weight_re * d_re - weight_im * d_im
        a_re, a_im = (a_re * rot4_re - a_im * rot4_im) * ra, (a_re * rot4_im + a_im * rot4_re) * ra
        b_re, b_im = (b_re * rot4_re - b_im * rot4_im) * rb, (b_re * rot4_im + b_im * rot4_re) * rb
        c_re, c_im = (c_re * rot4_re - c_im * rot4_im) * rc, (c_re * rot4_im + c_im * rot4_re) * rc
        d_re, d_im = (d_re * rot4_re - d_im * rot4_im) * rd, (d_re * rot4_im + d_im * rot4_re) * rd
        ra *= kappa_step
        rb *= kappa_step
        rc *= kappa_step
        rd *= kappa_step
        n += STREAMS
    # the last count % 4 samples continue streams a, b, c in order
    tail = count % STREAMS
    if tail > 0:
        out_row[n] += weight_re * a_re - weight_im * a_im
    if tail > 1:
        out_row[n + 1] += weight_re * b_re - weight_im * b_im
    if tail > 2:
        out_row[n + 2] += weight_re * c_re - weight_im * c_im


@njit(parallel=True, **JIT_OPTIONS)
def synthesize(receivers, scatterers, recording, out):
    """Element signals (n_elements, n_samples) written into ``out`` (added to it)."""
    element_x, element_z, source_x, source_z = receivers
    scatterer_x, scatterer_z, reflectivity_re, reflectivity_im = scatterers
    sound_speed, absorption_db_per_m, omega, sigma, half_span, start_time, sample_rate = recording
    n_elements = out.shape[0]
    absorption_neper = absorption_db_per_m * math.log(10.0) / 20.0
    constants = pulse_constants(omega, sigma, sample_rate)
    for l in prange(n_elements):
        for m in range(scatterer_x.shape[0]):
            dx_tx = scatterer_x[m] - source_x
            dz_tx = scatterer_z[m] - source_z
            r_tx = math.sqrt(dx_tx * dx_tx + dz_tx * dz_tx)
            dx_rx = scatterer_x[m] - element_x[l]
            dz_rx = scatterer_z[m] - element_z
            r_rx = math.sqrt(dx_rx * dx_rx + dz_rx * dz_rx)
            path = r_tx + r_rx
            amplitude = math.exp(-absorption_neper * path) / (r_tx * r_rx)
            add_pulse(
                out[l],
                amplitude * reflectivity_re[m],
                amplitude * reflectivity_im[m],
                path / sound_speed,
                omega,
                sigma,
                half_span,
                start_time,
                sample_rate,
                constants,
            )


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
    n_beams = out.shape[0]
    absorption_neper = absorption_db_per_m * math.log(10.0) / 20.0
    constants = pulse_constants(omega, sigma, sample_rate)
    for a in prange(n_beams):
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
            add_pulse(
                out[a],
                weight_re,
                weight_im,
                2.0 * r / sound_speed,
                omega,
                sigma,
                half_span,
                start_time,
                sample_rate,
                constants,
            )
