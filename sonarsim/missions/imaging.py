"""What a mission with imaging in the loop measured (ImagingOutcome), collected from its
ImagingSensor, with the coverage the recorded trajectory delivered on the true seabed."""

from dataclasses import dataclass

import numpy as np

from sonarsim.products.profile import Profile


@dataclass(frozen=True)
class ImagingOutcome:
    """What the fleet's sonar measured during a mission with imaging in the loop.

    Attributes
    ----------
    sounding_x, sounding_z : ndarray, shape (S,), m (NaN: invalid detection)
    ping_time : ndarray, shape (P,), s; ping_vehicle : ndarray, shape (P,), int;
    ping_position : ndarray, shape (P,), m. Ping p produced soundings
        [p * n_beams, (p + 1) * n_beams).
    beam_angle : ndarray, shape (A,), rad; ping_range : ndarray, shape (P, A), m (NaN:
        invalid); ping_strength : ndarray, shape (P, A): the triplets (theta, R*, s*)
    profile : Profile, the final gridded seabed estimate
    profile_rmse : float, m, its vertical RMSE against the true seabed
    mosaic : ndarray, shape (H, W), float32, blended range images (NaN: no data)
    mosaic_x, mosaic_z : ndarray, m, the mosaic's pixel centres
    envelopes : ndarray, shape (P, A, N), float32, or None: every ping's beam envelopes (with
        [imaging] store_envelopes); envelope_range : ndarray, shape (N,), m, or None
    true_coverage : ndarray, shape (M,): P at the final time on the *true* seabed, recomputed
        from the recorded positions (what the controller credited is ``MissionResult.coverage``,
        on its estimate)
    """

    sounding_x: np.ndarray
    sounding_z: np.ndarray
    ping_time: np.ndarray
    ping_vehicle: np.ndarray
    ping_position: np.ndarray
    beam_angle: np.ndarray
    ping_range: np.ndarray
    ping_strength: np.ndarray
    profile: Profile
    profile_rmse: float
    mosaic: np.ndarray
    mosaic_x: np.ndarray
    mosaic_z: np.ndarray
    true_coverage: np.ndarray
    envelopes: np.ndarray | None = None
    envelope_range: np.ndarray | None = None


def delivered_coverage(sensor, domain, positions, dt, *, chunk=512):
    """sum over rows k of dt * sum_i S(positions[k, i]) on ``domain``: the coverage that a
    recorded trajectory delivered, under ``sensor`` (shape (M,))."""
    flat = np.ascontiguousarray(positions, dtype=np.float64).ravel()
    total = np.zeros(domain.size)
    for start in range(0, flat.shape[0], chunk):
        part = flat[start : start + chunk]
        rate = np.empty((part.shape[0], domain.size))
        gradient = np.empty_like(rate)
        sensor.evaluate(part, domain.x, domain.z, out_rate=rate, out_rate_gradient=gradient)
        total += rate.sum(axis=0)
    return dt * total


def imaging_outcome(sensor, scenario, positions):
    """Collect an ImagingSensor's measurements after a mission whose recorded positions are
    ``positions`` (T, N)."""
    x, z = sensor.soundings()
    profile = sensor.estimate
    return ImagingOutcome(
        sounding_x=x,
        sounding_z=z,
        ping_time=np.asarray(sensor.ping_step, dtype=np.float64) * scenario.simulation.time_step,
        ping_vehicle=np.asarray(sensor.ping_vehicle, dtype=np.int64),
        ping_position=np.asarray(sensor.ping_position),
        beam_angle=sensor.ping_config.angles,
        ping_range=np.asarray(sensor.ping_range),
        ping_strength=np.asarray(sensor.ping_strength),
        profile=profile,
        profile_rmse=profile.rmse(scenario.seabed.elevation_at),
        mosaic=sensor.mosaic.image().astype(np.float32),
        mosaic_x=sensor.mosaic.grid.x,
        mosaic_z=sensor.mosaic.grid.z,
        true_coverage=delivered_coverage(
            scenario.coverage_sensor(),
            scenario.domain(),
            positions[:-1],
            scenario.simulation.time_step,
        ),
        envelopes=None if sensor.envelopes is None else np.stack(sensor.envelopes),
        envelope_range=sensor.envelope_ranges,
    )
