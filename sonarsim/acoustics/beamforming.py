"""Delay-and-sum beamforming of element signals (paper §3.1; MODEL.md §4)."""

import math

import numpy as np

from sonarsim._kernels.das import delay_and_sum_focused, delay_and_sum_plane
from sonarsim._kernels.das_polyphase import GROUP as POLYPHASE_GROUP
from sonarsim._kernels.das_polyphase import delay_and_sum_polyphase
from sonarsim.acoustics.array import element_layout
from sonarsim.acoustics.gpu import delay_and_sum_gpu
from sonarsim.errors import SonarsimInputError

DEFAULT_TAPS = 6
DEFAULT_UPSAMPLING = 8
INTERPOLATIONS = ("polyphase", "lagrange")
# output samples per thread task of the polyphase kernel (measured: 768-2048 are equally fast
# on the reference problem; smaller blocks pay per-beam overhead, larger ones leave L2)
POLYPHASE_BLOCK = 1024


def plane_wave_delays(element_x, angles, sound_speed):
    """tau_l(theta) = -x_l sin(theta) / c, s, shape (n_angles, n_elements): a plane wave from
    theta reaches element l this much later than the array centre."""
    return -np.sin(np.asarray(angles))[:, None] * np.asarray(element_x)[None, :] / sound_speed


def checked_beam_arguments(
    n_elements, *, angles, weights, positive, n_taps, interpolation, upsampling
):
    """The arguments every delay-and-sum shares (RF and complex baseband), checked: returns
    (angles as a contiguous float64 array, weights, ones where None); ``positive`` maps names
    to values that must be finite and > 0. Raises SonarsimInputError naming the argument."""
    angles = np.ascontiguousarray(np.atleast_1d(angles), dtype=np.float64)
    if angles.ndim != 1 or not np.all(np.abs(angles) <= math.pi / 2):
        raise SonarsimInputError("angles must be a 1-D array of steering angles in [-pi/2, pi/2]")
    weights = np.ones(n_elements) if weights is None else np.asarray(weights, dtype=np.float64)
    if weights.shape != (n_elements,) or not np.all(np.isfinite(weights)):
        raise SonarsimInputError(f"weights must be {n_elements} finite numbers")
    for name, value in positive.items():
        if not (math.isfinite(value) and value > 0):
            raise SonarsimInputError(f"{name} = {value!r}: must be > 0")
    if not (isinstance(n_taps, int) and n_taps % 2 == 0 and 2 <= n_taps <= 16):
        raise SonarsimInputError(f"n_taps = {n_taps!r}: must be an even integer from 2 to 16")
    if interpolation not in INTERPOLATIONS:
        raise SonarsimInputError(
            f"interpolation = {interpolation!r}: must be one of {', '.join(INTERPOLATIONS)}"
        )
    if not (isinstance(upsampling, int) and 2 <= upsampling <= 64):
        raise SonarsimInputError(f"upsampling = {upsampling!r}: must be an integer from 2 to 64")
    return angles, weights


def delay_and_sum(
    signals,
    *,
    sample_rate,
    angles,
    array=None,
    element_x=None,
    sound_speed=None,
    weights=None,
    focus="plane",
    start_time=0.0,
    n_taps=DEFAULT_TAPS,
    interpolation="polyphase",
    upsampling=DEFAULT_UPSAMPLING,
    device="cpu",
    out=None,
):
    """Beam signals b(t, theta) = sum_l w_l p_l(t + tau_l(theta)).

    Parameters
    ----------
    signals : ndarray, shape (n_elements, n_samples), float32 or float64
    sample_rate : float, Hz
    angles : ndarray, shape (n_angles,), rad, steering angles from the downward vertical
    array : LineArray, Acquisition or Elements (``array.subarray(part)``): the elements and
        their medium; or, for any other layout, both of
    element_x : ndarray, shape (n_elements,), m, positions relative to the array centre
    sound_speed : float, m/s
    weights : ndarray, shape (n_elements,), or None (unitary, as in the paper)
    focus : "plane" (far field) or "near" (dynamic focus at range c t / 2 on each beam)
    start_time : float, s, time of sample 0 after emission (used by focus="near")
    n_taps : int, even, 2..16: Lagrange interpolation points for fractional delays
    interpolation : "polyphase" (plane waves: each element interpolated once onto
        ``upsampling`` sub-sample phases with n_taps-point Lagrange, then 2 linear taps per
        beam; 4-5x faster, within 1e-3 of "lagrange" at 10 samples per carrier period) or
        "lagrange" (n_taps-point Lagrange per beam and element; always used by focus="near")
    upsampling : int, 2..64: sub-sample phases of the polyphase bank
    device : "cpu" or "gpu" (plane waves, numba.cuda, n_taps-point Lagrange; a clear error
        where no CUDA GPU is present: see sonarsim.gpu_status())
    out : ndarray or None: a zeroed C-contiguous array of shape (n_angles, n_samples) and the
        signals' dtype to write the beams into (CPU only), or None for a new one

    Returns
    -------
    ndarray, shape (n_angles, n_samples), dtype of ``signals``
    """
    signals = np.asarray(signals)
    if signals.dtype not in (np.float32, np.float64):
        raise SonarsimInputError(f"signals must be float32 or float64, got {signals.dtype}")
    if signals.ndim != 2:
        raise SonarsimInputError(
            f"signals must have shape (n_elements, n_samples), got {signals.shape}"
        )
    signals = np.ascontiguousarray(signals)
    if not np.all(np.isfinite(signals)):
        raise SonarsimInputError("signals contain NaN or infinite values")
    n_elements = signals.shape[0]
    element_x, sound_speed, _ = element_layout(array, element_x, sound_speed)
    element_x = np.ascontiguousarray(element_x, dtype=np.float64)
    if element_x.shape != (n_elements,):
        raise SonarsimInputError(
            f"element_x must have shape ({n_elements},) to match signals, got {element_x.shape}"
        )
    angles, weights = checked_beam_arguments(
        n_elements,
        angles=angles,
        weights=weights,
        positive={"sample_rate": sample_rate, "sound_speed": sound_speed},
        n_taps=n_taps,
        interpolation=interpolation,
        upsampling=upsampling,
    )
    shape = (angles.shape[0], signals.shape[1])
    if out is None:
        out = np.zeros(shape, dtype=signals.dtype)
    elif not (
        isinstance(out, np.ndarray)
        and out.shape == shape
        and out.dtype == signals.dtype
        and out.flags.c_contiguous
        and device == "cpu"
    ):
        raise SonarsimInputError(
            f"out must be a C-contiguous {signals.dtype} array of shape {shape} (CPU only)"
        )
    if device not in ("cpu", "gpu"):
        raise SonarsimInputError(f"device = {device!r}: must be 'cpu' or 'gpu'")
    if device == "gpu" and focus != "plane":
        raise SonarsimInputError("device='gpu' beamforms plane waves only (focus='plane')")
    if focus == "plane":
        delays = np.ascontiguousarray(plane_wave_delays(element_x, angles, sound_speed))
        delays *= sample_rate
        if device == "gpu":
            return delay_and_sum_gpu(signals, delays, weights, n_taps)
        if interpolation == "polyphase":
            delay_and_sum_polyphase(
                signals, delays, weights, n_taps, upsampling, POLYPHASE_BLOCK, POLYPHASE_GROUP, out
            )
        else:
            delay_and_sum_plane(signals, delays, weights, n_taps, out)
    elif focus == "near":
        delay_and_sum_focused(
            signals,
            element_x,
            angles,
            weights,
            n_taps,
            float(sample_rate),
            float(sound_speed),
            float(start_time),
            out,
        )
    else:
        raise SonarsimInputError(f"focus = {focus!r}: must be 'plane' or 'near'")
    return out
