"""The coverage a planar mission delivered, on the full sensor model, from its recorded tracks:
the check from outside the controller (which credits the windowed Mills cross, never more
than the full model).

The full model costs one rate per step, vehicle and point (some 30-40 ns each on one core of
this project's 2-core machine), so a 100 m survey at 0.25 m cells (16 vehicles, 11,000 steps,
160,801 points: 2.8e10 rates) would take most of an hour. Above a budget of rates the check is
made where it matters and on a random sample: the points the controller credited least, and
points drawn at random.
"""

from dataclasses import dataclass

import numpy as np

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
    points : ndarray of int, sorted, the grid indices checked (every one when ``complete``)
    coverage : ndarray, shape (M,), P of the full model there, NaN at the points not checked
    complete : bool, every point checked
    """

    points: np.ndarray
    coverage: np.ndarray
    complete: bool

    def least(self, c_star):
        """The least checked P / C*."""
        return float(np.min(self.coverage[self.points]) / c_star)

    def description(self):
        """What was checked, in words."""
        if self.complete:
            return f"all {self.points.size:,} points"
        return (
            f"{self.points.size:,} points ({CHECK_LOWEST:,} least credited, {CHECK_RANDOM:,} "
            "at random)"
        )


def check_coverage(sensor, history, surface, time_step, *, rng, budget=FULL_CHECK_RATES,
                   progress=None):  # fmt: skip
    """The full model's coverage of ``history``'s recorded tracks on ``surface``.

    Parameters
    ----------
    sensor : MillsCrossSensor, the full model (its ``full_model()``)
    history : dyncov.CoverageHistory of a planar run (positions (T, N, 2), headings (T, N))
    surface : dyncov.SurfaceDomain
    time_step : float, s
    rng : numpy.random.Generator, draws the random sample
    budget : float, rates (steps x vehicles x points) up to which every point is checked
    progress : callable(done, total) or None, as MillsCrossSensor.track_coverage's

    Returns
    -------
    CoverageCheck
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
