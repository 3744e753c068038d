"""How a mission reports its progress: the coverage loop's simulated time and error, and the
stages after it (a check, a bound, the pings). Missions never draw bars themselves: the
caller (sonarsim.workflow, a notebook) decides how to show them."""

from collections.abc import Callable
from typing import Protocol


class MissionProgress(Protocol):
    """What a mission calls while it runs (every method optional to implement as a no-op)."""

    def coverage(self, time_s: float, error: float) -> None:
        """The coverage loop reached simulated time ``time_s`` (s) with normalised error
        ``error`` (every few hundred steps, and at the last).

        Parameters
        ----------
        time_s : float
            The simulated time reached, s.
        error : float
            The normalised coverage error e(t), 1 at the start and 0 once covered.
        """

    def stage(self, name: str, done: int, total: int) -> None:
        """Stage ``name`` (e.g. "pings") has done ``done`` of ``total`` units.

        Parameters
        ----------
        name : str
            The stage, e.g. "pings", "coverage on the full model", "dual dwell-time bound".
        done : int
            Units done so far.
        total : int
            Units in the stage.
        """


class _Silent:
    def coverage(self, time_s, error):
        pass

    def stage(self, name, done, total):
        pass


class _CoverageOnly(_Silent):
    def __init__(self, callback):
        self.callback = callback

    def coverage(self, time_s, error):
        self.callback(time_s, error)


def as_progress(
    progress: Callable[[float, float], object] | MissionProgress | None,
) -> MissionProgress:
    """A MissionProgress from what a caller passed: None (silent), a callable
    ``(time_s, error)`` (the coverage loop only), or a MissionProgress.

    Parameters
    ----------
    progress : callable or MissionProgress or None
        None (silent), a callable ``(time_s, error)`` (s, normalised e) called by the
        coverage loop only, or an object with ``coverage`` and ``stage``.

    Returns
    -------
    MissionProgress
        ``progress`` itself when it has both methods, else a wrapper.

    Raises
    ------
    TypeError
        ``progress`` is none of these.
    """
    if progress is None:
        return _Silent()
    if hasattr(progress, "coverage") and hasattr(progress, "stage"):
        return progress
    if callable(progress):
        return _CoverageOnly(progress)
    raise TypeError(
        f"progress = {progress!r}: must be None, a callable (time_s, error) or an object with "
        "coverage(time_s, error) and stage(name, done, total)"
    )
