"""What a mission with imaging in the loop measured (ImagingOutcome), collected from its
ImagingSensor, with the coverage the recorded trajectory delivered on the true seabed."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from sonarsim.products.profile import Profile

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from dyncov import Domain, SensorModel
    from sonarsim.coverage.imaging import ImagingSensor
    from sonarsim.scenario.line import Scenario


@dataclass(frozen=True)
class ImagingOutcome:
    """What the fleet's sonar measured during a mission with imaging in the loop.

    Ping p produced soundings [p * n_beams, (p + 1) * n_beams).

    Attributes
    ----------
    sounding_x : ndarray, shape (S,)
        The soundings' x, m (NaN: invalid detection).
    sounding_z : ndarray, shape (S,)
        The soundings' z, m (NaN: invalid detection).
    ping_time : ndarray, shape (P,)
        When each ping was made, s.
    ping_vehicle : ndarray of int, shape (P,)
        The vehicle (index) that made each ping.
    ping_position : ndarray, shape (P,)
        Where on the line each ping was made, m.
    beam_angle : ndarray, shape (A,)
        The beams' steering angles theta, rad.
    ping_range : ndarray, shape (P, A)
        The range R* detected per ping and beam, m (NaN: invalid).
    ping_strength : ndarray, shape (P, A)
        The strength s* detected per ping and beam: with ``beam_angle`` and ``ping_range``,
        the triplets (theta, R*, s*).
    profile : Profile
        The final gridded seabed estimate.
    profile_rmse : float
        Its vertical RMSE against the true seabed, m.
    mosaic : ndarray of float32, shape (H, W)
        Blended range images (NaN: no data).
    mosaic_x : ndarray, shape (W,)
        The mosaic's pixel centres along x, m.
    mosaic_z : ndarray, shape (H,)
        The mosaic's pixel centres along z, m.
    true_coverage : ndarray, shape (M,)
        P at the final time on the *true* seabed, recomputed from the recorded positions
        (what the controller credited is ``MissionResult.coverage``, on its estimate).
    envelopes : ndarray of float32, shape (P, A, N), or None
        Every ping's beam envelopes (with [imaging] store_envelopes), else None.
    envelope_range : ndarray, shape (N,), or None
        The envelopes' range samples, m, else None.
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


def delivered_coverage(
    sensor: SensorModel, domain: Domain, positions: ArrayLike, dt: float, *, chunk: int = 512
) -> np.ndarray:
    """sum over rows k of dt * sum_i S(positions[k, i]) on ``domain``: the coverage that a
    recorded trajectory delivered, under ``sensor`` (shape (M,)).

    Parameters
    ----------
    sensor : dyncov.SensorModel
        The sensor model S (e.g. the scenario's BeamPatternSensor).
    domain : dyncov.Domain
        The seabed points, m.
    positions : array_like, shape (T, N)
        The recorded vehicle positions, m, one row per step.
    dt : float
        The time step, s.
    chunk : int
        Positions evaluated at once (bounds the memory).

    Returns
    -------
    ndarray, shape (M,)
        The delivered coverage at each seabed point, units of P.
    """
    flat = np.ascontiguousarray(positions, dtype=np.float64).ravel()
    total = np.zeros(domain.size)
    for start in range(0, flat.shape[0], chunk):
        part = flat[start : start + chunk]
        rate = np.empty((part.shape[0], domain.size))
        gradient = np.empty_like(rate)
        sensor.evaluate(part, domain.x, domain.z, out_rate=rate, out_rate_gradient=gradient)
        total += rate.sum(axis=0)
    return dt * total


def imaging_outcome(
    sensor: ImagingSensor, scenario: Scenario, positions: np.ndarray
) -> ImagingOutcome:
    """Collect an ImagingSensor's measurements after a mission whose recorded positions are
    ``positions`` (T, N).

    Parameters
    ----------
    sensor : ImagingSensor
        The sensor the mission ran with.
    scenario : Scenario
        The mission's scenario (time step, seabed, coverage sensor).
    positions : ndarray, shape (T, N)
        The recorded vehicle positions, m.

    Returns
    -------
    ImagingOutcome
        The soundings, pings, profile, mosaic and the true coverage delivered by
        ``positions[:-1]``.
    """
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
