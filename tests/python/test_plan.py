"""Through Python the paper scenes' plans are the command line's, to the last digit."""

import numpy as np
import pytest

import uavplan
from conftest import SCENARIOS, read_csv, read_json


@pytest.mark.parametrize("scene", ["paper-mountain", "paper-urban"])
def test_the_plan_is_the_command_lines_to_the_last_digit(scene, cli, tmp_path):
    cli("plan", SCENARIOS / f"{scene}.yaml", "--out", tmp_path)
    csv = read_csv(tmp_path / "trajectory.csv")
    metrics = read_json(tmp_path / "metrics.json")

    plan = uavplan.Mission(str(SCENARIOS / f"{scene}.yaml")).plan()
    assert plan.feasible and plan.violations == []
    expected = np.column_stack([csv["x"], csv["y"], csv["z"]])
    assert plan.waypoints.shape == expected.shape
    assert np.array_equal(plan.waypoints, expected)  # the CSV writes round-trip digits
    assert plan.cost == metrics["result"]["cost"]["cost_j"]
    assert plan.cost_terms == {"J": plan.cost, "length_m": metrics["result"]["cost"]["length_m"],
                               "exposure_m": metrics["result"]["cost"]["exposure_m"]}
    assert plan.metrics["cost"] == metrics["result"]["cost"]
    assert plan.metrics["verdict"] == metrics["result"]["verdict"]


def test_every_planner_by_name_with_its_options():
    mission = uavplan.Mission("paper-urban")
    for name in uavplan.planners():
        if name == "grid-astar":
            plan = mission.plan(name, horizontal_cell_m=50, time_budget_s=60)
        else:
            plan = mission.plan(name)
        assert plan.found, (name, plan.status, plan.reason)
        # The verdict is the validator's: a grid A* path is not held to the turn limit and
        # may break it, and then says so.
        assert plan.feasible == (plan.violations == [])


def test_a_parameter_changes_the_plan_and_a_wrong_one_names_itself():
    mission = uavplan.Mission()
    default = mission.plan()
    narrow = mission.plan(heading_branches=3, shortcut=True)
    assert default.feasible and narrow.feasible
    assert not np.array_equal(default.waypoints, narrow.waypoints)
    with pytest.raises(uavplan.InputError) as e:
        mission.plan(heading_branch=3)
    assert e.value.field == "heading_branch" and "valid:" in e.value.reason
    with pytest.raises(uavplan.InputError) as e:
        mission.plan(heading_branches=2.5)
    assert e.value.field == "heading_branches"
    with pytest.raises(uavplan.InputError) as e:
        mission.plan("no-such-planner")
    assert e.value.field == "planner"


def test_another_query_on_the_same_map():
    mission = uavplan.Mission("paper-urban")
    plan = mission.plan(start=[300, 300, 60], goal=[2500, 600, 80])
    assert plan.feasible
    assert np.array_equal(plan.waypoints[0], [300, 300, 60])
    assert np.array_equal(plan.waypoints[-1], [2500, 600, 80])
