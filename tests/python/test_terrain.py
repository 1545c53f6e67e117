"""A user's own ground from numpy: planned over, and the clearance measured by this test's
own arithmetic over the raw array (never by asking the validator)."""

import numpy as np
import pytest

import uavplan

H_MIN = 40.0
LATERAL = 20.0
SPACING = 20.0

SCENE = {
    "format_version": 1,
    "name": "numpy-ridge",
    "map": {"bounds": {"x_min_m": 0, "x_max_m": 3000, "y_min_m": 0, "y_max_m": 2000},
            "resolution_m": SPACING, "horizontal_unit_m": 100},
    "vehicle": {"speed_mps": 20, "max_turn_deg": 60, "max_climb_deg": 30, "min_leg_length_m": 150,
                "min_clearance_m": H_MIN, "min_lateral_clearance_m": LATERAL, "max_range_factor": 2.0,
                "ceiling": {"reference": "above_datum", "value_m": 700}},
    "start": {"x_m": 200, "y_m": 1000, "z_m": 120},
    "goal": {"x_m": 2800, "y_m": 1000, "z_m": 120},
}


def ridge(rows=101, cols=151):
    """A 320 m ridge across the map (x = 1500 m) with a lower saddle in the south."""
    x = np.arange(cols) * SPACING
    y = np.arange(rows) * SPACING
    X, Y = np.meshgrid(x, y)
    crest = 320.0 - 180.0 * np.exp(-((Y - 400.0) / 250.0) ** 2)
    return crest * np.exp(-((X - 1500.0) / 180.0) ** 2) + 20.0 * np.sin(X / 300.0) ** 2


def bilinear(h, x, y):
    i, j = x / SPACING, y / SPACING
    i0 = np.clip(np.floor(i).astype(int), 0, h.shape[1] - 2)
    j0 = np.clip(np.floor(j).astype(int), 0, h.shape[0] - 2)
    u, v = i - i0, j - j0
    return ((1 - u) * (1 - v) * h[j0, i0] + u * (1 - v) * h[j0, i0 + 1] +
            (1 - u) * v * h[j0 + 1, i0] + u * v * h[j0 + 1, i0 + 1])


def highest_node_within(h, x, y, radius):
    """The highest raw sample within `radius` horizontally of (x, y)."""
    r = int(np.ceil(radius / SPACING))
    ci, cj = int(round(x / SPACING)), int(round(y / SPACING))
    best = -np.inf
    for j in range(max(0, cj - r - 1), min(h.shape[0], cj + r + 2)):
        for i in range(max(0, ci - r - 1), min(h.shape[1], ci + r + 2)):
            if (i * SPACING - x) ** 2 + (j * SPACING - y) ** 2 <= radius ** 2:
                best = max(best, h[j, i])
    return best


def test_a_plan_over_a_numpy_ridge_keeps_its_clearance_over_the_raw_array():
    heights = ridge()
    mission = uavplan.Mission(SCENE, terrain=(heights, (0.0, 0.0, SPACING)))
    assert mission.geotransform == (0.0, 0.0, SPACING)
    assert np.array_equal(mission.layer("ground"), heights)  # the array is the map's ground, node for node
    plan = mission.plan()
    assert plan.feasible, (plan.status, plan.reason, plan.violations)
    path = plan.path
    assert len(path) > 100
    # The ridge is really in the way: the straight line at start height would hit it.
    assert heights.max() > SCENE["start"]["z_m"] + H_MIN
    above = path[:, 2] - bilinear(heights, path[:, 0], path[:, 1])
    assert above.min() >= H_MIN - 1e-6, above.min()
    for x, y, z in path[::5]:
        assert z - highest_node_within(heights, x, y, LATERAL) >= H_MIN - 1e-6, (x, y, z)


def test_the_planning_maps_layers_come_back_as_arrays():
    mission = uavplan.Mission("paper-urban")
    ground, obstacles = mission.layer("ground"), mission.layer("obstacles")
    x_min, y_min, spacing = mission.geotransform
    assert ground.shape == obstacles.shape == (301, 501)
    assert (x_min, y_min, spacing) == (0.0, 0.0, 10.0)
    assert np.all(ground == 0.0)  # flat city
    # A tower of the city file, centre (2100, 1500)? Its roof stands where its footprint is.
    assert obstacles.max() >= 190.0
    with pytest.raises(uavplan.InputError) as e:
        mission.layer("roofs")
    assert e.value.field == "layer"


def test_a_start_inside_the_numpy_ground_is_refused_naming_the_start():
    heights = ridge()
    heights[45:56, 5:16] = 500.0  # a block round the start
    with pytest.raises(uavplan.InputError) as e:
        uavplan.Mission(SCENE, terrain=(heights, (0.0, 0.0, SPACING)))
    assert e.value.field == "start" and e.value.file == "<terrain array>"


@pytest.mark.parametrize("bad, field", [
    (np.full((3,), 1.0), "heights"),
    (np.full((10, 10), np.nan), "heights[0][0]"),
    (np.full((10, 10), 1e9), "heights[0][0]"),
    ([["a", "b"], ["c", "d"]], "heights"),  # numpy's own refusal, as an InputError
])
def test_bad_terrain_arrays_name_what_is_wrong(bad, field):
    with pytest.raises(uavplan.InputError) as e:
        uavplan.Mission(SCENE, terrain=(bad, (0.0, 0.0, SPACING)))
    assert e.value.field == field
