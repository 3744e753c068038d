"""The lane-speed programme (dyncov.dose.lane_programme) and the planned lawnmower that flies it:
its plan checked with the full sensor model on a track stepped in the test, its step speeds
against arithmetic, its time against the planar dwell-time limit (a lane plan is one of the
plans that limit ranges over) and its makespan blocks."""

import numpy as np
import pytest

import dyncov
from dyncov.dose.lane_programme import LaneProgramme, lane_programme
from dyncov.dose.lanes import LaneDose
from dyncov.errors import DyncovInputError
from sonarsim.coverage.mills_cross import MillsCrossSensor
from sonarsim.seabed.surfaces import analytic_surface

HEIGHT = 30.0
C_STAR = 6000.0


def test_step_speed_follows_the_plan_across_column_edges():
    """Columns [0, 1] at 1 s/m and [1, 2] at 4 s/m; a 0.3 s step from x = 0.9 goes 0.1 m in
    0.1 s, then 0.2 s at 0.25 m/s: 0.15 m, 0.5 m/s. Backwards from 1.1: 0.3 s at 0.25 m/s,
    0.075 m. Beyond the range: the end column's speed."""
    plan = LaneProgramme(
        column_edges=np.array([0.0, 1.0, 2.0]),
        inverse_speed=np.array([[1.0, 4.0]]),
        lane_time=np.array([5.0]),
        total_time=5.0,
        scale=1.0,
        least_ratio=1.0,
    )
    assert plan.step_speed(0, 0.9, 1.0, 0.3) == pytest.approx(0.5)
    assert plan.step_speed(0, 1.1, -1.0, 0.3) == pytest.approx(0.25)
    assert plan.step_speed(0, 2.5, 1.0, 0.3) == pytest.approx(0.25)
    assert plan.step_speed(0, -0.5, -1.0, 0.3) == pytest.approx(1.0)
    # stepping a whole lane takes its planned time to within a step
    x, steps = 0.0, 0
    while x < 2.0:
        x += 0.01 * plan.step_speed(0, x, 1.0, 0.01)
        steps += 1
    assert steps * 0.01 == pytest.approx(5.0, abs=0.011)


@pytest.fixture(scope="module")
def seamount_plan():
    """A 6 m seamount survey (0.25 m cells), lanes 1 m apart over the surface's y, swept over
    x in [-8, 8]: the least-total-time programme."""
    axis = np.arange(-3.0, 3.001, 0.25)
    surface = analytic_surface("seamount", axis, axis, elevation=5.0, height=3.0, width=1.5)
    sensor = MillsCrossSensor(line_height=HEIGHT)
    dose = LaneDose(sensor, 0.5)
    lane_y = np.arange(-3.0, 3.001, 1.0)
    depth = HEIGHT - surface.z
    plan = lane_programme(dose, lane_y, axis, axis, depth, C_STAR, 2.0, (-8.0, 8.0))
    return surface, sensor, dose, lane_y, depth, plan


def test_the_plan_flown_delivers_c_star_on_the_full_model(seamount_plan):
    """Every lane stepped at its plan (0.02 s steps, heading along x) and the dose summed by
    the full Mills-cross model at every grid point: at least C* less the table's and the
    steps' error (1 %), and the flight takes the programme's time."""
    surface, sensor, _, lane_y, _, plan = seamount_plan
    assert plan.scale == pytest.approx(1.0, abs=1e-6) and plan.least_ratio >= 1.0 - 1e-9
    dt, track = 0.02, []
    for lane, y in enumerate(lane_y):
        x = -8.0
        while x < 8.0:
            track.append((x, y))
            x += dt * plan.step_speed(lane, x, 1.0, dt)
    track = np.array(track)
    dose = sensor.track_coverage(track[:, None, :], np.zeros((len(track), 1)), dt, surface.points)
    assert dose.min() >= 0.99 * C_STAR
    assert len(track) * dt == pytest.approx(plan.total_time, rel=0.01)
    assert np.all(plan.inverse_speed >= 1.0 / 2.0 - 1e-12)


def test_the_plan_is_no_faster_than_the_dwell_time_limit(seamount_plan):
    """Sweeping lanes is one way of dwelling: the planar dwell-time LP (one vehicle, any
    position and heading over the same area) is a lower bound on the programme's total."""
    from dyncov.dose.plane import planar_dwell_time_limit

    surface, sensor, _, _, _, plan = seamount_plan
    limit = planar_dwell_time_limit(
        surface, sensor, 1, C_STAR, (-8.0, 8.0, -8.0, 8.0), position_spacing=0.5,
        point_stride=2, headings=4, check_headings=8,
    )  # fmt: skip
    assert limit.time <= plan.total_time


def test_blocks_balance_the_makespan(seamount_plan):
    """Lanes in two blocks of 3 and 4: the longest block's time is at most the least-total
    plan's longest block, and no shorter than half the least total."""
    _, _, dose, lane_y, depth, plan = seamount_plan
    axis = np.arange(-3.0, 3.001, 0.25)
    blocks = np.array([0, 0, 0, 1, 1, 1, 1])
    balanced = lane_programme(dose, lane_y, axis, axis, depth, C_STAR, 2.0, (-8.0, 8.0),
                              blocks=blocks)  # fmt: skip
    longest = max(balanced.lane_time[blocks == b].sum() for b in (0, 1))
    unbalanced = max(plan.lane_time[blocks == b].sum() for b in (0, 1))
    assert longest <= unbalanced * (1 + 1e-6)
    assert longest >= 0.5 * plan.total_time * (1 - 1e-6)


def test_lane_programme_names_a_bad_input(seamount_plan):
    _, _, dose, lane_y, depth, _ = seamount_plan
    axis = np.arange(-3.0, 3.001, 0.25)
    with pytest.raises(DyncovInputError, match="depth has shape"):
        lane_programme(dose, lane_y, axis, axis, depth[:-1], C_STAR, 2.0, (-8.0, 8.0))
    with pytest.raises(DyncovInputError, match="sweep_range"):
        lane_programme(dose, lane_y, axis, axis, depth, C_STAR, 2.0, (-2.0, 8.0))
    with pytest.raises(DyncovInputError, match="max_speed"):
        lane_programme(dose, lane_y, axis, axis, depth, C_STAR, float("nan"), (-8.0, 8.0))
    bad = depth.copy()
    bad[3, 4] = np.nan
    with pytest.raises(DyncovInputError, match="depth must be finite"):
        lane_programme(dose, lane_y, axis, axis, bad, C_STAR, 2.0, (-8.0, 8.0))
    with pytest.raises(DyncovInputError, match="blocks"):
        lane_programme(dose, lane_y, axis, axis, depth, C_STAR, 2.0, (-8.0, 8.0),
                       blocks=np.zeros(3))  # fmt: skip


def test_planned_lawnmower_flies_whole_lane_blocks_for_two_vehicles():
    """Two vehicles over the 6 m seamount: the lane count is a multiple of 2, the blocks are
    the programme's, and the mission covers the true surface (the full model on the recorded
    tracks) keeping d_min."""
    from dyncov.motion import PlaneWorkspace

    axis = np.arange(-3.0, 3.001, 0.25)
    surface = analytic_surface("seamount", axis, axis, elevation=5.0, height=3.0, width=1.5)
    sensor = MillsCrossSensor(line_height=HEIGHT)
    config = dyncov.ControllerConfig(duration=2000.0, time_step=0.05, law="lanes")
    initial = np.array([[-2.5, -2.0], [2.0, 2.5]])
    history = dyncov.simulate_lawnmower(
        surface, sensor, config, initial, workspace=PlaneWorkspace(margin=2.0)
    )
    assert history.time_to_cover is not None
    dose = sensor.track_coverage(
        history.positions[:-1], history.headings[:-1], config.time_step, surface.points
    )
    assert dose.min() >= C_STAR * (1 - 1e-9)
    assert history.separation.min() >= 2.0
