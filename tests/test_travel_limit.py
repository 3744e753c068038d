"""The travel-aware limit against closed forms: a box sensor (rate 1 within w of a point,
0 beyond), ground to cover far from where the vehicles start, times from geometry."""

import numpy as np
import pytest

from dyncov import ControllerConfig, Domain
from dyncov.dose import travel_aware_limit
from dyncov.errors import DyncovInputError

HALF_WIDTH = 1.0 + 1e-9  # m: the box reaches 1 m either side (the tolerance for rounding)


class BoxSensor:
    peak_rate = 1.0

    def evaluate(self, vehicle_x, point_x, point_z, *, out_rate, out_rate_gradient):
        out_rate[:] = np.abs(vehicle_x[:, None] - point_x[None, :]) <= HALF_WIDTH
        out_rate_gradient[:] = 0.0


def ground(first, last):
    """A domain on x in [0, 20] m whose points need dose only on [first, last]."""
    x = np.linspace(0.0, 20.0, 2001)
    return Domain(x, np.zeros_like(x), density=((x >= first) & (x <= last)).astype(float))


CONFIG = ControllerConfig(c_star=5.0, max_speed=1.0, line_start=0.0, line_end=20.0)


@pytest.mark.parametrize(
    ("starts", "expected"),
    [
        # one vehicle 12 m short of the nearest position that sees all of [14, 15]: 12 s of
        # travel, then C* / rate = 5 s of dwell
        ((2.0,), 12.0 + 5.0),
        # two: the second arrives at 11 s, the first at 12 s; (T - 11) + (T - 12) = 5
        ((2.0, 3.0), 14.0),
        # already there: no travel, the transit-free limit
        ((14.5,), 5.0),
    ],
)
def test_travel_then_dwell_from_geometry(starts, expected):
    limit = travel_aware_limit(ground(14.0, 15.0), BoxSensor(), CONFIG, starts)
    forgiven = limit.slot + 0.025  # up to one slot of travel and half a grid spacing at 1 m/s
    assert expected - forgiven - 1e-6 <= limit.time <= expected + 1e-6
    assert limit.lp_time == pytest.approx(5.0 / len(starts), rel=1e-9)
    assert limit.time >= limit.lp_time


def test_a_finer_slot_is_tighter_and_the_start_time_and_delivered_dose_count():
    domain = ground(14.0, 15.0)
    coarse = travel_aware_limit(domain, BoxSensor(), CONFIG, [2.0], slot=1.0)
    fine = travel_aware_limit(domain, BoxSensor(), CONFIG, [2.0], slot=0.1)
    assert coarse.time <= fine.time <= 17.0 + 1e-6 and 17.0 - fine.time <= 0.1 + 0.025 + 1e-6
    # 3 s already delivered everywhere, the fleet at x = 2 m at t = 4 s: 12 s + 2 s after it
    later = travel_aware_limit(
        domain, BoxSensor(), CONFIG, [2.0], start_time=4.0,
        delivered=np.full(domain.x.shape, 3.0), slot=0.1,
    )  # fmt: skip
    assert 4.0 + 14.0 - 0.125 - 1e-6 <= later.time <= 4.0 + 14.0 + 1e-6


def test_bad_input_is_named():
    domain = ground(14.0, 15.0)
    with pytest.raises(DyncovInputError, match="start_positions"):
        travel_aware_limit(domain, BoxSensor(), CONFIG, [2.0, np.nan])
    with pytest.raises(DyncovInputError, match="slot = -1"):
        travel_aware_limit(domain, BoxSensor(), CONFIG, [2.0], slot=-1.0)
    unsaturated = ControllerConfig(c_star=5.0, max_speed=None, line_start=0.0, line_end=20.0)
    with pytest.raises(DyncovInputError, match="max_speed = None"):
        travel_aware_limit(domain, BoxSensor(), unsaturated, [2.0])
