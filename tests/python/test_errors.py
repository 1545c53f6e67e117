"""Hostile scenario dicts raise uavplan.InputError naming the field, with the command
line's words; none crashes the interpreter (a seeded fuzz of the dict path too)."""

import copy
import math
import random

import numpy as np
import pytest

import uavplan
from conftest import SCENARIOS

BASE = {
    "format_version": 1,
    "name": "hostile",
    "map": {"bounds": {"x_min_m": 0, "x_max_m": 4000, "y_min_m": 0, "y_max_m": 3000},
            "resolution_m": 50, "horizontal_unit_m": 100,
            "buildings": [{"name": "b", "x_m": 2000, "y_m": 1500, "width_m": 300, "depth_m": 300, "height_m": 120}],
            "threats": [{"name": "t", "x_m": 1000, "y_m": 1000, "alpha": 50, "b": 1, "c": 1, "d": 1, "n": 1}]},
    "vehicle": {"speed_mps": 20, "max_turn_deg": 60, "max_climb_deg": 30, "min_leg_length_m": 200,
                "min_clearance_m": 40, "max_range_factor": 1.5},
    "start": {"x_m": 200, "y_m": 200, "z_m": 100},
    "goal": {"x_m": 3800, "y_m": 2800, "z_m": 100},
}


def with_(path, value):
    d = copy.deepcopy(BASE)
    node = d
    keys = path.split(".")
    for k in keys[:-1]:
        node = node[int(k)] if isinstance(node, list) else node[k]
    last = keys[-1]
    if value is KeyError:
        del node[last]
    elif isinstance(node, list):
        node[int(last)] = value
    else:
        node[last] = value
    return d


# (the dict, a word the field named must contain)
HOSTILE = [
    (with_("start.z_m", float("nan")), "start"),
    (with_("start.y_m", KeyError), "start"),
    (with_("start", "here"), "start"),
    (with_("start.x_m", 1e300), "start"),
    (with_("goal", KeyError), "goal"),
    (with_("goal", {"x_m": 2000, "y_m": 1500, "z_m": 60}), "goal"),  # inside the building
    (with_("goal", {"x_m": 9000, "y_m": 1500, "z_m": 100}), "goal"),  # outside the map
    (with_("map", KeyError), "map"),
    (with_("map.bounds", KeyError), "bounds"),
    (with_("map.bounds.x_max_m", -5), "bounds"),
    (with_("map.bounds.x_max_m", float("inf")), "x_max_m"),
    (with_("map.resolution_m", 0), "resolution_m"),
    (with_("map.resolution_m", -1), "resolution_m"),
    (with_("map.resolution_m", 0.001), "resolution_m"),  # a huge grid
    (with_("map.resolution_m", "fine"), "resolution_m"),
    (with_("map.buildings", "many"), "buildings"),
    (with_("map.buildings.0.height_m", float("nan")), "height_m"),
    (with_("map.buildings.0.width_m", -10), "width_m"),
    (with_("map.threats.0.alpha", float("nan")), "alpha"),
    (with_("map.threats.0.n", [1]), "n"),
    (with_("vehicle", "fast"), "vehicle"),
    (with_("vehicle.speed_mps", 0), "speed_mps"),
    (with_("vehicle.speed_mps", None), "speed_mps"),
    (with_("vehicle.max_turn_deg", 400), "max_turn_deg"),
    (with_("vehicle.max_climb_deg", float("-inf")), "max_climb_deg"),
    (with_("vehicle.min_leg_length_m", True), "min_leg_length_m"),
    (with_("vehicle.min_clearance_m", {"a": 1}), "min_clearance_m"),
    (with_("format_version", 99), "format_version"),
    (with_("events", [{"name": "e", "appear_time_s": float("nan"), "detection": "sensor",
                       "threat": {"name": "e", "x_m": 1, "y_m": 1, "alpha": 1}}]), "appear_time_s"),
    (with_("surprise", 1), "surprise"),
]


def test_there_are_thirty_hostile_dicts():
    assert len(HOSTILE) == 30


@pytest.mark.parametrize("scenario, field", HOSTILE, ids=[f for _, f in HOSTILE])
def test_a_hostile_dict_raises_input_error_naming_the_field(scenario, field):
    with pytest.raises(uavplan.InputError) as e:
        uavplan.Mission(scenario)
    err = e.value
    assert isinstance(err, ValueError)
    assert field in err.field or field in err.reason, (err.field, err.reason)
    assert err.file == "<dict>"
    assert str(err) == f"<dict>: field '{err.field}': {err.reason}" if err.field else str(err).startswith("<dict>")


def test_the_base_dict_itself_loads():
    assert uavplan.Mission(BASE).plan().found


def test_the_message_is_the_command_lines(cli, tmp_path):
    bad = SCENARIOS.parent / "scenarios" / "paper-urban.yaml"
    text = bad.read_text().replace("resolution_m: 10", "resolution_m: -10")
    f = tmp_path / "bad.yaml"
    f.write_text(text)
    result = cli("validate", f, check=False)
    assert result.returncode == 2
    with pytest.raises(uavplan.InputError) as e:
        uavplan.load_scenario(str(f))
    assert str(e.value) in result.stderr, (str(e.value), result.stderr)


def test_not_a_scenario_at_all():
    for source in (42, 3.5, [1, 2], b"bytes"):
        with pytest.raises(uavplan.InputError):
            uavplan.load_scenario(source)
    with pytest.raises(uavplan.InputError) as e:
        uavplan.load_scenario("/no/such/file.yaml")
    assert e.value.file == "/no/such/file.yaml"
    with pytest.raises(uavplan.InputError) as e:
        uavplan.load_scenario({1: 2})
    assert "keys must be strings" in e.value.reason


HOSTILE_VALUES = [float("nan"), float("inf"), -1e308, 1e308, -1, 0, 2**63, "x", None, True, [], {}, [1, 2, 3],
                  {"k": float("nan")}, np.float64(7.5), "\u2603", "a\nb: c"]


def leaves(node, path=()):
    if isinstance(node, dict):
        for k, v in node.items():
            yield from leaves(v, path + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from leaves(v, path + (i,))
    yield path


def test_a_seeded_fuzz_of_the_dict_path_never_crashes():
    rng = random.Random(20261225)
    paths = [p for p in leaves(BASE) if p]
    accepted = refused = 0
    for _ in range(300):
        d = copy.deepcopy(BASE)
        for _ in range(rng.randint(1, 3)):
            path = rng.choice(paths)
            node = d
            try:
                for k in path[:-1]:
                    node = node[k]
                node[path[-1]] = copy.deepcopy(rng.choice(HOSTILE_VALUES))
            except (KeyError, IndexError, TypeError):
                continue  # an earlier mutation replaced a parent
        try:
            uavplan.load_scenario(d)
            accepted += 1
        except uavplan.InputError as e:
            assert e.file == "<dict>" and e.reason
            refused += 1
    assert refused > 200 and accepted + refused == 300
