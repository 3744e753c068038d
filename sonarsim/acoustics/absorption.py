"""Sound absorption in sea water: Francois & Garrison (1982), J. Acoust. Soc. Am. 72, 1879.

alpha(f) = A1 P1 f1 f^2/(f1^2 + f^2) + A2 P2 f2 f^2/(f2^2 + f^2) + A3 P3 f^2   (dB/km, f in kHz)

the boric-acid and magnesium-sulphate relaxations and pure-water viscosity. Valid for
0.2-1000 kHz, -2 to 22 degC, 30-35 ppt. At 500 kHz, 10 degC, 35 ppt, pH 8, surface: about
0.124 dB/m. The echo synthesizer applies alpha at the pulse's carrier (narrowband: over the
default 100 kHz band alpha varies by about +-15 %, which changes the echo level by at most
about 1 dB over a 70 m two-way path).
"""

import math

import numpy as np
from numpy.typing import ArrayLike


def francois_garrison(
    frequency: ArrayLike,
    *,
    temperature: float = 10.0,
    salinity: float = 35.0,
    depth: float = 0.0,
    ph: float = 8.0,
) -> np.ndarray | float:
    """Absorption coefficient of sea water (Francois & Garrison 1982), dB/m.

    Parameters
    ----------
    frequency : float or array_like
        Acoustic frequency, Hz.
    temperature : float, default 10.0
        Water temperature, degC.
    salinity : float, default 35.0
        Salinity, ppt.
    depth : float, default 0.0
        Depth, m.
    ph : float, default 8.0
        pH of the water, dimensionless.

    Returns
    -------
    float or ndarray
        Absorption coefficient alpha, dB/m, of the shape of ``frequency`` (a scalar for a
        scalar frequency).
    """
    f = np.asarray(frequency, dtype=np.float64) / 1e3  # kHz
    t, s, d = temperature, salinity, depth
    c = 1412.0 + 3.21 * t + 1.19 * s + 0.0167 * d
    theta = t + 273.0
    # boric acid
    a1 = 8.86 / c * 10 ** (0.78 * ph - 5)
    f1 = 2.8 * math.sqrt(s / 35) * 10 ** (4 - 1245 / theta)
    # magnesium sulphate
    a2 = 21.44 * s / c * (1 + 0.025 * t)
    p2 = 1 - 1.37e-4 * d + 6.2e-9 * d**2
    f2 = 8.17 * 10 ** (8 - 1990 / theta) / (1 + 0.0018 * (s - 35))
    # pure water
    p3 = 1 - 3.83e-5 * d + 4.9e-10 * d**2
    if t <= 20:
        a3 = 4.937e-4 - 2.59e-5 * t + 9.11e-7 * t**2 - 1.50e-8 * t**3
    else:
        a3 = 3.964e-4 - 1.146e-5 * t + 1.45e-7 * t**2 - 6.5e-10 * t**3
    f_sq = f * f
    db_per_km = (
        a1 * f1 * f_sq / (f1 * f1 + f_sq) + a2 * p2 * f2 * f_sq / (f2 * f2 + f_sq) + a3 * p3 * f_sq
    )
    return db_per_km / 1e3
