"""Naive NumPy twins of sonarsim's kernels, written from the equations, not from the kernels.

Importable as ``sonarsim.testing`` (as ``numpy.testing``): the tests compare every kernel with
its twin on fresh random inputs, and the benchmarks time the twins beside the kernels. They are
slow on purpose (loops and whole-array NumPy, no tricks). dyncov's twins are in dyncov.testing.
"""

import numpy as np

from .testing_beamforming import (  # noqa: F401 (the beamforming twins, re-exported)
    delay_and_sum,
    delay_and_sum_focused,
    delay_and_sum_iq,
    delay_and_sum_iq_polyphase,
    delay_and_sum_polyphase,
    demodulate,
    envelope_peaks,
    lagrange_weights,
)


def array_factor(psi, n_elements):
    """sin(n psi)/sin(psi) as the element sum: sum_l cos((n - 1 - 2l) psi), and d/dpsi.

    No 0/0 anywhere: this is the form the closed expression of eq. 3 comes from.
    """
    psi = np.asarray(psi, dtype=np.float64)
    orders = (n_elements - 1 - 2 * np.arange(n_elements)).astype(np.float64)
    phase = psi[..., None] * orders
    return np.cos(phase).sum(axis=-1), -(orders * np.sin(phase)).sum(axis=-1)


def beam_pattern(beta, theta, *, n_elements, spacing, frequency, sound_speed):
    """BP(beta) and dBP/dbeta of eq. 3 from the element sum."""
    half_phase = np.pi * frequency * spacing / sound_speed
    psi = half_phase * (np.sin(beta) - np.sin(theta))
    value, dpsi = array_factor(psi, n_elements)
    return value, dpsi * half_phase * np.cos(beta)


def beam_coverage_rate(vehicle_x, vehicle_z, point_x, point_z, sin_theta, half_phase, n_elements):
    """S_ij = BP^2(beta_ij), beta_ij = arctan((x_j - x_i)/(z_i - z_j)), and dS_ij/dx_i."""
    dx = point_x[None, :] - vehicle_x[:, None]
    dz = vehicle_z[:, None] - point_z[None, :]
    beta = np.arctan2(dx, dz)
    psi = half_phase * (np.sin(beta) - sin_theta)
    value, dvalue_dpsi = array_factor(psi, n_elements)
    dbeta_dx = -dz / (dx**2 + dz**2)
    return value**2, 2 * value * dvalue_dpsi * half_phase * np.cos(beta) * dbeta_dx


def beam_coverage_rate_closed_form(
    vehicle_x, vehicle_z, point_x, point_z, sin_theta, half_phase, n_elements
):
    """The same S_ij and dS_ij/dx_i from eq. 3's closed form, vectorised NumPy (the fair
    baseline for speed: the element sum above does Ns times more work)."""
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


def synthesize(
    element_x,
    element_z,
    source_x,
    source_z,
    scatterer_x,
    scatterer_z,
    reflectivity,
    sound_speed,
    absorption_db_per_m,
    frequency,
    sigma,
    half_span,
    start_time,
    sample_rate,
    n_samples,
):
    """Element signals by direct evaluation of the analytic pulse at every sample."""
    t = start_time + np.arange(n_samples) / sample_rate
    out = np.zeros((element_x.shape[0], n_samples))
    r_tx = np.hypot(scatterer_x - source_x, scatterer_z - source_z)
    for l, ex in enumerate(element_x):
        r_rx = np.hypot(scatterer_x - ex, scatterer_z - element_z)
        tau = (r_tx + r_rx) / sound_speed
        amplitude = 10 ** (-absorption_db_per_m * (r_tx + r_rx) / 20) / (r_tx * r_rx)
        u = t[None, :] - tau[:, None]
        pulse = np.exp(-0.5 * (u / sigma) ** 2 + 2j * np.pi * frequency * u)
        pulse = np.where(np.abs(u) <= half_span, pulse, 0.0)
        out[l] = np.real((amplitude * reflectivity)[:, None] * pulse).sum(axis=0)
    return out


def synthesize_windowed(
    element_x,
    element_z,
    source_x,
    source_z,
    scatterer_x,
    scatterer_z,
    reflectivity,
    sound_speed,
    absorption_db_per_m,
    frequency,
    sigma,
    half_span,
    start_time,
    sample_rate,
    n_samples,
):
    """The same element signals, NumPy-vectorised over each scatterer's pulse window only
    (np.add.at): the fair NumPy baseline for speed."""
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
    source_x,
    source_z,
    scatterer_x,
    scatterer_z,
    reflectivity,
    angles,
    *,
    n_elements,
    spacing,
    frequency,
    sound_speed,
    centre_offset,
    absorption_db_per_m,
    sigma,
    half_span,
    start_time,
    sample_rate,
    n_samples,
    baseband=False,
):
    """Paper eq. 2 by direct evaluation: RF beams Re{sum_m A_m C_m AF e^{i 2 psi off}
    s~(t - tau_m)}, or their complex baseband (the analytic pulse times e^{-i omega t})."""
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
