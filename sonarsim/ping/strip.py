"""Imaging on the plane (docs/model.md §6): one Mills-cross ping over the insonified strip, by the
1-D chain, its soundings placed in (x*, y*, z*) by the vehicle's position and heading.

The receive array lies across track, along a = (-sin psi, cos psi), centred at q on z = z_line.
A scatterer at p has along-array coordinate s = (p - q) . a and lies at distance
r = sqrt(o^2 + (z_line - z_p)^2) from the array's axis (o = (p - q) . h along track). An element
at e a on the axis is at distance sqrt((s - e)^2 + r^2) from it, so the 40 element signals are
exactly those of a scatterer at (s, z_line - r) in the vertical plane of the 1-D chain (a line
array is blind to rotation about its axis). The strip is therefore imaged by the 1-D ping
(``sonarsim.ping.chain.ping``, any mode: signal-level element signals and delay-and-sum, or
eq. 2) on these equivalent scatterers, each weighted by the projector's one-way amplitude
BP_tx(alpha) / N_tx, sin alpha = o / |p - q|. A sounding (x*, z*) of that plane is placed where
a multibeam places it, in the transmit plane o = 0: (q + x* a, z*).

Scatterers (docs/model.md §6): at c / (2 B) / SCATTERERS_PER_CELL across track (1.5 mm: five per
range cell, the 1-D chain's density) over the swath the range gate can reach, each at a random
along-track offset inside the transmit beam's first null alpha_1 at the depth H_q under the
vehicle, |o| <= tan(alpha_1) sqrt(s^2 + H_q^2) (uniform), on the
surface (bilinear in its grid); complex Gaussian reflectivity with E|C|^2 = the area each
stands for, so echo levels do not depend on the sampling.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike
from scipy.interpolate import RegularGridInterpolator

from sonarsim.acoustics.array import LineArray
from sonarsim.checks import integer_at_least
from sonarsim.errors import SonarsimInputError
from sonarsim.ping.chain import PingConfig, ping

if TYPE_CHECKING:
    from dyncov.surface import SurfaceDomain

SCATTERERS_PER_CELL = 5
"""Scatterers per range-resolution cell c / (2 B) across track."""


@dataclass(frozen=True)
class PlanarPing:
    """One ping on the plane.

    Attributes
    ----------
    position : ndarray, shape (2,)
        (x, y) of the vehicle when it pinged, m.
    heading : float
        The vehicle's heading psi, rad.
    soundings : ndarray, shape (A, 3)
        (x*, y*, z*) per beam, m (NaN where not detected).
    strength : ndarray, shape (A,)
        s*, the beams' envelope maxima (backscatter), in the units of the beams.
    angle : ndarray, shape (A,)
        The steering angles across track, rad.
    """

    position: np.ndarray
    heading: float
    soundings: np.ndarray
    strength: np.ndarray
    angle: np.ndarray


def elevation_on(
    surface: SurfaceDomain, *, beyond: str = "edge"
) -> Callable[[ArrayLike, ArrayLike], np.ndarray]:
    """z_b(x, y) of a SurfaceDomain, bilinear in its grid.

    Parameters
    ----------
    surface : dyncov.SurfaceDomain
        The seabed (not a strip: it needs a second axis), m.
    beyond : str
        What lies outside the grid. "edge" (the default): the seabed goes on at its edge
        values (each point takes the value of the nearest grid point on the edge, as
        cv2.BORDER_REPLICATE), so beams that reach past the surveyed area see seabed there,
        as they would at sea; "nothing": NaN (no seabed, no scatterers: a cliff into the void
        at the edge, whose cut footprints bias the soundings of beams that straddle it).

    Returns
    -------
    callable
        ``elevation(x, y)`` -> z, m, the shape of ``x``, for x and y in m.
    """
    if surface.is_strip:
        raise SonarsimInputError("a strip has no second axis to image across; use a surface")
    if beyond not in ("edge", "nothing"):
        raise SonarsimInputError(f"beyond = {beyond!r}: must be 'edge' or 'nothing'")
    interpolate = RegularGridInterpolator(
        (surface.y, surface.x), surface.z, bounds_error=False, fill_value=np.nan
    )
    x_range, y_range = (surface.x[0], surface.x[-1]), (surface.y[0], surface.y[-1])

    def elevation(x, y):
        if beyond == "edge":
            x, y = np.clip(x, *x_range), np.clip(y, *y_range)
        return interpolate(np.column_stack((np.ravel(y), np.ravel(x)))).reshape(np.shape(x))

    return elevation


def strip_scatterers(
    elevation: Callable[[np.ndarray, np.ndarray], np.ndarray] | SurfaceDomain,
    position: ArrayLike,
    heading: float,
    line_height: float,
    *,
    config: PingConfig,
    receive: LineArray,
    transmit: LineArray,
    rng: np.random.Generator,
    projector: str = "carrier",
    nulls: int = 1,
) -> tuple[tuple[np.ndarray, np.ndarray, np.ndarray], np.ndarray]:
    """The insonified strip's scatterers, as the 1-D chain's equivalent ones.

    The projector (``projector``): "carrier" (the default) weights each scatterer by its
    one-way pattern at the carrier, BP_tx(alpha) / N_tx; "broadband" splits the projector into
    PROJECTOR_SUBARRAYS sub-arrays and gives each scatterer one copy per sub-array, weighted by
    the sub-array's carrier pattern and moved along its ray by half the difference between its
    distance from the sub-array's centre and from the array's, so the pulse each sends
    arrives with its own delay: the projector's pattern
    acts over the pulse's whole band, as a physical along-track array's does (the
    approximation left: each sub-array of N_tx / PROJECTOR_SUBARRAYS elements is narrowband;
    it costs PROJECTOR_SUBARRAYS times the scatterers). Scatterers are drawn along track out
    to the transmit beam's ``nulls``-th null (1: the main lobe only; 2 or more: its
    sidelobes too: about 10 % of the echo power lies beyond the first null).

    Parameters
    ----------
    elevation : callable or dyncov.SurfaceDomain
        ``elevation(x, y)`` -> z, m (NaN off the surface: those scatterers are dropped), or
        a dyncov.SurfaceDomain.
    position : array_like, shape (2,)
        (x, y) of the vehicle, m.
    heading : float
        The vehicle's heading psi, rad.
    line_height : float
        z of the vehicles' plane, m.
    config : PingConfig
        Its bandwidth gives the across-track spacing; its max_range, the swath reached.
    receive : LineArray
        The across-track receiver.
    transmit : LineArray
        The along-track projector.
    rng : numpy.random.Generator
        Draws the along-track offsets and the speckle.
    projector : {"carrier", "broadband"}
        How the projector's pattern is applied (see above). Default "carrier".
    nulls : int
        The along-track extent: out to this null of the transmit beam, at least 1. Default 1.

    Returns
    -------
    equivalent : tuple of ndarray
        (s, z_equivalent, reflectivity), shape (K,) each, s and z_equivalent in m, for
        ``sonarsim.ping.chain.ping`` with the vehicle at (0, line_height).
    xyz : ndarray, shape (K, 3)
        The scatterers' (x, y, z), m.
    """
    if projector not in PROJECTORS:
        raise SonarsimInputError(
            f"projector = {projector!r}: must be one of {', '.join(PROJECTORS)}"
        )
    integer_at_least("nulls", nulls, 1)
    elevation = elevation if callable(elevation) else elevation_on(elevation)
    qx, qy = (float(v) for v in position)
    c, s_ = math.cos(heading), math.sin(heading)
    spacing = receive.sound_speed / (2.0 * config.bandwidth) / SCATTERERS_PER_CELL
    reach = config.max_range
    across = np.arange(-reach, reach + 0.5 * spacing, spacing)
    last_null = nulls * transmit.wavelength / (transmit.n_elements * transmit.spacing)  # sin
    tan_null = math.tan(math.asin(min(1.0, last_null)))
    depth_under = line_height - elevation(np.array([qx]), np.array([qy]))[0]
    depth_under = reach if not np.isfinite(depth_under) else depth_under
    half_along = tan_null * np.sqrt(across**2 + depth_under**2)
    along = half_along * rng.uniform(-1.0, 1.0, across.shape[0])
    x = qx + across * -s_ + along * c
    y = qy + across * c + along * s_
    z = elevation(x, y)
    keep = np.isfinite(z) & (z < line_height)
    across, along, x, y, z, half_along = (v[keep] for v in (across, along, x, y, z, half_along))
    height = line_height - z
    radial = np.hypot(along, height)
    keep = np.hypot(across, radial) <= reach
    across, along, x, y, z, radial, half_along, height = (
        v[keep] for v in (across, along, x, y, z, radial, half_along, height)
    )
    rho = np.hypot(across, radial)
    sin_alpha = along / rho
    # E|C|^2 = 2 (area / 2): the area each stands for, spacing x the strip's width 2 half_along
    area = np.sqrt(spacing * half_along)
    speckle = rng.standard_normal(x.shape[0]) + 1j * rng.standard_normal(x.shape[0])
    xyz = np.column_stack((x, y, z))
    if projector == "carrier":
        pattern, _ = transmit.pattern(np.arcsin(sin_alpha))
        amplitude = pattern / transmit.n_elements * area
        return (across, line_height - radial, amplitude * speckle), xyz
    parts = _subarrays(transmit)
    part = LineArray(
        n_elements=transmit.n_elements // parts, spacing=transmit.spacing,
        frequency=transmit.frequency, sound_speed=transmit.sound_speed,
    )  # fmt: skip
    pattern, _ = part.pattern(np.arcsin(sin_alpha))
    amplitude = pattern / transmit.n_elements * area * speckle  # each part: N_tx / parts of it
    centres = (np.arange(parts) - 0.5 * (parts - 1)) * part.n_elements * transmit.spacing
    # the part at e along track is |p - (q + e h)| from the scatterer, not rho (about
    # rho - e sin(alpha)): its echo arrives as from a copy moved half the difference along the
    # ray (exact distances: the near-field term e^2 cos^2(alpha) / 2 rho, 0.03 rad of phase
    # over the paper's projector at 10 m, is kept)
    offset_x, offset_y = x - qx, y - qy
    path = np.sqrt(
        (offset_x[None, :] - centres[:, None] * c) ** 2
        + (offset_y[None, :] - centres[:, None] * s_) ** 2
        + height[None, :] ** 2
    )
    scale = 1.0 + (path - rho[None, :]) / (2.0 * rho[None, :])
    equivalent = (
        (across[None, :] * scale).ravel(),
        (line_height - radial[None, :] * scale).ravel(),
        np.broadcast_to(amplitude, scale.shape).ravel(),
    )
    return equivalent, xyz


PROJECTORS = ("carrier", "broadband")
"""How strip_scatterers applies the projector's pattern."""

PROJECTOR_SUBARRAYS = 8
"""Sub-arrays of the "broadband" projector (fewer where N_tx is not a multiple, see
_subarrays)."""


def _subarrays(transmit):
    """The parts of the "broadband" projector: the largest divisor of N_tx up to
    PROJECTOR_SUBARRAYS that leaves each part 2 elements at least (1: the whole array)."""
    n = transmit.n_elements
    return max(k for k in range(1, PROJECTOR_SUBARRAYS + 1) if n % k == 0 and n // k >= 2)


def gate_for(
    surface: SurfaceDomain,
    line_height: float,
    *,
    mode: str = "signal",
    margin: float = 1.15,
    **settings: Any,
) -> PingConfig:
    """A PingConfig whose range gate reaches the deepest point of ``surface`` at the fan's edge.

    max_range = margin H_max / cos(max ``abs(angle)``): echoes cut by the gate's end would
    give false soundings there. ``**settings``: other PingConfig fields.

    Parameters
    ----------
    surface : dyncov.SurfaceDomain
        The seabed, m; it must lie below the vehicles' plane.
    line_height : float
        z of the vehicles' plane, m.
    mode : str
        The ping mode (PingConfig.mode). Default "signal".
    margin : float
        Factor on the slant range to the deepest point at the fan's edge, dimensionless.
        Default 1.15.

    Returns
    -------
    PingConfig
        The configuration, with that max_range in m.
    """
    fan = PingConfig(mode=mode, **settings)
    deepest = line_height - float(np.min(surface.z))
    if not deepest > 0:
        raise SonarsimInputError(f"the surface must lie below the vehicles' plane {line_height} m")
    edge = max(abs(a) for a in fan.angles_deg[:2])
    return PingConfig(
        mode=mode, max_range=margin * deepest / math.cos(math.radians(edge)), **settings
    )


def planar_ping(
    surface: SurfaceDomain | Callable[[np.ndarray, np.ndarray], np.ndarray],
    position: ArrayLike,
    heading: float,
    line_height: float,
    *,
    config: PingConfig | None = None,
    receive: LineArray | None = None,
    transmit: LineArray | None = None,
    rng: np.random.Generator,
    allow_miss: bool = False,
    projector: str = "carrier",
    nulls: int = 1,
) -> PlanarPing:
    """Simulate and process one ping of a Mills-cross vehicle over a SurfaceDomain.

    Parameters
    ----------
    surface : dyncov.SurfaceDomain or callable
        The seabed, or a callable ``(x, y)`` -> z, m.
    position : array_like, shape (2,)
        (x, y) of the vehicle, m.
    heading : float
        The vehicle's heading psi, rad.
    line_height : float
        z of the vehicles' plane, m (above the seabed).
    config : PingConfig or None
        Default: mode "signal", the paper's peak detector, the range gate reaching the
        deepest point at the fan's edge (``gate_for``); needed when ``surface`` is a
        callable.
    receive : LineArray or None
        The across-track receiver (default: the paper's 40 elements at lambda/2).
    transmit : LineArray or None
        The along-track projector (default: the paper's 40 elements at lambda/2).
    rng : numpy.random.Generator
        Draws the speckle and the noise.
    allow_miss : bool
        True: a ping whose strip misses the surface (a vehicle beyond its edge, heading
        along it) has no soundings; False (the default): it raises.
    projector : {"carrier", "broadband"}
        As strip_scatterers's. Default "carrier".
    nulls : int
        As strip_scatterers's: the along-track extent, in nulls of the transmit beam.
        Default 1.

    Returns
    -------
    PlanarPing
        The ping's soundings, backscatter and steering angles.
    """
    receive = LineArray() if receive is None else receive
    transmit = LineArray() if transmit is None else transmit
    position = np.asarray(position, dtype=np.float64)
    if position.shape != (2,) or not np.all(np.isfinite(position)):
        raise SonarsimInputError(f"position must be two finite numbers (m), got {position!r}")
    if not (math.isfinite(heading) and math.isfinite(line_height)):
        raise SonarsimInputError("heading and line_height must be finite")
    elevation = surface if callable(surface) else elevation_on(surface)
    if config is None:
        if callable(surface):
            raise SonarsimInputError("config: needed when the surface is a function")
        config = gate_for(surface, line_height)
    equivalent, _ = strip_scatterers(
        elevation, position, heading, line_height, config=config, receive=receive,
        transmit=transmit, rng=rng, projector=projector, nulls=nulls,
    )  # fmt: skip
    if equivalent[0].size == 0:
        if allow_miss:
            nothing = np.empty(0)
            return PlanarPing(position.copy(), float(heading), np.empty((0, 3)), nothing, nothing)
        raise SonarsimInputError(
            f"no seabed within the range gate ({config.max_range} m) of the ping at {position}"
        )
    result = ping(equivalent, 0.0, line_height, config=config, array=receive, rng=rng)
    across, z = result.soundings()
    a = np.array([-math.sin(heading), math.cos(heading)])
    soundings = np.column_stack((position + across[:, None] * a, z))
    return PlanarPing(
        position.copy(), float(heading), soundings, result.triplets.strength.copy(),
        result.triplets.angle.copy(),
    )  # fmt: skip


def survey_pings(
    surface: SurfaceDomain,
    tracks: ArrayLike,
    headings: ArrayLike,
    line_height: float,
    *,
    every: int,
    config: PingConfig | None = None,
    receive: LineArray | None = None,
    transmit: LineArray | None = None,
    rng: np.random.Generator,
    beyond: str = "edge",
    progress: Callable[[int, int], object] | None = None,
    projector: str = "carrier",
    nulls: int = 1,
) -> list[PlanarPing]:
    """Ping each vehicle every ``every`` steps of recorded tracks.

    Parameters
    ----------
    surface : dyncov.SurfaceDomain
        The seabed, m.
    tracks : array_like, shape (K, N, 2)
        Recorded (x, y) of the N vehicles at the K steps, m.
    headings : array_like, shape (K, N)
        Their headings psi, rad.
    line_height : float
        z of the vehicles' plane, m (above the seabed).
    every : int
        Steps between pings, at least 1.
    config : PingConfig or None
        As planar_ping's (default: ``gate_for(surface, line_height)``).
    receive : LineArray or None
        As planar_ping's.
    transmit : LineArray or None
        As planar_ping's.
    rng : numpy.random.Generator
        Draws the speckle and the noise.
    beyond : str
        As elevation_on's: "edge" (the default) or "nothing".
    progress : callable or None
        ``progress(done, total)``, called after each step pinged, in pings (every vehicle
        pings once a step).
    projector : {"carrier", "broadband"}
        As strip_scatterers's. Default "carrier".
    nulls : int
        As strip_scatterers's. Default 1.

    Returns
    -------
    list of PlanarPing
        Step by step, vehicle by vehicle (no soundings where a strip misses the seabed).
    """
    tracks = np.asarray(tracks, dtype=np.float64)
    headings = np.asarray(headings, dtype=np.float64)
    if tracks.ndim != 3 or tracks.shape[2] != 2 or headings.shape != tracks.shape[:2]:
        raise SonarsimInputError("tracks must be (K, N, 2) and headings (K, N)")
    if not (isinstance(every, (int, np.integer)) and every >= 1):
        raise SonarsimInputError(f"every = {every!r}: must be an integer >= 1 (steps)")
    elevation = elevation_on(surface, beyond=beyond)
    config = gate_for(surface, line_height) if config is None else config
    pings = []
    steps = range(0, tracks.shape[0], every)
    for count, k in enumerate(steps):
        for i in range(tracks.shape[1]):
            pings.append(
                planar_ping(
                    elevation,
                    tracks[k, i],
                    float(headings[k, i]),
                    line_height,
                    config=config,
                    receive=receive,
                    transmit=transmit,
                    rng=rng,
                    allow_miss=True,
                    projector=projector,
                    nulls=nulls,
                )  # fmt: skip
            )
        if progress is not None:
            progress((count + 1) * tracks.shape[1], len(steps) * tracks.shape[1])
    return pings
