"""Echo synthesis in complex baseband: the complex envelope of each echo, a C_m
e^{-i omega tau} g(t - tau), evaluated directly at the baseband rate (exact for the Gaussian
tone burst, whose complex envelope is g): eq. 2 beams, and element signals.

The geometry, the bundles (Scatterers, Receivers, Recording, Beams) and the pulse window are
those of the RF kernels in ``echoes``.
"""

import math

import numpy as np
from numba import njit, prange

from sonarsim._kernels._jit import JIT_OPTIONS
from sonarsim._kernels.echoes import (
    SCATTERER_CHUNK,
    chunk_buffers,
    element_pulses,
    pulse_start,
    transmit_legs,
    window_width,
)
from sonarsim._kernels.vector_math import carrier_phasor, vector_array_factor


@njit(parallel=True, **JIT_OPTIONS)
def synthesize_beams_baseband(beams, centre_offsets, scatterers, recording, out):
    """Complex-baseband beams of eq. 2: b~(t, theta) = sum_m A_m C_m BP e^{-i omega tau_m}
    g(t - tau_m), tau_m = 2 r_m / c, for K sub-arrays of ``n_elements`` centred
    centre_offsets[k] pitches from the array centre (BP gains e^{i 2 psi centre_offset}, as in
    synthesize_beams); ``out`` is complex128 (K, A, N) at the baseband rate.

    Only the pattern BP and the sub-array phases depend on the beam: the range, spreading,
    absorption, carrier phase and the envelope's samples in the pulse window (about 16 at
    500 kHz) are computed once per scatterer, then each (beam, scatterer) pair costs one
    array factor (shared by the K sub-arrays) and K short multiply-adds over the window; the
    pattern and the phases of SCATTERER_CHUNK scatterers at a time, with vector_math's
    phasors, so that those loops vectorise. Memory: 8 bytes x window per scatterer."""
    source_x, source_z, sin_angles, half_phase, n_elements = beams
    scatterer_x, scatterer_z, reflectivity_re, reflectivity_im = scatterers
    sound_speed, absorption_db_per_m, omega, sigma, half_span, start_time, sample_rate = recording
    n_beams, n_samples = out.shape[1], out.shape[2]
    n_scatterers = scatterer_x.shape[0]
    absorption_neper = absorption_db_per_m * math.log(10.0) / 20.0
    dt = 1.0 / sample_rate
    inv_two_sigma2 = 0.5 / (sigma * sigma)
    width = window_width(half_span, sample_rate)
    direction = np.empty(n_scatterers)  # sin of the scatterer's angle from the vertical
    amplitude_re = np.empty(n_scatterers)
    amplitude_im = np.empty(n_scatterers)
    first = np.zeros(n_scatterers, dtype=np.int64)
    count = np.zeros(n_scatterers, dtype=np.int64)
    envelope = np.zeros((n_scatterers, width))
    for m in prange(n_scatterers):
        dx = scatterer_x[m] - source_x
        dz = scatterer_z[m] - source_z
        r = math.sqrt(dx * dx + dz * dz)
        direction[m] = dx / r
        tau = 2.0 * r / sound_speed
        loss = math.exp(-absorption_neper * 2.0 * r) / (r * r)
        # demodulation: the carrier at the arrival, e^{-i omega tau}, goes into the amplitude
        c = math.cos(omega * tau)
        s = -math.sin(omega * tau)
        amplitude_re[m] = loss * (reflectivity_re[m] * c - reflectivity_im[m] * s)
        amplitude_im[m] = loss * (reflectivity_re[m] * s + reflectivity_im[m] * c)
        low, high, lag, _, _ = pulse_start(
            tau, 0.0, half_span, start_time, sample_rate, n_samples, inv_two_sigma2
        )
        first[m] = int(low)
        count[m] = max(0, int(high) - int(low) + 1)
        for j in range(count[m]):
            u = lag + j * dt
            envelope[m, j] = math.exp(-u * u * inv_two_sigma2)
    n_parts = centre_offsets.shape[0]
    for a in prange(n_beams):
        pattern = np.empty(SCATTERER_CHUNK)
        weight_re = np.empty((n_parts, SCATTERER_CHUNK))
        weight_im = np.empty((n_parts, SCATTERER_CHUNK))
        for chunk in range(0, n_scatterers, SCATTERER_CHUNK):
            size = min(SCATTERER_CHUNK, n_scatterers - chunk)
            for i in range(size):  # vectorised: no libm call
                psi = half_phase * (direction[chunk + i] - sin_angles[a])
                pattern[i] = vector_array_factor(psi, n_elements)
            for k in range(n_parts):
                for i in range(size):  # the sub-array's phase e^{i 2 psi centre_offset}
                    m = chunk + i
                    psi = half_phase * (direction[m] - sin_angles[a])
                    c, s = carrier_phasor(psi * centre_offsets[k] / math.pi)
                    weight_re[k, i] = pattern[i] * (amplitude_re[m] * c - amplitude_im[m] * s)
                    weight_im[k, i] = pattern[i] * (amplitude_re[m] * s + amplitude_im[m] * c)
            for i in range(size):
                m = chunk + i
                low = first[m]
                window = envelope[m]
                for k in range(n_parts):
                    row = out[k, a]
                    for j in range(count[m]):
                        row[low + j] += complex(
                            weight_re[k, i] * window[j], weight_im[k, i] * window[j]
                        )


@njit(parallel=True, **JIT_OPTIONS)
def synthesize_baseband(receivers, scatterers, recording, out):
    """Complex-baseband element signals written into ``out`` (complex128, (n_elements, N),
    added to it): the complex envelope of what ``synthesize`` writes at RF,
    e~_l(t_n) = sum_m a_lm C_m e^{-i omega tau_lm} g(t_n - tau_lm), evaluated directly at the
    baseband rate (``recording.sample_rate``), with the same tau_lm, amplitudes a_lm and
    Gaussian envelope g (exact for the pulse: its complex envelope is g itself). The RF signal
    is Re{e~ e^{i omega t}}.

    The transmit leg (range, its absorption) is computed once per scatterer. Per element, the
    scatterers go in chunks of SCATTERER_CHUNK: first, for the whole chunk, the receive range,
    the delay, the window, the envelope's first sample and ratio and the carrier phasor
    e^{-i omega tau} (echoes.element_pulses, a vectorised loop), then the envelope over each window
    (about 16 samples at 500 kHz) by the recurrence g(u + dt) = g(u) rho, rho <- rho kappa
    (kappa = exp(-dt^2 / sigma^2)). The receive leg's absorption is the transmit leg's times
    exp(-alpha (r_rx - r_tx)): the caller keeps alpha |r_rx - r_tx| <= 1 (alpha times the
    element's distance from the source), so every exponent lies where pulse_start is exact."""
    element_x, element_z, source_x, source_z = receivers
    scatterer_x, scatterer_z, reflectivity_re, reflectivity_im = scatterers
    sound_speed, absorption_db_per_m, omega, sigma, half_span, start_time, sample_rate = recording
    n_elements, n_samples = out.shape
    n_scatterers = scatterer_x.shape[0]
    absorption_neper = absorption_db_per_m * math.log(10.0) / 20.0
    dt = 1.0 / sample_rate
    inv_two_sigma2 = 0.5 / (sigma * sigma)
    kappa = math.exp(-dt * dt / (sigma * sigma))
    step = math.exp(-dt * dt * inv_two_sigma2)
    cycles_per_second = omega / (2.0 * math.pi)
    legs = transmit_legs(scatterer_x, scatterer_z, source_x, source_z, absorption_neper)
    medium = (sound_speed, absorption_neper, half_span, start_time, sample_rate, n_samples,
              inv_two_sigma2, cycles_per_second)  # fmt: skip
    for l in prange(n_elements):
        row = out[l]
        pulses = chunk_buffers()
        first_sample, last_sample, weight_re, weight_im, ratio = pulses
        for chunk in range(0, n_scatterers, SCATTERER_CHUNK):
            size = min(SCATTERER_CHUNK, n_scatterers - chunk)
            element_pulses(element_x[l], element_z, scatterers, legs, chunk, size, medium, True,
                           pulses)  # fmt: skip
            for k in range(size):
                g = 1.0
                rho = ratio[k] * step  # g(u + dt) / g(u) at the first sample
                for n in range(int(first_sample[k]), int(last_sample[k]) + 1):
                    row[n] += complex(weight_re[k] * g, weight_im[k] * g)
                    g *= rho
                    rho *= kappa
