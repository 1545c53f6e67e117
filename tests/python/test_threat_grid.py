"""A user's own threat-probability grid from numpy: it adds to the exposure what this
test's own integral over the raw array says, plans go round a high-probability blob, and
an array that is no probability grid raises InputError naming the field."""

import numpy as np
import pytest

import uavplan

SPACING = 20.0
W_EXPOSURE = 20.0

SCENE = {
    "format_version": 1,
    "name": "numpy-threat",
    "map": {"bounds": {"x_min_m": 0, "x_max_m": 4000, "y_min_m": 0, "y_max_m": 2000},
            "resolution_m": SPACING, "horizontal_unit_m": 100},
    "vehicle": {"speed_mps": 20, "max_turn_deg": 60, "max_climb_deg": 30, "min_leg_length_m": 150,
                "min_clearance_m": 40, "max_range_factor": 1.6,
                "ceiling": {"reference": "above_datum", "value_m": 400}},
    "cost": {"w_length": 1, "w_exposure": W_EXPOSURE},
    "start": {"x_m": 300, "y_m": 1000, "z_m": 100},
    "goal": {"x_m": 3700, "y_m": 1000, "z_m": 100},
}


def blob(rows=101, cols=201, centre=(2000.0, 1000.0), peak=0.95, sigma=300.0):
    """A Gaussian blob of probability on the map's own grid (node (j, i) at (i, j) * SPACING)."""
    X, Y = np.meshgrid(np.arange(cols) * SPACING, np.arange(rows) * SPACING)
    return peak * np.exp(-((X - centre[0]) ** 2 + (Y - centre[1]) ** 2) / (2 * sigma ** 2))


def own_probability(p, x, y):
    """The grid's bilinear blend at (x, y), 0 outside its nodes (this test's arithmetic)."""
    u, v = np.asarray(x) / SPACING, np.asarray(y) / SPACING
    inside = (u >= 0) & (u <= p.shape[1] - 1) & (v >= 0) & (v <= p.shape[0] - 1)
    i = np.clip(np.floor(u).astype(int), 0, p.shape[1] - 2)
    j = np.clip(np.floor(v).astype(int), 0, p.shape[0] - 2)
    fu, fv = u - i, v - j
    value = ((1 - fu) * (1 - fv) * p[j, i] + fu * (1 - fv) * p[j, i + 1] +
             (1 - fu) * fv * p[j + 1, i] + fu * fv * p[j + 1, i + 1])
    return np.where(inside, value, 0.0)


def own_exposure(p, points, step=1.0):
    """The integral of the blend along a polyline, by the trapezoid rule every `step` metres."""
    total = 0.0
    for a, b in zip(points[:-1], points[1:]):
        length = float(np.linalg.norm(b - a))
        t = np.linspace(0.0, 1.0, max(2, int(length / step) + 1))
        q = a + t[:, None] * (b - a)
        total += np.trapz(own_probability(p, q[:, 0], q[:, 1]), t) * length
    return total


def test_the_grid_adds_the_exposure_the_integral_over_the_raw_array_says():
    probabilities = blob()
    with_grid = uavplan.Mission(SCENE, threat_grid=(probabilities, (0.0, 0.0, SPACING)))
    bare = uavplan.Mission(SCENE)
    line = np.array([[300.0, 1000.0, 100.0], [3700.0, 1000.0, 100.0]])
    # Along grid row 50 the blend is linear between nodes: the trapezoid over the nodes
    # from column 15 to 185 is the exact integral.
    expected = float(np.trapz(probabilities[50, 15:186], dx=SPACING))
    assert expected > 400.0  # the blob is really on the line
    got, got_bare = with_grid.check(line), bare.check(line)
    assert got.feasible and got_bare.feasible
    assert got_bare.cost_terms["exposure_m"] == 0.0  # the scene has no other threat
    assert got.cost_terms["exposure_m"] == pytest.approx(expected, abs=0.01)
    assert got.cost == pytest.approx(3400.0 + W_EXPOSURE * expected, abs=0.2)
    # Off the grid's rows, diagonally: the blend is quadratic, the 1 m trapezoid close to it.
    diagonal = np.array([[300.0, 400.0, 100.0], [3700.0, 1700.0, 120.0]])
    assert with_grid.check(diagonal).cost_terms["exposure_m"] == pytest.approx(own_exposure(probabilities, diagonal),
                                                                                rel=1e-4)


def test_the_planning_map_gives_the_grid_back_node_for_node():
    probabilities = blob()
    mission = uavplan.Mission(SCENE, threat_grid=(probabilities, (0.0, 0.0, SPACING)))
    assert np.allclose(mission.layer("threat_probability"), probabilities, rtol=0, atol=1e-12)
    assert np.array_equal(mission.layer("obstacles"), uavplan.Mission(SCENE).layer("obstacles"))  # no obstacle


def test_a_plan_goes_round_a_high_probability_blob():
    probabilities = blob()
    straight = uavplan.Mission(SCENE).plan()
    mission = uavplan.Mission(SCENE, threat_grid=(probabilities, (0.0, 0.0, SPACING)))
    around = mission.plan()
    assert straight.feasible, (straight.status, straight.reason, straight.violations)
    assert around.feasible, (around.status, around.reason, around.violations)
    # Without the grid the plan flies through the blob's heart; with it, it keeps out of
    # where the probability passes a third, by this test's own blend of the array.
    assert own_probability(probabilities, straight.path[:, 0], straight.path[:, 1]).max() > 0.9
    assert own_probability(probabilities, around.path[:, 0], around.path[:, 1]).max() < 0.33
    # And it is the cheaper path on the map with the grid, exposure and length together.
    assert own_exposure(probabilities, around.path) < 0.1 * own_exposure(probabilities, straight.path)
    assert around.cost < mission.check(straight.waypoints).cost


@pytest.mark.parametrize("grid, field", [
    ((np.full((5,), 0.5), (0.0, 0.0, SPACING)), "probabilities"),
    ((np.full((1, 5), 0.5), (0.0, 0.0, SPACING)), "probabilities"),
    ((np.array([[0.1, 0.2], [np.nan, 0.4]]), (0.0, 0.0, SPACING)), "probabilities[1][0]"),
    ((np.array([[0.1, 1.5], [0.3, 0.4]]), (0.0, 0.0, SPACING)), "probabilities[0][1]"),
    ((np.array([[0.1, 0.2], [0.3, -0.1]]), (0.0, 0.0, SPACING)), "probabilities[1][1]"),
    ((np.full((4, 4), 0.5), (0.0, 0.0, 0.0)), "spacing"),
    ((np.full((4, 4), 0.5), (0.0, 0.0, -20.0)), "spacing"),
    ((np.full((4, 4), 0.5), (float("nan"), 0.0, 20.0)), "x_min/y_min"),
    ((np.full((4, 4), 0.5), (9000.0, 0.0, 20.0)), "x_min/y_min"),  # wholly outside the map
    (([["a", "b"], ["c", "d"]], (0.0, 0.0, 20.0)), "probabilities"),
    ((np.full((4, 4), 0.5), (0.0, 0.0)), "threat_grid"),
    (np.full((4, 4), 0.5), "threat_grid"),
])
def test_bad_threat_grids_name_what_is_wrong(grid, field):
    with pytest.raises(uavplan.InputError) as e:
        uavplan.Mission(SCENE, threat_grid=grid)
    assert e.value.field == field
    assert e.value.file in ("<threat grid array>",)
