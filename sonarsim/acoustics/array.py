"""The receiving line array of paper §3: geometry and the beam pattern of eq. 3."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from sonarsim._kernels import beam_pattern as _bp
from sonarsim.checks import integer_at_least, positive_real
from sonarsim.errors import SonarsimInputError


@dataclass(frozen=True)
class LineArray:
    """A uniform line array of point elements, centred on the vehicle, unitary weights.

    Parameters
    ----------
    n_elements : int, default 40
        Number of elements Ns, >= 2.
    spacing : float, default 1.5e-3
        Element pitch d, m.
    frequency : float, default 500e3
        Frequency f, Hz (omega = 2 pi f).
    sound_speed : float, default 1500.0
        Sound speed c of the medium, m/s.
    """

    n_elements: int = 40
    spacing: float = 1.5e-3
    frequency: float = 500e3
    sound_speed: float = 1500.0

    def __post_init__(self):
        integer_at_least("n_elements", self.n_elements, 2)
        for name, unit in (("spacing", "m"), ("frequency", "Hz"), ("sound_speed", "m/s")):
            positive_real(name, getattr(self, name), unit)

    @property
    def wavelength(self) -> float:
        """lambda = c / f, m."""
        return self.sound_speed / self.frequency

    @property
    def half_phase(self) -> float:
        """omega d / (2 c): the phase psi per unit of (sin beta - sin theta), rad."""
        return math.pi * self.frequency * self.spacing / self.sound_speed

    @property
    def element_x(self) -> np.ndarray:
        """Element positions x_l = (l - (Ns - 1)/2) d, m, shape (n_elements,)."""
        return (np.arange(self.n_elements) - 0.5 * (self.n_elements - 1)) * self.spacing

    def subarray(self, part: slice | ArrayLike) -> Elements:
        """The elements ``part`` of this array, in its medium.

        Parameters
        ----------
        part : slice or array_like of int
            The elements to keep: a slice or an index array into ``element_x``.

        Returns
        -------
        Elements
            Their positions (m), this array's sound speed (m/s) and frequency (Hz).
        """
        return Elements(self.element_x[part], self.sound_speed, self.frequency)

    def pattern(self, beta: ArrayLike, theta: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """BP and dBP/dbeta at arrival angles ``beta`` for steering ``theta``.

        Parameters
        ----------
        beta : array_like
            Arrival angles from the downward vertical (positive towards +x), rad; finite.
        theta : float, default 0.0
            Steering angle, rad; finite.

        Returns
        -------
        value : ndarray
            BP of eq. 3, dimensionless, of the shape of ``beta``.
        derivative : ndarray
            dBP/dbeta, per rad, of the shape of ``beta``.

        Raises
        ------
        SonarsimInputError
            Where ``beta`` holds NaN or infinite values or ``theta`` is not finite.
        """
        beta = np.asarray(beta, dtype=np.float64)
        flat = np.ascontiguousarray(beta.ravel())
        if not np.all(np.isfinite(flat)):
            raise SonarsimInputError("beta contains NaN or infinite values")
        if not math.isfinite(theta):
            raise SonarsimInputError(f"theta = {theta!r}: must be finite (rad)")
        value = np.empty_like(flat)
        derivative = np.empty_like(flat)
        _bp.beam_pattern(flat, math.sin(theta), self.half_phase, self.n_elements, value, derivative)
        return value.reshape(beta.shape), derivative.reshape(beta.shape)


@dataclass(frozen=True, eq=False)
class Elements:
    """Any set of elements in a medium: what a beamformer needs of an array.

    Parameters
    ----------
    element_x : ndarray, shape (n_elements,)
        Element positions along the array axis, m.
    sound_speed : float
        Sound speed of the medium the array is in, m/s.
    frequency : float
        The carrier, Hz.
    """

    element_x: np.ndarray
    sound_speed: float
    frequency: float


def element_layout(array, element_x, sound_speed):
    """(element_x, sound_speed, frequency or None) from ``array`` (a LineArray or Elements), or
    from the loose ``element_x`` and ``sound_speed`` when there is no array: never both, so a
    sound speed cannot disagree with the array's own."""
    if array is not None:
        if element_x is not None or sound_speed is not None:
            raise SonarsimInputError(
                "pass array=... or element_x and sound_speed, not both: the array carries its "
                f"elements and its medium (sound_speed = {array.sound_speed:g} m/s)"
            )
        return np.asarray(array.element_x), array.sound_speed, array.frequency
    if element_x is None or sound_speed is None:
        raise SonarsimInputError(
            "the elements are missing: pass array=LineArray(...) (or array.subarray(part)), or "
            "both element_x (m) and sound_speed (m/s)"
        )
    return element_x, sound_speed, None


def beam_pattern(
    beta: ArrayLike,
    theta: float = 0.0,
    *,
    n_elements: int = 40,
    spacing: float = 1.5e-3,
    frequency: float = 500e3,
    sound_speed: float = 1500.0,
) -> np.ndarray:
    """Beam pattern of paper eq. 3, unnormalised (BP = Ns on the main-lobe axis).

    ::

        BP(omega, beta, theta) = sin[omega Ns d (sin beta - sin theta) / 2c]
                                 / sin[omega d (sin beta - sin theta) / 2c]

    Parameters
    ----------
    beta : array_like
        Arrival angle from the downward vertical (positive towards +x), rad.
    theta : float, default 0.0
        Steering angle, rad.
    n_elements : int, default 40
        Number of elements Ns.
    spacing : float, default 1.5e-3
        Element pitch d, m.
    frequency : float, default 500e3
        Frequency, Hz.
    sound_speed : float, default 1500.0
        Sound speed, m/s.

    Returns
    -------
    ndarray
        Same shape as ``beta``: BP, dimensionless, in [-Ns, Ns]. The 0/0 points
        (sin beta = sin theta, and grating directions) give their limit, +-Ns.
    """
    array = LineArray(n_elements, spacing, frequency, sound_speed)
    return array.pattern(beta, theta)[0]


def beam_pattern_derivative(
    beta: ArrayLike,
    theta: float = 0.0,
    *,
    n_elements: int = 40,
    spacing: float = 1.5e-3,
    frequency: float = 500e3,
    sound_speed: float = 1500.0,
) -> np.ndarray:
    """dBP/dbeta of :func:`beam_pattern`, per rad, same shape as ``beta``.

    Parameters
    ----------
    beta : array_like
        Arrival angle from the downward vertical (positive towards +x), rad.
    theta : float, default 0.0
        Steering angle, rad.
    n_elements : int, default 40
        Number of elements Ns.
    spacing : float, default 1.5e-3
        Element pitch d, m.
    frequency : float, default 500e3
        Frequency, Hz.
    sound_speed : float, default 1500.0
        Sound speed, m/s.

    Returns
    -------
    ndarray
        Same shape as ``beta``: dBP/dbeta, per rad.
    """
    array = LineArray(n_elements, spacing, frequency, sound_speed)
    return array.pattern(beta, theta)[1]
