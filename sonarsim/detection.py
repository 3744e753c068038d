"""Bottom detection on beam signals: envelope, peak, triplets (theta, R*, s*), seabed points.

Two detectors (paper §3.2 and beyond):
- "peak" (the paper's): t* = time of the envelope's maximum, s* = the maximum;
- "centroid": t* = the energy centroid of envelope^2 over the contiguous samples around the
  peak where the envelope is above half of it (-6 dB). On an oblique beam the echo is
  spread in time by the footprint on the seabed; the centroid averages the speckle that makes
  the maximum jump within the spread, as multibeam echosounders' amplitude detection does.
"""

from dataclasses import dataclass

import numpy as np
from scipy.signal import hilbert

from .errors import SonarsimInputError

DETECTORS = ("peak", "centroid")


def envelope(beams):
    """|analytic signal| of each beam along its last axis (FFT Hilbert transform)."""
    beams = np.asarray(beams)
    if beams.ndim < 1 or beams.shape[-1] < 2:
        raise SonarsimInputError(f"beams must have samples along the last axis, got {beams.shape}")
    return np.abs(hilbert(beams, axis=-1))


@dataclass(frozen=True)
class Triplets:
    """One detection per steering direction.

    Attributes
    ----------
    angle : ndarray, shape (A,), rad, theta
    range : ndarray, shape (A,), m, R* = c t* / 2
    strength : ndarray, shape (A,), s*, the envelope maximum (units of the beams)
    """

    angle: np.ndarray
    range: np.ndarray
    strength: np.ndarray

    def project(self, vehicle_x, vehicle_z):
        """Seabed points x* = q_x + R* sin theta, z* = q_z - R* cos theta, m."""
        return (
            vehicle_x + self.range * np.sin(self.angle),
            vehicle_z - self.range * np.cos(self.angle),
        )


def detect(
    beams, *, angles, sample_rate, sound_speed, start_time=0.0, detector="peak", envelopes=None
):
    """Triplets (theta, R*, s*) from beam signals.

    Parameters
    ----------
    beams : ndarray, shape (A, N), beam signals (ignored when ``envelopes`` is given)
    angles : ndarray, shape (A,), rad
    sample_rate : float, Hz
    sound_speed : float, m/s
    start_time : float, s, time of sample 0 after emission
    detector : "peak" (the paper's) or "centroid"
    envelopes : ndarray, shape (A, N), or None to compute them from ``beams``

    Returns
    -------
    Triplets
    """
    if detector not in DETECTORS:
        raise SonarsimInputError(f"detector = {detector!r}: must be one of {', '.join(DETECTORS)}")
    env = envelope(beams) if envelopes is None else np.asarray(envelopes)
    angles = np.asarray(angles, dtype=np.float64)
    if env.ndim != 2 or env.shape[0] != angles.shape[0]:
        raise SonarsimInputError(
            f"beams must have shape (n_angles, n_samples) = ({angles.shape[0]}, N), got {env.shape}"
        )
    peak = np.argmax(env, axis=1)
    strength = env[np.arange(env.shape[0]), peak]
    if detector == "peak":
        index = peak.astype(np.float64)
    else:
        index = np.empty(env.shape[0])
        for a in range(env.shape[0]):
            index[a] = _centroid(env[a], peak[a])
    t_star = start_time + index / sample_rate
    return Triplets(angle=angles, range=0.5 * sound_speed * t_star, strength=strength)


def _centroid(row, peak):
    half = 0.5 * row[peak]
    above = row >= half
    low = peak
    while low > 0 and above[low - 1]:
        low -= 1
    high = peak
    while high < row.shape[0] - 1 and above[high + 1]:
        high += 1
    energy = row[low : high + 1] ** 2
    return float(np.sum(np.arange(low, high + 1) * energy) / np.sum(energy))
