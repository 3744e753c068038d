"""How long runs show their progress on standard error, one policy for the line, the plane and
sweeps: a tqdm bar in a terminal; anywhere else (a log file, CI, nohup) one plain line when a
stage starts, at most one every LINE_INTERVAL s while it runs, and one when it ends, so that a
log holds no long silence and no flood of bar redraws."""

from __future__ import annotations

import sys
import threading
import time
from collections.abc import Callable
from typing import TextIO

from tqdm.auto import tqdm

LINE_INTERVAL = 10.0
"""s between two progress lines of one stage when standard error is not a terminal."""
ETA_FROM = 0.05
"""The coverage bar shows a time left once this fraction of the way to e = 0 is behind it
(before, the extrapolation from the first steps can read years)."""


def _clock(seconds):
    seconds = int(seconds)
    return f"{seconds // 3600}:{seconds // 60 % 60:02d}:{seconds % 60:02d}"


class MissionDisplay:
    """A mission's progress (a sonarsim.missions.MissionProgress) on standard error.

    Parameters
    ----------
    name : str
        What runs, at the start of every bar and line (e.g. "paper seed 0").
    duration : float
        The mission's time limit, s (the coverage loop's simulated time runs up to it).
    enabled : bool
        Show anything at all.
    stream : file or None
        Where to write (None: standard error).
    clock : callable
        Seconds, monotonic (time.monotonic; a test gives its own).
    """

    def __init__(
        self,
        name: str,
        duration: float,
        *,
        enabled: bool = True,
        stream: TextIO | None = None,
        clock: Callable[[], float] = time.monotonic,
    ):
        self.name, self.duration, self.enabled = name, duration, enabled
        self.stream = sys.stderr if stream is None else stream
        self.terminal = enabled and hasattr(self.stream, "isatty") and self.stream.isatty()
        self.clock = clock
        self.started = clock()
        self.last_line = {}
        self.pending = {}
        self.bars = {}
        self.current = None
        self._line(None, "starting (kernels compile on first use unless cached)", force=True)
        if self.terminal:
            self.bars["coverage"] = tqdm(
                total=1.0, desc=f"{name} (compiling kernels unless cached)", file=self.stream,
                bar_format="{desc}: {percentage:3.0f}% of the way to e = 0 |{bar}| "
                "[{elapsed}{postfix}]",
            )  # fmt: skip

    def _line(self, stage, message, *, force=False):
        """Write ``message`` as one line unless a line of ``stage`` went out less than
        LINE_INTERVAL s ago (``force``: write it anyway)."""
        if not self.enabled or self.terminal:
            return
        now = self.clock()
        if not force and now - self.last_line.get(stage, -1e300) < LINE_INTERVAL:
            self.pending[stage] = message  # said at close if nothing newer is
            return
        self.last_line[stage] = now
        self.pending.pop(stage, None)
        print(f"{self.name}: {message} [{_clock(now - self.started)}]", file=self.stream,
              flush=True)  # fmt: skip

    def coverage(self, time_s: float, error: float) -> None:
        """The coverage loop reached ``time_s`` (s) with normalised error ``error``.

        Parameters
        ----------
        time_s : float
            The simulated time reached, s.
        error : float
            The normalised coverage error e(t).
        """
        fraction = min(1.0, max(0.0, 1.0 - error))
        elapsed = self.clock() - self.started
        left = ""
        if fraction >= ETA_FROM and fraction < 1.0:
            left = f", ~{_clock(elapsed * (1.0 - fraction) / fraction)} left"
        detail = f"t = {time_s:.0f}/{self.duration:g} s, e = {error:.4f}{left}"
        if self.terminal:
            bar = self.bars["coverage"]
            if bar.n == 0:
                bar.set_description_str(self.name, refresh=False)
            bar.set_postfix_str(detail, refresh=False)
            bar.update(fraction - bar.n)
        else:
            done = error == 0.0
            message = f"coverage {100 * fraction:.0f}% of the way to e = 0, {detail}"
            self._line("coverage", message + (" (covered)" if done else ""), force=done)

    def stage(self, name: str, done: int, total: int) -> None:
        """Stage ``name`` has done ``done`` of ``total`` units.

        Parameters
        ----------
        name : str
            The stage, e.g. "pings".
        done : int
            Units done so far.
        total : int
            Units in the stage.
        """
        first = name != self.current
        self.current = name
        if self.terminal:
            if first:
                for bar in self.bars.values():
                    bar.close()
                self.bars[name] = tqdm(total=total, desc=f"{self.name}: {name}", file=self.stream)
            bar = self.bars[name]
            bar.total = total
            bar.update(done - bar.n)
        else:
            self._line(name, f"{name}: {done} of {total}", force=first or done >= total)

    def close(self) -> None:
        """Close the bars (a terminal) and note the end (a log)."""
        for bar in self.bars.values():
            bar.close()
        for stage, message in list(self.pending.items()):  # each stage's last word
            self._line(stage, message, force=True)
        self._line(None, "done", force=True)


class CountDisplay:
    """Units of work done out of a total (a sweep's runs), by the same policy.

    Parameters
    ----------
    name : str
        What is counted, e.g. "sweep".
    total : int
        Units to do.
    unit : str
        The unit's name, e.g. "run".
    enabled : bool
        Show anything at all.
    stream : file or None
        Where to write (None: standard error).
    clock : callable
        Seconds, monotonic.
    interval : float
        s between two lines while work goes on (LINE_INTERVAL).
    """

    def __init__(
        self,
        name: str,
        total: int,
        *,
        unit: str,
        enabled: bool = True,
        stream: TextIO | None = None,
        clock: Callable[[], float] = time.monotonic,
        interval: float = LINE_INTERVAL,
    ):
        self.name, self.total, self.unit = name, total, unit
        self.interval = interval
        self.stream = sys.stderr if stream is None else stream
        self.enabled = enabled
        self.terminal = enabled and hasattr(self.stream, "isatty") and self.stream.isatty()
        self.clock = clock
        self.started = self.last = clock()
        self.done = 0
        self.bar = None
        self.lock = threading.Lock()
        self.stopped = threading.Event()
        self.heartbeat = None
        if self.terminal:
            self.bar = tqdm(total=total, desc=name, unit=unit, file=self.stream)
        elif enabled:
            self._line()
            # a unit can take longer than the interval (a sweep's first runs compile the
            # kernels): say that work goes on, so that a log is never silent for long
            self.heartbeat = threading.Thread(target=self._beat, daemon=True)
            self.heartbeat.start()

    def _beat(self):
        while not self.stopped.wait(self.interval / 4):
            if self.clock() - self.last >= self.interval:
                self._line(", still working")

    def _line(self, note=""):
        if self.enabled:
            with self.lock:
                self.last = self.clock()
                elapsed = _clock(self.last - self.started)
                print(f"{self.name}: {self.done} of {self.total} {self.unit}s done{note} "
                      f"[{elapsed}]", file=self.stream, flush=True)  # fmt: skip

    def update(self, count: int = 1) -> None:
        """``count`` more units are done.

        Parameters
        ----------
        count : int
            Units just finished.
        """
        self.done += count
        if self.bar is not None:
            self.bar.update(count)
        elif self.done >= self.total or self.clock() - self.last >= self.interval:
            self._line()

    def close(self) -> None:
        """Close the bar, or stop the log's heartbeat."""
        if self.bar is not None:
            self.bar.close()
        self.stopped.set()
        if self.heartbeat is not None:
            self.heartbeat.join()
