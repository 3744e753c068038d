"""What a ping is given, checked and prepared once for every mode: the scene's geometry, the
acquisition (array, medium, pulse) from the ping's config, and the scatterers whose echo can
reach the range gate."""

import math

import numpy as np

from sonarsim.acoustics.acquisition import Acquisition
from sonarsim.errors import SonarsimInputError


def check_ping_geometry(scatterers, vehicle_x, vehicle_z):
    """The one geometry check of every ping mode: finite positions, scatterer arrays of one
    length, every scatterer strictly below the array (z < vehicle_z; eq. 2's angle from the
    vertical and the TVG assume it). Returns the scatterers as arrays (x, z, reflectivity)."""
    if len(scatterers) != 3:
        raise SonarsimInputError("scatterers must be (x, z, reflectivity) from seabed_scatterers")
    x, z, reflectivity = (np.asarray(part) for part in scatterers)
    if not (
        x.ndim == z.ndim == reflectivity.ndim == 1 and x.shape == z.shape == reflectivity.shape
    ):
        raise SonarsimInputError(
            f"scatterers: x, z and reflectivity must be 1-D of one length, got shapes "
            f"{x.shape}, {z.shape}, {reflectivity.shape}"
        )
    if not (math.isfinite(vehicle_x) and math.isfinite(vehicle_z)):
        raise SonarsimInputError(f"vehicle at ({vehicle_x!r}, {vehicle_z!r}): must be finite (m)")
    if not (
        np.all(np.isfinite(x)) and np.all(np.isfinite(z)) and np.all(np.isfinite(reflectivity))
    ):
        raise SonarsimInputError("scatterers: x, z and reflectivity must be finite")
    above = z >= vehicle_z
    if np.any(above):
        raise SonarsimInputError(
            f"scatterers must lie below the array (z < vehicle_z = {vehicle_z:g} m): "
            f"{int(above.sum())} of {z.size} are at or above it (highest z = {z.max():g} m)"
        )
    return x, z, reflectivity


def ping_acquisition(config, array):
    """The Acquisition of a ping: ``array`` itself if it is one (its pulse bandwidth and
    absorption must then be the config's, so the two cannot disagree), else the LineArray
    ``array`` (None: the paper's) with the config's pulse and absorption."""
    if not isinstance(array, Acquisition):
        return Acquisition.for_ping(config, array)
    expected = Acquisition.for_ping(config, array.array)
    if (array.pulse, array.absorption_db_per_m) != (expected.pulse, expected.absorption_db_per_m):
        raise SonarsimInputError(
            f"the acquisition's pulse ({array.pulse.bandwidth:g} Hz bandwidth at "
            f"{array.pulse.frequency:g} Hz) and absorption ({array.absorption_db_per_m:g} dB/m) "
            f"differ from the ping config's (bandwidth {config.bandwidth:g} Hz, absorption "
            f"{expected.absorption_db_per_m:g} dB/m): pass the LineArray, or make them agree"
        )
    return array


def echo_arrivals(scatterers, vehicle_x, vehicle_z, acquisition):
    """(earliest, latest), s, shape (M,): when each scatterer's echo can be present on some
    element. It reaches element l at (r_tx + r_rx) / c with |r_rx - r_tx| <= max |x_l|
    (triangle inequality) and lasts +- the pulse's half span."""
    x, z, _ = scatterers
    r_tx = np.hypot(x - vehicle_x, z - vehicle_z)
    aperture = float(np.max(np.abs(acquisition.element_x)))
    c, half_span = acquisition.sound_speed, acquisition.pulse.half_span
    return (2.0 * r_tx - aperture) / c - half_span, (2.0 * r_tx + aperture) / c + half_span


def reachable_scatterers(scatterers, vehicle_x, vehicle_z, *, config, acquisition):
    """The scatterers whose echo can reach the range gate on some element (``echo_arrivals``
    within [2 min_range / c, 2 max_range / c], widened by one sample: the gate's last sample
    lies up to one sample past 2 max_range / c); the others add nothing to any sample of the
    gate and are dropped (exact)."""
    earliest, latest = echo_arrivals(scatterers, vehicle_x, vehicle_z, acquisition)
    c, sample = acquisition.sound_speed, 1.0 / config.rate
    keep = (latest + sample >= 2.0 * config.min_range / c) & (
        earliest - sample <= 2.0 * config.max_range / c
    )
    if np.all(keep):
        return scatterers
    x, z, reflectivity = scatterers
    return x[keep], z[keep], reflectivity[keep]


def ping_scene(scatterers, vehicle_x, vehicle_z, *, config, array):
    """(scatterers, acquisition) of a ping, the one preparation every mode shares: the
    geometry checked (``check_ping_geometry``), the acquisition (``ping_acquisition``), and
    the scatterers that cannot reach the gate dropped (``reachable_scatterers``)."""
    scatterers = check_ping_geometry(scatterers, vehicle_x, vehicle_z)
    acquisition = ping_acquisition(config, array)
    scatterers = reachable_scatterers(
        scatterers, vehicle_x, vehicle_z, config=config, acquisition=acquisition
    )
    return scatterers, acquisition
