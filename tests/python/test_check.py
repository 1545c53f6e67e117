"""mission.check judges any (n, 3) array; the broken cases are built with this test's own
arithmetic (a waypoint pushed under the analytic ground, samples flown too fast)."""

import numpy as np
import pytest

import uavplan

FLAT = {
    "format_version": 1,
    "name": "flat-check",
    "map": {"bounds": {"x_min_m": 0, "x_max_m": 3000, "y_min_m": 0, "y_max_m": 2000},
            "resolution_m": 20, "horizontal_unit_m": 100,
            "buildings": [{"name": "tower", "x_m": 1500, "y_m": 1000, "width_m": 200, "depth_m": 200,
                           "height_m": 150}]},
    "vehicle": {"speed_mps": 20, "max_turn_deg": 60, "max_climb_deg": 30, "min_leg_length_m": 150,
                "min_clearance_m": 40, "max_range_factor": 2.0,
                "ceiling": {"reference": "above_datum", "value_m": 400}},
    "start": {"x_m": 200, "y_m": 1000, "z_m": 100},
    "goal": {"x_m": 2800, "y_m": 1000, "z_m": 100},
}


def test_a_plans_waypoints_pass_and_one_pushed_into_the_tower_fails_there():
    mission = uavplan.Mission(FLAT)
    plan = mission.plan()
    assert plan.feasible
    ok = mission.check(plan.waypoints)
    assert ok.feasible and ok.violations == [] and ok.cost == pytest.approx(plan.cost, rel=1e-12)
    # Straight through the tower's middle at 100 m: its roof is 150 m, so this line is
    # 50 m inside it by the test's own arithmetic.
    through = np.array([[200.0, 1000.0, 100.0], [1500.0, 1000.0, 100.0], [2800.0, 1000.0, 100.0]])
    bad = mission.check(through)
    assert not bad.feasible
    kinds = {v.kind for v in bad.violations}
    assert "clearance" in kinds, kinds
    hit = [v for v in bad.violations if v.kind == "clearance"]
    # Reported where it is: on the legs whose x range covers the tower (1400-1600 m).
    for v in hit:
        x, y, z = v.where
        assert 1400 - 25 - 1 <= x <= 1600 + 25 + 1 and abs(y - 1000) <= 126, v.where
        assert v.amount >= 150 + 40 - 100 - 1e-6


def test_a_flown_track_is_checked_for_speed_when_it_has_times():
    mission = uavplan.Mission(FLAT)
    flight = mission.fly(seed=1)
    assert flight.feasible
    cols = flight.trajectory_columns
    xyz = flight.trajectory[:, :3]
    t = flight.trajectory[:, cols.index("t")]
    assert mission.check(xyz, model="flown", times=t).feasible
    # The same samples in half the time: twice the vehicle's 20 m/s.
    fast = mission.check(xyz, model="flown", times=t / 2)
    assert not fast.feasible
    assert any(v.kind == "speed" for v in fast.violations)


def test_points_that_are_not_n_by_3_are_refused_by_name():
    mission = uavplan.Mission(FLAT)
    with pytest.raises(uavplan.InputError) as e:
        mission.check(np.zeros((4, 2)))
    assert e.value.field == "points" and "(n, 3)" in e.value.reason
    with pytest.raises(uavplan.InputError) as e:
        mission.check([[0, 0, 0]], model="wobbly")
    assert e.value.field == "model"
    nan = mission.check([[200, 1000, 100], [np.nan, 1000, 100], [2800, 1000, 100]])
    assert not nan.feasible and any(v.kind == "non_finite" for v in nan.violations)
