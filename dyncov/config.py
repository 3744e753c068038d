"""Controller settings of a coverage mission (validated on construction)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from dyncov.errors import DyncovInputError

TARGET_SELECTIONS = ("nearest", "fleet_aware")


def _require(condition, name, value, rule):
    if not condition:
        raise DyncovInputError(f"{name} = {value!r}: {rule}")


def _finite(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


@dataclass(frozen=True)
class ControllerConfig:
    """Settings of the switching coverage controller (paper §4; docs/model.md §3 for the defaults).

    Parameters
    ----------
    c_star : float, > 0
        Required effective coverage C* at every point (units of P; 6000 in the paper).
    exponent : float, > 1
        Penalty exponent n of h(x) = max(0, x)^n (2 in the paper).
    nominal_gain : float, > 0
        k_i of the nominal law (7), m/s per unit of the integral (0.05 in the paper).
    perturbation_gain : float, > 0
        k-bar_i of the perturbation law (8), 1/s (0.05 in the paper).
    max_speed : float or None
        Speed saturation ``|u_i| <= max_speed``, m/s; None runs the literal unsaturated laws.
    stall_speed : float, >= 0
        A nominal command slower than this, m/s, counts as stalled (docs/model.md §3).
    footprint_fraction : float in (0, 1)
        W_i = points whose coverage rate is at least this fraction of the sensor's peak rate
        (0.5: the -3 dB main lobe, ``|BP| >= Ns / sqrt 2``).
    target_selection : {"nearest", "fleet_aware"}
        "nearest": the paper's q*_i, the uncovered point nearest to vehicle i along the line.
        "fleet_aware": the nearest uncovered point not within claim_radius of another
        vehicle's position or target (falls back to "nearest" where none is left).
    claim_radius : float, >= 0
        Radius of the claims of "fleet_aware", m.
    time_step : float, > 0
        Forward-Euler step dt, s.
    duration : float, > time_step
        Simulated time limit, s; the run stops earlier when e = 0.
    line_start : float
        Start of the vehicles' line, m: the line is the segment [line_start, line_end];
        positions are kept on it.
    line_end : float, > line_start
        End of the vehicles' line, m.
    law : {"paper", "front", "lanes"}
        A row of dyncov.laws.LAW_TABLE (the fleet loop refuses any other name): "paper", laws
        (7) and (8) switched by the supervisor, as in the paper; "front", this project's
        coverage-front law (dyncov.laws.front), not the paper's, on a line; "lanes", the front
        law carried to the plane (dyncov.laws.lanes), on a SurfaceDomain only.
    coverage_margin : float in [0, 1]
        "front" aims at C* (1 + coverage_margin) while a point is open (a point counts as
        done at C*): the margin absorbs discretisation and a wrong seabed estimate.
    min_separation : float, >= 0
        "front": gaps between neighbours are never commanded below this, m.
    partition_interval : float, > 0
        "front": the least time, s, between two cuts of the sectors from P and the positions; a
        cut is made once it has passed and some vehicle's sector has no open point left (and
        at once when a vehicle fails). Every re-cut moves the boundaries a little, and a
        vehicle on its way to a boundary then chases it: 2 s re-cuts at fixed intervals gave
        N = 4 / 8 on the paper's scenario 1.04-1.06x / 1.11-1.25x the LP limit, 0.1 s re-cuts
        1.03-1.10x / 1.16-1.32x.
    failures : tuple of (int, float)
        (vehicle index, time in s) pairs: vehicles lost at those times, from then on they
        neither move nor cover.
    stalls : tuple of (int, float, float)
        (vehicle index, start in s, end in s) triples, start < end: the vehicle holds still
        from start until end (its commands are zero; its sensor still pings where it sits),
        then moves on. The windows of one vehicle must not overlap.
    """

    c_star: float = 6000.0
    exponent: float = 2.0
    nominal_gain: float = 0.05
    perturbation_gain: float = 0.05
    max_speed: float | None = 2.0
    stall_speed: float = 1e-3
    footprint_fraction: float = 0.5
    target_selection: str = "nearest"
    claim_radius: float = 1.0
    time_step: float = 0.01
    duration: float = 1200.0
    line_start: float = -10.0
    line_end: float = 10.0
    law: str = "paper"
    coverage_margin: float = 0.01
    min_separation: float = 0.2
    partition_interval: float = 2.0
    failures: tuple[tuple[int, float], ...] = ()
    stalls: tuple[tuple[int, float, float], ...] = ()

    def __post_init__(self):
        _require(
            isinstance(self.law, str) and bool(self.law),
            "law",
            self.law,
            "must be the name of a law (dyncov.laws.LAW_TABLE; the fleet loop checks it)",
        )
        _require(
            _finite(self.coverage_margin) and 0 <= self.coverage_margin <= 1,
            "coverage_margin",
            self.coverage_margin,
            "must be in [0, 1]",
        )
        _require(
            _finite(self.min_separation) and self.min_separation >= 0,
            "min_separation",
            self.min_separation,
            "must be >= 0 m",
        )
        _require(
            _finite(self.partition_interval) and self.partition_interval > 0,
            "partition_interval",
            self.partition_interval,
            "must be > 0 s",
        )
        for failure in self.failures:
            ok = (
                isinstance(failure, tuple)
                and len(failure) == 2
                and isinstance(failure[0], int)
                and not isinstance(failure[0], bool)
                and failure[0] >= 0
                and _finite(failure[1])
                and failure[1] >= 0
            )
            _require(
                ok, "failures", self.failures, "must be (vehicle index >= 0, time >= 0 s) pairs"
            )
        rule = "must be (vehicle index >= 0, start >= 0 s, end > start s) triples"
        for stall in self.stalls:
            ok = (
                isinstance(stall, tuple)
                and len(stall) == 3
                and isinstance(stall[0], int)
                and not isinstance(stall[0], bool)
                and stall[0] >= 0
                and _finite(stall[1])
                and _finite(stall[2])
                and 0 <= stall[1] < stall[2]
            )
            _require(ok, "stalls", self.stalls, rule)
        for vehicle in {stall[0] for stall in self.stalls}:
            windows = sorted(stall[1:] for stall in self.stalls if stall[0] == vehicle)
            overlapping = any(b[0] < a[1] for a, b in zip(windows, windows[1:], strict=False))
            _require(not overlapping, "stalls", self.stalls, f"vehicle {vehicle}'s windows overlap")
        _require(_finite(self.c_star) and self.c_star > 0, "c_star", self.c_star, "must be > 0")
        _require(
            _finite(self.exponent) and self.exponent > 1, "exponent", self.exponent, "must be > 1"
        )
        for name in ("nominal_gain", "perturbation_gain"):
            value = getattr(self, name)
            _require(_finite(value) and value > 0, name, value, "must be > 0")
        _require(
            self.max_speed is None or (_finite(self.max_speed) and self.max_speed > 0),
            "max_speed",
            self.max_speed,
            "must be > 0 m/s (or None for the unsaturated laws)",
        )
        _require(
            _finite(self.stall_speed) and self.stall_speed >= 0,
            "stall_speed",
            self.stall_speed,
            "must be >= 0 m/s",
        )
        _require(
            _finite(self.footprint_fraction) and 0 < self.footprint_fraction < 1,
            "footprint_fraction",
            self.footprint_fraction,
            "must be in (0, 1); 0.5 is the -3 dB main lobe",
        )
        _require(
            self.target_selection in TARGET_SELECTIONS,
            "target_selection",
            self.target_selection,
            f"must be one of {', '.join(TARGET_SELECTIONS)}",
        )
        _require(
            _finite(self.claim_radius) and self.claim_radius >= 0,
            "claim_radius",
            self.claim_radius,
            "must be >= 0 m",
        )
        _require(
            _finite(self.time_step) and self.time_step > 0,
            "time_step",
            self.time_step,
            "must be > 0 s",
        )
        _require(
            _finite(self.duration) and self.duration > self.time_step,
            "duration",
            self.duration,
            "must be longer than time_step",
        )
        _require(
            _finite(self.line_start) and _finite(self.line_end) and self.line_end > self.line_start,
            "line_end",
            self.line_end,
            f"must be finite and greater than line_start = {self.line_start!r}",
        )
