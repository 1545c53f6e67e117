"""A flight from Python: the same seed flies the same track as `uavplan run --seed`."""

import numpy as np
import pytest

import uavplan
from conftest import SCENARIOS, read_csv, read_json


def test_the_same_seed_flies_the_command_lines_track(cli, tmp_path):
    scene = SCENARIOS / "paper-urban.yaml"
    cli("run", scene, "--seed", 3, "--out", tmp_path)
    flown = read_csv(tmp_path / "trajectory.csv")
    flight = uavplan.Mission(str(scene)).fly(seed=3)
    cols = flight.trajectory_columns
    assert cols[:3] == ["x", "y", "z"] and "t" in cols
    assert flight.trajectory.shape == (len(flown["x"]), len(cols))
    for name in cols:
        assert np.array_equal(flight.trajectory[:, cols.index(name)], flown[name]), name
    metrics = read_json(tmp_path / "metrics.json")
    assert flight.success == metrics["success"]
    assert flight.outcome == "safe" and flight.safe and flight.feasible and flight.violations == []


def test_two_flights_with_one_seed_are_identical_and_the_reference_can_be_reused():
    mission = uavplan.Mission("paper-mountain")
    reference = mission.plan()
    a = mission.fly(seed=7, reference=reference)
    b = mission.fly(seed=7)
    assert a.flown and b.flown
    assert np.array_equal(a.trajectory, b.trajectory)
    assert np.array_equal(a.final_waypoints, b.final_waypoints)
    assert np.array_equal(a.reference.waypoints, reference.waypoints)
    assert a.cost == b.cost and a.seed == b.seed == 7
    assert a.status == b.status == "goal-reached"


def test_flying_without_replanning_and_a_bad_name():
    mission = uavplan.Mission("paper-urban")
    none = mission.fly(seed=1, local="none")
    # The city's no-fly zone is broadcast across the path: flying on without replanning
    # goes through it, and the verdict says so where it happens.
    assert none.flown and not none.feasible and not none.safe
    assert any(v.kind == "no_fly_zone" for v in none.violations), [v.kind for v in none.violations]
    # The error names the keyword the caller wrote, not the library's field.
    with pytest.raises(uavplan.InputError) as e:
        mission.fly(local="dee")
    assert e.value.field == "local" and "valid:" in e.value.reason
    with pytest.raises(uavplan.InputError) as e:
        mission.fly(local="de", global_planner="astar-ish")
    assert e.value.field == "global_planner" and "valid:" in e.value.reason
    with pytest.raises(uavplan.InputError) as e:
        mission.campaign(events=1, local=["de", "dee"])
    assert e.value.field == "local" and "valid:" in e.value.reason


def test_a_small_campaign_matches_the_command_lines(cli, tmp_path):
    scene = SCENARIOS / "paper-urban.yaml"
    cli("campaign", scene, "--events", 2, "--local", "de", "--out", tmp_path, check=False)
    doc = read_json(tmp_path / "campaign.json")
    result = uavplan.Mission(str(scene)).campaign(events=2, seed=1, local="de")
    assert len(result["flights"]) == 2
    theirs = sorted((f["event_index"], f["outcome"], f["status"]) for f in doc["flights"])
    ours = sorted((f["event"], f["outcome"], f["status"]) for f in result["flights"])
    assert len(theirs) == 2 and theirs == ours
    assert all(f["outcome"] in ("safe", "unavoidable") for f in result["flights"])
    # The decisions' two kinds apart, as in campaign.json.
    for f in result["flights"]:
        assert max(f["replan_decision_max_s"], f["hold_retry_decision_max_s"]) == f["decision_max_s"]


def test_the_decision_time_options_fly_as_the_command_lines_and_a_bad_clock_is_refused(cli, tmp_path):
    scene = SCENARIOS / "paper-urban.yaml"
    cli("run", scene, "--seed", 3, "--decision-time", 0, "--out", tmp_path)
    flown = read_csv(tmp_path / "trajectory.csv")
    flight = uavplan.Mission(str(scene)).fly(seed=3, decision_time_s=0.0)
    cols = flight.trajectory_columns
    for name in cols:
        assert np.array_equal(flight.trajectory[:, cols.index(name)], flown[name]), name
    with pytest.raises(uavplan.InputError) as e:
        uavplan.Mission(str(scene)).fly(seed=3, decision_clock="wall")
    assert e.value.field == "decision_clock" and "simulated or measured" in e.value.reason
