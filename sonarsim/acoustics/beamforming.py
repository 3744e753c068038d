"""Delay-and-sum beamforming of element signals (paper §3.1; docs/model.md §4)."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from sonarsim._kernels.das import delay_and_sum_focused, delay_and_sum_plane
from sonarsim._kernels.das_polyphase import GROUP as POLYPHASE_GROUP
from sonarsim._kernels.das_polyphase import delay_and_sum_polyphase
from sonarsim.acoustics.array import element_layout
from sonarsim.acoustics.gpu import delay_and_sum_gpu
from sonarsim.errors import SonarsimInputError

if TYPE_CHECKING:
    from sonarsim.acoustics.acquisition import Acquisition
    from sonarsim.acoustics.array import Elements, LineArray

DEFAULT_TAPS = 6
DEFAULT_UPSAMPLING = 8
INTERPOLATIONS = ("polyphase", "lagrange")
# output samples per thread task of the polyphase kernel (measured: 768-2048 are equally fast
# on the reference problem; smaller blocks pay per-beam overhead, larger ones leave L2)
POLYPHASE_BLOCK = 1024


def plane_wave_delays(element_x: ArrayLike, angles: ArrayLike, sound_speed: float) -> np.ndarray:
    """Plane-wave delays tau_l(theta) = -x_l sin(theta) / c, s.

    A plane wave from theta reaches element l this much later than the array centre.

    Parameters
    ----------
    element_x : array_like, shape (n_elements,)
        Element positions x_l relative to the array centre, m.
    angles : array_like, shape (n_angles,)
        Arrival angles theta from the downward vertical, rad.
    sound_speed : float
        Sound speed c, m/s.

    Returns
    -------
    ndarray, shape (n_angles, n_elements)
        tau_l(theta), s.
    """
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
    signals: ArrayLike,
    *,
    sample_rate: float,
    angles: ArrayLike,
    array: LineArray | Acquisition | Elements | None = None,
    element_x: ArrayLike | None = None,
    sound_speed: float | None = None,
    weights: ArrayLike | None = None,
    focus: str = "plane",
    start_time: float = 0.0,
    n_taps: int = DEFAULT_TAPS,
    interpolation: str = "polyphase",
    upsampling: int = DEFAULT_UPSAMPLING,
    device: str = "cpu",
    out: np.ndarray | None = None,
) -> np.ndarray:
    """Beam signals b(t, theta) = sum_l w_l p_l(t + tau_l(theta)).

    Parameters
    ----------
    signals : array_like, shape (n_elements, n_samples)
        Element signals, float32 or float64.
    sample_rate : float
        Sample rate of ``signals``, Hz.
    angles : array_like, shape (n_angles,)
        Steering angles from the downward vertical, rad.
    array : LineArray, Acquisition, Elements or None
        The elements and their medium (``array.subarray(part)`` for some of them); or, for
        any other layout, None and both of ``element_x`` and ``sound_speed``.
    element_x : array_like, shape (n_elements,), or None
        Element positions relative to the array centre, m, where no ``array`` is given.
    sound_speed : float or None
        Sound speed, m/s, where no ``array`` is given.
    weights : array_like, shape (n_elements,), or None
        Element weights, dimensionless, or None (unitary, as in the paper).
    focus : {"plane", "near"}, default "plane"
        "plane" (far field) or "near" (dynamic focus at range c t / 2 on each beam).
    start_time : float, default 0.0
        Time of sample 0 after emission, s (used by focus="near").
    n_taps : int, default 6
        Lagrange interpolation points for fractional delays, even, 2..16 (DEFAULT_TAPS).
    interpolation : {"polyphase", "lagrange"}, default "polyphase"
        "polyphase" (plane waves: each element interpolated once onto ``upsampling``
        sub-sample phases with n_taps-point Lagrange, then 2 linear taps per beam; 4-5x
        faster, within 1e-3 of "lagrange" at 10 samples per carrier period) or "lagrange"
        (n_taps-point Lagrange per beam and element; always used by focus="near").
    upsampling : int, default 8
        Sub-sample phases of the polyphase bank, 2..64 (DEFAULT_UPSAMPLING).
    device : {"cpu", "gpu"}, default "cpu"
        "cpu", or "gpu" (plane waves, numba.cuda, n_taps-point Lagrange; a clear error
        where no CUDA GPU is present: see sonarsim.gpu_status()).
    out : ndarray or None
        A zeroed C-contiguous array of shape (n_angles, n_samples) and the signals' dtype to
        write the beams into (CPU only), or None for a new one.

    Returns
    -------
    ndarray, shape (n_angles, n_samples)
        The beams, in the units and dtype of ``signals``.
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
