"""The coverage a planar mission delivered, on the full sensor model, from its recorded tracks:
the check from outside the controller (which credits the windowed Mills cross, never more
than the full model).

The full model costs one rate per step, vehicle and point (some 30-40 ns each on one core of
this project's 2-core machine), so a 100 m survey at 0.25 m cells (16 vehicles, 11,000 steps,
160,801 points: 2.8e10 rates) would take most of an hour. Above a budget of rates the check is
made where it matters and on a random sample: the points the controller credited least, and
points drawn at random.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from dyncov.fleet import CoverageHistory
    from dyncov.surface import SurfaceDomain
    from sonarsim.coverage.mills_cross import MillsCrossSensor

FULL_CHECK_RATES = 3e9
"""Steps x vehicles x points up to which every point is checked (about a minute on 2 cores)."""
CHECK_LOWEST = 1000
"""Sampled check: the points the controller credited least."""
CHECK_RANDOM = 4000
"""Sampled check: points drawn uniformly at random (without replacement)."""


@dataclass(frozen=True)
class CoverageCheck:
    """The full model's coverage at the checked points.

    Attributes
    ----------
    points : ndarray of int
        The grid indices checked, sorted (every one when ``complete``).
    coverage : ndarray, shape (M,)
        P of the full model there (in the units of R times s), NaN at the points not checked.
    complete : bool
        Every point checked.
    """

    points: np.ndarray
    coverage: np.ndarray
    complete: bool

    def least(self, c_star: float) -> float:
        """The least checked P / C*.

        Parameters
        ----------
        c_star : float
            C*, the coverage each point must reach (in the units of P).

        Returns
        -------
        float
            The least P / C* over the checked points, dimensionless.
        """
        return float(np.min(self.coverage[self.points]) / c_star)

    def description(self) -> str:
        """What was checked, in words.

        Returns
        -------
        str
            E.g. "all 160,801 points", or how many were checked and how they were chosen.
        """
        if self.complete:
            return f"all {self.points.size:,} points"
        return (
            f"{self.points.size:,} points ({CHECK_LOWEST:,} least credited, {CHECK_RANDOM:,} "
            "at random)"
        )


def check_coverage(
    sensor: MillsCrossSensor,
    history: CoverageHistory,
    surface: SurfaceDomain,
    time_step: float,
    *,
    rng: np.random.Generator,
    budget: float = FULL_CHECK_RATES,
    progress: Callable[[int, int], object] | None = None,
) -> CoverageCheck:
    """The full model's coverage of ``history``'s recorded tracks on ``surface``.

    Parameters
    ----------
    sensor : MillsCrossSensor
        The full model (its ``full_model()``).
    history : dyncov.CoverageHistory
        A planar run's (positions (T, N, 2) m, headings (T, N) rad).
    surface : dyncov.SurfaceDomain
        The seabed the run covered, m.
    time_step : float
        The run's time step, s.
    rng : numpy.random.Generator
        Draws the random sample.
    budget : float
        Rates (steps x vehicles x points) up to which every point is checked (default
        FULL_CHECK_RATES, 3e9).
    progress : callable or None
        ``progress(done, total)``, as MillsCrossSensor.track_coverage's.

    Returns
    -------
    CoverageCheck
        The full model's coverage at the checked points.
    """
    tracks, headings = history.positions[:-1], history.headings[:-1]
    rates = tracks.shape[0] * tracks.shape[1] * surface.size
    if rates <= budget:
        chosen = np.arange(surface.size)
    else:
        lowest = np.argsort(history.coverage)[:CHECK_LOWEST]
        sample = rng.choice(surface.size, min(CHECK_RANDOM, surface.size), replace=False)
        chosen = np.union1d(lowest, sample)
    coverage = np.full(surface.size, np.nan)
    coverage[chosen] = sensor.track_coverage(
        tracks, headings, time_step, surface.points[chosen], progress=progress
    )
    return CoverageCheck(chosen, coverage, chosen.size == surface.size)
