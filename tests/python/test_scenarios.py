"""Scenarios from a file, YAML text, a dict and the built-in scenes are one and the same."""

import numpy as np
import pytest

import uavplan
from conftest import SCENARIOS

SMALL = {
    "format_version": 1,
    "name": "small-dict",
    "map": {"bounds": {"x_min_m": 0, "x_max_m": 4000, "y_min_m": 0, "y_max_m": 3000},
            "resolution_m": 50, "horizontal_unit_m": 100,
            "buildings": [{"name": "block", "x_m": 2000, "y_m": 1500, "width_m": 400, "depth_m": 400,
                           "height_m": 300}]},
    "vehicle": {"speed_mps": 20, "max_turn_deg": 60, "max_climb_deg": 30, "min_leg_length_m": 200,
                "min_clearance_m": 40, "max_range_factor": 1.5, "ceiling": {"reference": "above_datum",
                                                                          "value_m": 250}},
    "start": {"x_m": 200, "y_m": 200, "z_m": 100},
    "goal": {"x_m": 3800, "y_m": 2800, "z_m": 100},
}


def test_none_is_the_builtin_paper_mountain():
    s = uavplan.load_scenario()
    assert s.name == "paper-mountain"
    assert s.source == "<built-in paper-mountain>"
    assert set(uavplan.builtin_scenes()) == {"paper-mountain", "paper-urban"}


def test_file_text_and_builtin_give_the_same_plan():
    path = SCENARIOS / "paper-urban.yaml"
    from_file = uavplan.Mission(uavplan.load_scenario(str(path)))
    from_text = uavplan.Mission(uavplan.load_scenario(path.read_text(), base_dir=str(SCENARIOS)))
    builtin = uavplan.Mission("paper-urban")
    plans = [m.plan() for m in (from_file, from_text, builtin)]
    assert all(p.feasible for p in plans)
    for p in plans[1:]:
        assert np.array_equal(p.waypoints, plans[0].waypoints)
        assert p.cost == plans[0].cost


def test_a_dict_reads_as_the_same_yaml_would(tmp_path):
    mission = uavplan.Mission(SMALL)
    assert mission.scenario.name == "small-dict"
    assert np.array_equal(mission.scenario.start, [200, 200, 100])
    plan = mission.plan()
    assert plan.feasible, plan.violations
    # The same content as a file: the same plan to the last digit.
    yaml = uavplan._scenario_dict.scenario_yaml(SMALL)
    f = tmp_path / "small.yaml"
    f.write_text(yaml)
    again = uavplan.Mission(str(f)).plan()
    assert np.array_equal(again.waypoints, plan.waypoints)
    assert again.cost == plan.cost


def test_numpy_values_in_a_dict_are_plain_numbers():
    d = dict(SMALL, start={"x_m": np.float64(200.0), "y_m": np.int32(200), "z_m": 100},
             goal=dict(zip(["x_m", "y_m", "z_m"], np.array([3800.0, 2800.0, 100.0]))))
    assert np.array_equal(uavplan.load_scenario(d).goal, [3800, 2800, 100])


def test_the_names_users_rely_on_exist():
    for name in ("load_scenario", "Mission", "InputError"):
        assert hasattr(uavplan, name)
    assert issubclass(uavplan.InputError, ValueError)
    assert "improved-sparse-astar" in uavplan.planners()
    assert "de" in uavplan.local_replanners()
    assert uavplan.Mission.plan.__doc__ and "planner" in uavplan.Mission.plan.__doc__


def test_overrides_change_a_field_as_editing_the_file_would(tmp_path):
    edited = (SCENARIOS / "paper-mountain.yaml").read_text().replace("w_exposure: 3", "w_exposure: 10")
    assert "w_exposure: 10" in edited
    f = tmp_path / "edited.yaml"
    f.write_text(edited)
    by_hand = uavplan.Mission(str(f)).plan()
    for source in ("paper-mountain", str(SCENARIOS / "paper-mountain.yaml"), None):
        swept = uavplan.Mission(uavplan.load_scenario(source, overrides={"cost.w_exposure": 10})).plan()
        assert np.array_equal(swept.waypoints, by_hand.waypoints)
        assert swept.cost == by_hand.cost
    default = uavplan.Mission().plan()
    assert default.cost != by_hand.cost


def test_an_override_that_leads_nowhere_names_its_path():
    with pytest.raises(uavplan.InputError) as e:
        uavplan.load_scenario("paper-mountain", overrides={"map.peaks[99].height_m": 1})
    assert e.value.field == "map.peaks[99].height_m" and "no element 99" in e.value.reason
    with pytest.raises(uavplan.InputError) as e:
        uavplan.load_scenario("paper-mountain", overrides={"map..x": 1})
    assert e.value.field == "map..x"
    with pytest.raises(uavplan.InputError) as e:
        uavplan.load_scenario("paper-mountain", overrides={"vehicle.speed_mps": -3})
    assert e.value.field == "vehicle.speed_mps"
    d = uavplan.load_scenario(SMALL, overrides={"map.buildings[0].height_m": 100.5})
    assert d.name == "small-dict"
